"""One run: :func:`run` and its :class:`Result`."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Dict, List, Union

import numpy as np

from . import _core
from ._core import Scenario

if TYPE_CHECKING:  # pragma: no cover
    import pandas  # type: ignore[import-untyped]

__all__ = ["Result", "run", "series_columns"]


def series_columns() -> List[str]:
    """The names of :attr:`Result.series`, in order.

    ``time_s`` (s); every error quantity ``<name>_err_<unit>`` (navigation − truth: roll,
    pitch, heading, lat, lon in °; north, east, up, horiz in m; vel_east, vel_north, vel_up
    in m/s); the truth ``truth_lat_deg``, ``truth_lon_deg`` (°), ``truth_height_m`` (m),
    ``truth_roll_deg``, ``truth_pitch_deg``, ``truth_heading_deg`` (°, heading clockwise
    from north in [0, 360)), ``truth_vel_east_mps``, ``truth_vel_north_mps``,
    ``truth_vel_up_mps`` (m/s, East-North-Up); the same with ``nav_`` for the navigation
    solution; ``table_angle_deg`` (true table angle, °, not wrapped), ``table_rate_dps``
    (°/s) and ``encoder_deg`` (encoder reading, °).
    """
    return list(_core.series_columns())


class Result:
    """The outcome of :func:`run`.

    Attributes:
        summary: the run's summary row, exactly the CLI's ``summary.json`` for the same
            scenario (same keys in the same order, same values): parameters (``run_id``,
            ``motion``, ``structure``, ``mode``, ``gyro_dph``, tilts in °, rates, ``seed``),
            then ``max_…``, ``time_of_max_…`` (s), ``final_…`` and ``rms_…`` of every error
            quantity in its unit. A NaN or infinite statistic is ``None`` (JSON null).
        series: ``{column: numpy.ndarray of float64}``, one value per logged instant
            (t = 0, every log interval, the end); columns and units as
            :func:`series_columns`.
        scenario: the :class:`Scenario` that ran.
    """

    __slots__ = ("summary", "series", "scenario")

    def __init__(
        self,
        summary: Dict[str, Any],
        series: Dict[str, np.ndarray],
        scenario: Scenario,
    ) -> None:
        self.summary = summary
        self.series = series
        self.scenario = scenario

    def __len__(self) -> int:
        """Number of logged instants."""
        return len(self.series["time_s"])

    def __repr__(self) -> str:
        return (
            f"Result(run_id={self.summary.get('run_id')!r}, samples={len(self)}, "
            f"max_horiz_err_m={self.summary.get('max_horiz_err_m')!r})"
        )

    def to_pandas(self) -> "pandas.DataFrame":
        """The series as a pandas DataFrame indexed by ``time_s`` (s), one column per series.

        Raises:
            ImportError: pandas is not installed.
        """
        try:
            import pandas as pd
        except ImportError as e:
            raise ImportError(
                "Result.to_pandas() needs pandas, which is not installed: "
                "pip install pandas (or the package's extra: pip install 'sinsrot[pandas]')"
            ) from e
        frame = pd.DataFrame(self.series)
        return frame.set_index("time_s")


def run(scenario: Scenario, *, log_rate_hz: Union[float, int] = 10.0) -> Result:
    """Runs one scenario to its end, as ``sinsrot run`` does.

    The simulation runs with the GIL released, so other Python threads carry on meanwhile;
    Ctrl-C (SIGINT) stops it within about 0.1 s and raises ``KeyboardInterrupt`` (when
    called from the main thread, where Python handles signals).

    Args:
        scenario: the scenario to run. Its ``label`` fills the ``motion`` column and prefixes
            the ``run_id``: the file stem (``Scenario.from_file``), the shipped name
            (``Scenario.shipped``) or the scenario's ``name`` (``Scenario.from_toml``).
        log_rate_hz: rate of the logged series, Hz (> 0): a sample about every
            1/``log_rate_hz`` s, rounded to whole IMU intervals, plus t = 0 and the end. The
            summary does not depend on it (its statistics use every IMU interval).

    Returns:
        The :class:`Result`: ``summary`` (the CLI's ``summary.json``) and ``series``.

    Raises:
        ValueError: a run longer than 10⁹ IMU samples, more than 2·10⁶ logged samples, or a
            bad ``log_rate_hz``.
        KeyboardInterrupt: Ctrl-C.
    """
    if not isinstance(scenario, Scenario):
        raise TypeError(
            f"run() expects a sinsrot.Scenario, not {type(scenario).__name__}; "
            "build one with Scenario.shipped(), Scenario.from_file() or Scenario.from_toml()"
        )
    summary, series = _core.run(scenario, float(log_rate_hz))
    return Result(summary, series, scenario)
