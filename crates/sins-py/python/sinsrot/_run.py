"""One run: :func:`run` and its :class:`Result`; the analytic prediction: :func:`predict`."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Dict, List, Optional, Union

import numpy as np

from . import _core
from ._core import Scenario

if TYPE_CHECKING:  # pragma: no cover
    import pandas  # type: ignore[import-untyped]

__all__ = ["Result", "predict", "prediction_columns", "run", "series_columns"]


def series_columns() -> List[str]:
    """The names of :attr:`Result.series`, in order.

    ``time_s`` (s); every error quantity ``<name>_err_<unit>`` (navigation − truth: roll,
    pitch, heading, lat, lon in °; north, east, up, horiz in m; vel_east, vel_north, vel_up
    in m/s); the truth ``truth_lat_deg``, ``truth_lon_deg`` (°), ``truth_height_m`` (m),
    ``truth_roll_deg``, ``truth_pitch_deg``, ``truth_heading_deg`` (°, heading clockwise
    from north in [0, 360)), ``truth_vel_east_mps``, ``truth_vel_north_mps``,
    ``truth_vel_up_mps`` (m/s, East-North-Up); the same with ``nav_`` for the navigation
    solution; ``table_angle_deg`` (true table angle, °, not wrapped; the inner axis of a
    dual-axis table), ``table_rate_dps`` (°/s) and ``encoder_deg`` (encoder reading, °); and
    ``outer_angle_deg``, ``outer_rate_dps``, ``outer_encoder_deg``, the same for the outer
    axis of a dual-axis table (zero on a single-axis table).
    """
    return list(_core.series_columns())


def prediction_columns() -> List[str]:
    """The names of the arrays of :func:`predict` (and :attr:`Result.prediction`), in order.

    ``time_s`` (s); the predicted mean of every error quantity ``<name>_err_<unit>`` (the
    names and units of :func:`series_columns`: °, m, m/s); then its 1σ,
    ``<name>_err_<unit>_sigma``, in the same unit. These are the fields of the CLI's
    ``/analytic`` MCAP channel.
    """
    return list(_core.prediction_columns())


def _prediction(summary: Dict[str, Any], series: Dict[str, np.ndarray]) -> Dict[str, Any]:
    out: Dict[str, Any] = dict(series)
    out["summary"] = summary
    return out


class Result:
    """The outcome of :func:`run`.

    Attributes:
        summary: the run's summary row, exactly the CLI's ``summary.json`` for the same
            scenario (same keys in the same order, same values): parameters (``run_id``,
            ``motion``, ``structure``, ``mode``, ``gyro_dph``, tilts in °, rates, ``seed``),
            then ``max_…``, ``time_of_max_…`` (s), ``final_…`` and ``rms_…`` of every error
            quantity in its unit; with ``analytic=True`` then the ``pred_`` columns of
            ``sinsrot run --analytic``. A statistic that is not finite stays a float NaN or
            ±inf (``summary.json`` writes it as null).
        series: ``{column: numpy.ndarray of float64}``, one value per logged instant
            (t = 0, every log interval, the end); columns and units as
            :func:`series_columns`.
        scenario: the :class:`Scenario` that ran.
        prediction: with ``analytic=True``, the analytic prediction over the same truth, as
            :func:`predict` returns it (arrays at the instants of ``series``, and
            ``summary``); otherwise None.
    """

    __slots__ = ("summary", "series", "scenario", "prediction")

    def __init__(
        self,
        summary: Dict[str, Any],
        series: Dict[str, np.ndarray],
        scenario: Scenario,
        prediction: Optional[Dict[str, Any]] = None,
    ) -> None:
        self.summary = summary
        self.series = series
        self.scenario = scenario
        self.prediction = prediction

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


def run(
    scenario: Scenario, *, log_rate_hz: Union[float, int] = 10.0, analytic: bool = False
) -> Result:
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
        analytic: also predict the errors with the analytic model over the same truth, as
            ``sinsrot run --analytic``: ``summary`` gains the ``pred_`` columns and
            :attr:`Result.prediction` holds the predicted series (see :func:`predict`).

    Returns:
        The :class:`Result`: ``summary`` (the CLI's ``summary.json``), ``series`` and, with
        ``analytic=True``, ``prediction``.

    Raises:
        ValueError: a run longer than 10⁹ IMU samples, more than 2·10⁶ logged samples, or a
            bad ``log_rate_hz``.
        TypeError: ``scenario`` is not a :class:`Scenario`, ``analytic`` not a bool,
            ``log_rate_hz`` not a number.
        RuntimeError: the run's self-alignment (``nav.init = "self-align"``) failed, e.g.
            its filter lost positive definiteness; nothing ran.
        KeyboardInterrupt: Ctrl-C.

    Warns:
        UserWarning: with ``analytic=True``, where the prediction is past the linear
            model's regime (the note ``sinsrot run --analytic`` prints).
    """
    summary, series, prediction = _core.run(scenario, log_rate_hz, analytic)
    return Result(
        summary, series, scenario, None if prediction is None else _prediction(*prediction)
    )


def predict(scenario: Scenario, log_rate_hz: Union[float, int, None] = None) -> Dict[str, Any]:
    """The analytic prediction of a scenario's navigation errors, without simulating it.

    A linear error-state model is propagated along the scenario's truth: the predicted mean
    error (the response to the deterministic sensor and turntable errors) and its 1σ (from
    the random errors) of every quantity. It does not depend on the seed. The values equal,
    bit for bit, the ``/analytic`` channel that ``sinsrot run --analytic`` writes into its
    MCAP log, and ``summary`` the ``pred_`` columns of its ``summary.json``.

    The model runs with the GIL released; Ctrl-C (SIGINT) stops it and raises
    ``KeyboardInterrupt``, as :func:`run`.

    Args:
        scenario: the scenario to predict.
        log_rate_hz: rate of the predicted samples, Hz (> 0), at the instants :func:`run`
            would log at that rate; None: 10 Hz, the CLI's default ``--log-rate``.

    Returns:
        ``{name: numpy.ndarray of float64}`` for every name of :func:`prediction_columns`
        (``time_s``, ``<name>_err_<unit>``, ``<name>_err_<unit>_sigma``), plus ``summary``:
        a dict of the ``pred_`` statistics (``pred_max_…``, ``pred_time_of_max_…``,
        ``pred_final_…``, ``pred_rms_…``, ``pred_sigma_final_…``, ``pred_sigma_max_…``; NaN
        or ±inf where not finite).

    Raises:
        ValueError: a run longer than 10⁹ IMU samples, more than 2·10⁶ predicted samples, or
            a bad ``log_rate_hz``.
        TypeError: ``scenario`` is not a :class:`Scenario`, ``log_rate_hz`` not a number.
        KeyboardInterrupt: Ctrl-C.

    Warns:
        UserWarning: where the prediction is past the linear model's regime (the note
            ``sinsrot run --analytic`` prints).
    """
    summary, series = _core.predict(scenario, log_rate_hz)
    return _prediction(summary, series)
