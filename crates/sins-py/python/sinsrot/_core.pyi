"""Type stubs of the native module ``sinsrot._core`` (use the ``sinsrot`` package instead)."""

import os
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union, final

import numpy as np
import numpy.typing as npt

__all__ = [
    "__version__",
    "MAX_STEPS_PER_RUN",
    "MAX_LOGGED_PER_RUN",
    "MAX_RUNS",
    "InputLimitError",
    "ScenarioError",
    "WorkLimitError",
    "Scenario",
    "SweepPlan",
    "run",
    "series_columns",
    "predict",
    "prediction_columns",
    "plan_sweep",
    "simulate_row_toml",
    "tolerance",
    "budget",
    "align",
    "read_mcap",
    "read_mcap_metadata",
    "eq_traditional_gyro",
    "eq_traditional_accel",
    "eq_modified_gyro",
    "eq_modified_accel",
    "eq_case1",
    "eq_case1_linear",
    "eq_case1_period",
    "eq_case1_period_linear",
    "eq_case2",
    "eq_case2_linear",
    "eq_case2_period",
    "eq_case2_period_linear",
    "eq_general",
    "eq_general_terms",
    "eq_general_period",
    "eq_rotation_period",
    "eq_linearization_bound",
    "eq_scheme_cycle_mean",
    "eq_scheme_cycle_scale_misalignment",
]

__version__: str
MAX_STEPS_PER_RUN: int
MAX_LOGGED_PER_RUN: int
MAX_RUNS: int

_F64 = npt.NDArray[np.float64]

class ScenarioError(ValueError):
    """A scenario key or an argument whose value the engine does not allow; the message is
    the command's one-line message."""

    key: str
    """The dotted key path or argument name; empty for an unreadable file or a syntax error."""
    value: Optional[str]
    """The offending value in TOML syntax, or None."""
    allowed: str
    """What is allowed (for an unreadable file or a syntax error, the reason)."""

class InputLimitError(ValueError):
    """A file past the limit of its kind, or a device or directory refused by type; the
    message names the file, the limit and the flag that raises it."""

    path: str
    """The file."""
    limit: str
    """The limit's name in ``sins_core::limits`` (``MAX_SCENARIO_BYTES``, …)."""

class WorkLimitError(ValueError):
    """Work above 1,000 runs or 1,000 simulated run-hours without ``yes=True``."""

    limit: str
    """``MAX_RUNS_WITHOUT_YES`` or ``MAX_RUN_HOURS_WITHOUT_YES``."""
    runs: int
    """The runs the call would start."""
    run_hours: float
    """Their simulated hours."""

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
    """The planned runs of a sweep, in expansion order, and how to run them."""

    def __len__(self) -> int: ...
    @property
    def analytic(self) -> bool:
        """Whether every row gains the ``pred_`` columns."""
    def run_ids(self) -> List[str]:
        """The run ids, in expansion order."""
    def tasks(self) -> List[Tuple[str, str, str, str, bool, List[str]]]:
        """(run TOML, twin TOML, run id, motion, analytic, varied keys) per run."""
    def run(self) -> List[Dict[str, Any]]:
        """Simulates every run on the plan's threads (default: all cores), GIL released."""

def run(
    scenario: Any, log_rate_hz: Optional[Any] = None, analytic: Optional[Any] = None
) -> Tuple[Dict[str, Any], Dict[str, _F64], Optional[Tuple[Dict[str, float], Dict[str, _F64]]]]:
    """One run: (summary dict as the CLI's summary.json, {column: float64 array}, and with
    ``analytic`` the prediction's (pred_ dict, {column: float64 array}), else None); every
    argument is checked here (None: 10 Hz, not analytic)."""

def series_columns() -> List[str]:
    """The names of ``run()``'s series, in order."""

def predict(
    scenario: Any, log_rate_hz: Optional[Any] = None
) -> Tuple[Dict[str, float], Dict[str, _F64]]:
    """The analytic prediction alone: ({pred_ key: value}, {column: float64 array})."""

def prediction_columns() -> List[str]:
    """The names of ``predict()``'s series, in order."""

