"""Type stubs of the native module ``sinsrot._core`` (use the ``sinsrot`` package instead)."""

import os
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union, final

import numpy as np
import numpy.typing as npt

__version__: str
MAX_STEPS_PER_RUN: int
MAX_LOGGED_PER_RUN: int
MAX_RUNS: int

_F64 = npt.NDArray[np.float64]

@final
class Scenario:
    """A validated sinsrot scenario, in the file's units (°, °/h, µg, ppm, arcsec, s, m)."""

    @staticmethod
    def from_file(path: Union[str, "os.PathLike[str]"]) -> "Scenario":
        """Reads and validates a scenario file (TOML); label = the file stem."""
    @staticmethod
    def from_toml(text: str) -> "Scenario":
        """Parses and validates scenario text (TOML); label = the scenario's ``name``."""
    @staticmethod
    def shipped(name: str) -> "Scenario":
        """A shipped scenario: "static", "land" or "air"; label = the name."""
    @staticmethod
    def shipped_names() -> List[str]:
        """The names of the shipped scenarios."""
    def with_overrides(
        self, overrides: Union[Mapping[str, Any], Sequence[Tuple[str, Any]]]
    ) -> "Scenario":
        """A copy with dotted keys replaced by Python values (bool, int, float, str, list,
        tuple, dict; in the key's file unit), validated as a whole."""
    def to_toml(self) -> str:
        """The fully resolved scenario as TOML text."""
    def parameters(self) -> Dict[str, str]:
        """Every key and its value text, in file order."""
    @property
    def name(self) -> str:
        """The scenario's ``name`` key."""
    @property
    def label(self) -> str:
        """The label of its summary rows (``motion`` column, run-id prefix)."""
    @property
    def duration_s(self) -> float:
        """Duration of the run, s."""
    @property
    def imu_rate_hz(self) -> float:
        """IMU sample rate, Hz."""
    def __eq__(self, value: object, /) -> bool: ...
    def __hash__(self) -> int: ...
    def __reduce__(self) -> Tuple[Any, Tuple[str, Optional[str]]]: ...
    @classmethod
    def _restore(cls, toml: str, label: Optional[str]) -> "Scenario": ...

@final
class SweepPlan:
    """The planned runs of a sweep, in expansion order."""

    def __len__(self) -> int: ...
    def run_ids(self) -> List[str]:
        """The run ids, in expansion order."""
    def tasks(self) -> List[Tuple[str, str, str, str]]:
        """(run TOML, twin TOML, run id, motion) per run."""
    def run(self, jobs: Optional[int] = None, analytic: bool = False) -> List[Dict[str, Any]]:
        """Simulates every run on ``jobs`` threads (default: all cores), GIL released; with
        ``analytic`` the rows gain the ``pred_`` columns."""

def run(
    scenario: Scenario, log_rate_hz: float = 10.0, analytic: bool = False
) -> Tuple[
    Dict[str, Any], Dict[str, _F64], Optional[Tuple[Dict[str, Optional[float]], Dict[str, _F64]]]
]:
    """One run: (summary dict as the CLI's summary.json, {column: float64 array}, and with
    ``analytic`` the prediction's (pred_ dict, {column: float64 array}), else None)."""

def series_columns() -> List[str]:
    """The names of ``run()``'s series, in order."""

def predict(
    scenario: Scenario, log_rate_hz: float = 10.0
) -> Tuple[Dict[str, Optional[float]], Dict[str, _F64]]:
    """The analytic prediction alone: ({pred_ key: value}, {column: float64 array})."""

def analytic_caveat(scenario: Scenario) -> Optional[str]:
    """Why the prediction may not describe the scenario's simulation (the CLI's note), or None."""

def prediction_columns() -> List[str]:
    """The names of ``predict()``'s series, in order."""

def plan_sweep(
    *,
    gyro: List[float],
    tilt: List[List[float]],
    tilt_sf: List[List[float]],
    motion: List[str],
    rate_dps: List[float],
    duration_s: Optional[float],
    runs: int,
    seed: int,
    overrides: Optional[Mapping[str, Any]],
    mode: List[str],
    structure: List[str],
    imu_rate_hz: Optional[float],
    scenario: Optional[Scenario],
) -> SweepPlan:
    """Expands a sweep in the core after the CLI's flag checks."""

def simulate_row_toml(
    run_toml: str, twin_toml: str, run_id: str, motion: str, analytic: bool = False
) -> Dict[str, Any]:
    """One sweep run and its twin from their resolved TOML: the summary row (with the
    ``pred_`` columns if ``analytic``)."""

_V3 = Tuple[float, float, float]
_M3 = Optional[List[List[float]]]

def eq_traditional_gyro(dw_s: _V3, d_omega: float, omega_t: _F64) -> _F64: ...
def eq_traditional_accel(df_s: _V3, omega_t: _F64) -> _F64: ...
def eq_modified_gyro(d_gx: float, d_gy: float, d_fz: float, omega_t: _F64) -> _F64: ...
def eq_modified_accel(d_gx: float, d_gy: float, d_fz: float, omega_t: _F64) -> _F64: ...
def eq_case1(
    d_gx: float, d_gy: float, d_fz: float, omega_t: _F64, tilt_gs: _V3, c_f_b_rows: _M3 = None
) -> _F64: ...
def eq_case1_linear(d_gx: float, d_gy: float, d_fz: float, omega_t: _F64, tilt_gs: _V3) -> _F64: ...
def eq_case1_period(
    d_gx: float, d_gy: float, d_fz: float, tilt_gs: _V3, omega: float, c_f_b_rows: _M3 = None
) -> _F64: ...
def eq_case1_period_linear(
    d_gx: float, d_gy: float, d_fz: float, tilt_gs: _V3, omega: float
) -> _F64: ...
def eq_case2(
    d_gx: float, d_gy: float, d_fz: float, omega_t: _F64, tilt_sf: _V3, c_f_b_rows: _M3 = None
) -> _F64: ...
def eq_case2_linear(d_gx: float, d_gy: float, d_fz: float, omega_t: _F64, tilt_sf: _V3) -> _F64: ...
def eq_case2_period(d_fz: float, omega: float, c_f_b_rows: _M3 = None) -> _F64: ...
def eq_case2_period_linear(d_fz: float, omega: float) -> _F64: ...
def eq_general(
    structure: str,
    tilt_gs: _V3,
    tilt_sf: _V3,
    err: _V3,
    rate_error: float,
    theta: _F64,
    fixed_to_body: _V3,
) -> _F64: ...
def eq_general_terms(
    structure: str, tilt_gs: _V3, tilt_sf: _V3, err: _V3, rate_error: float, fixed_to_body: _V3
) -> Tuple[_F64, _F64, _F64]: ...
def eq_general_period(
    structure: str,
    tilt_gs: _V3,
    tilt_sf: _V3,
    err: _V3,
    rate_error: float,
    omega: float,
    fixed_to_body: _V3,
) -> _F64: ...
def eq_rotation_period(omega: float) -> float: ...
def eq_linearization_bound(tilt: _V3, d_gx: float, d_gy: float) -> float: ...