def plan_sweep(
    *,
    gyro: Optional[Any],
    tilt: Optional[Any],
    tilt_sf: Optional[Any],
    motion: Optional[Any],
    rate_dps: Optional[Any],
    duration_s: Optional[Any],
    runs: Any,
    seed: Any,
    overrides: Optional[Any],
    mode: Optional[Any],
    structure: Optional[Any],
    imu_rate_hz: Optional[Any],
    scenario: Optional[Any],
    jobs: Optional[Any] = None,
    analytic: Optional[Any] = None,
    vary: Optional[Any] = None,
    scheme: Optional[Any] = None,
    yes: bool = False,
) -> SweepPlan:
    """Checks and converts the arguments of ``sinsrot.sweep`` and expands the sweep in the
    core."""

def simulate_row_toml(
    run_toml: str,
    twin_toml: str,
    run_id: str,
    motion: str,
    analytic: bool = False,
    varied: List[str] = ...,
) -> Dict[str, Any]:
    """One sweep run and its twin from their resolved TOML: the summary row (with the
    ``pred_`` columns if ``analytic``, and the columns of the ``varied`` keys)."""

_V3 = npt.ArrayLike
_M3 = Optional[npt.ArrayLike]
_A = npt.ArrayLike

def eq_traditional_gyro(dw_s: _V3, d_omega: float, omega_t: _A) -> _F64: ...
def eq_traditional_accel(df_s: _V3, omega_t: _A) -> _F64: ...
def eq_modified_gyro(d_gx: float, d_gy: float, d_fz: float, omega_t: _A) -> _F64: ...
def eq_modified_accel(df_gx: float, df_gy: float, df_fz: float, omega_t: _A) -> _F64: ...
def eq_case1(
    d_gx: float, d_gy: float, d_fz: float, omega_t: _A, tilt_gs: _V3, c_f_b: _M3 = None
) -> _F64: ...
def eq_case1_linear(d_gx: float, d_gy: float, d_fz: float, omega_t: _A, tilt_gs: _V3) -> _F64: ...
def eq_case1_period(
    d_gx: float, d_gy: float, d_fz: float, tilt_gs: _V3, omega: float, c_f_b: _M3 = None
) -> _F64: ...
def eq_case1_period_linear(
    d_gx: float, d_gy: float, d_fz: float, tilt_gs: _V3, omega: float
) -> _F64: ...
def eq_case2(
    d_gx: float, d_gy: float, d_fz: float, omega_t: _A, tilt_sf: _V3, c_f_b: _M3 = None
) -> _F64: ...
def eq_case2_linear(d_gx: float, d_gy: float, d_fz: float, omega_t: _A, tilt_sf: _V3) -> _F64: ...
def eq_case2_period(d_fz: float, omega: float, c_f_b: _M3 = None) -> _F64: ...
def eq_case2_period_linear(d_fz: float, omega: float) -> _F64: ...
def eq_general(
    structure: str,
    tilt_gs: _V3,
    tilt_sf: _V3,
    err: _V3,
    rate_error: float,
    theta: _A,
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
def eq_scheme_cycle_mean(
    scheme: str, outer_axis: str = "y", max_accel_dps2: Optional[float] = None
) -> np.ndarray: ...
def eq_scheme_cycle_scale_misalignment(
    scheme: str,
    delta_k: Any,
    outer_axis: str = "y",
    max_accel_dps2: Optional[float] = None,
) -> np.ndarray: ...
def tolerance(
    scenario: Scenario, budget: str, jobs: Optional[Any] = None, yes: bool = False
) -> Tuple[List[Dict[str, Any]], Dict[str, Any]]:
    """Calibration tolerances: (rows, {budget and baseline})."""

def budget(
    scenario: Scenario,
    at_s: Optional[float] = None,
    verify: bool = False,
    runs: int = 50,
    sort: str = "horiz",
    jobs: Optional[Any] = None,
    yes: bool = False,
) -> Tuple[List[Dict[str, Any]], Dict[str, Any]]:
    """The error budget: (rows, {at_s, sort, runs, chi2_ratio_interval, largest_angle_rad})."""

def align(scenario: Scenario) -> Tuple[List[Dict[str, Any]], Dict[str, Any]]:
    """The self-alignment alone: (1 Hz rows, final values in align.json's names)."""

def read_mcap(
    path: str, topics: Optional[List[str]] = None
) -> Dict[str, Dict[str, npt.NDArray[Any]]]:
    """The topics of the MCAP file at ``path`` (all, or ``topics``) as
    ``{topic: {field: array}}``, JSON or protobuf (see :func:`sinsrot.read_mcap`)."""

def read_mcap_metadata(path: str) -> Dict[str, Dict[str, str]]:
    """The metadata records of the MCAP file at ``path``: ``{name: {key: value}}``."""
