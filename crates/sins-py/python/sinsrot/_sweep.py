"""Sweeps: :func:`sweep`, on local threads or a ``dask.distributed`` cluster."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Dict, List, Mapping, Optional, Sequence, Union

from . import _core
from ._core import Scenario
from ._frame import frame

if TYPE_CHECKING:  # pragma: no cover
    import pandas  # type: ignore[import-untyped]

__all__ = ["sweep"]

Number = Union[float, int]


# The default table rate; a `vary` of a key it sets replaces it (see `sweep`).
_DEFAULT_RATE = (6.0,)
# The keys the rate list sets (the core refuses to vary them beside a given rate list).
_RATE_KEYS = ("turntable.rate_dps", "turntable.schedule", "turntable")


def _simulate_task(
    run_toml: str,
    twin_toml: str,
    run_id: str,
    motion: str,
    analytic: bool = False,
    varied: Sequence[str] = (),
) -> Dict[str, Any]:
    """One sweep run on a cluster worker: its summary row (as a local sweep computes it)."""
    return _core.simulate_row_toml(run_toml, twin_toml, run_id, motion, analytic, list(varied))


def sweep(
    *,
    gyro: Union[Number, Sequence[Number], None],
    tilt: Union[Sequence[Number], Sequence[Sequence[Number]], None],
    tilt_sf: Union[Sequence[Number], Sequence[Sequence[Number]], None] = None,
    motion: Union[str, Sequence[str]] = ("static", "land", "air"),
    rate_dps: Union[Number, Sequence[Number], None] = _DEFAULT_RATE,
    duration_s: Optional[Number] = None,
    runs: int = 1,
    seed: int = 0,
    overrides: Optional[Mapping[str, Any]] = None,
    client: Any = None,
    mode: Union[str, Sequence[str], None] = None,
    structure: Union[str, Sequence[str], None] = None,
    imu_rate_hz: Optional[Number] = None,
    scenario: Optional[Scenario] = None,
    jobs: Optional[int] = None,
    analytic: bool = False,
    vary: Optional[Mapping[str, Sequence[Any]]] = None,
    scheme: Union[str, Sequence[str], None] = None,
    yes: bool = False,
) -> "pandas.DataFrame":
    """The Cartesian product of parameter lists, each run with its coincident-frame twin.

    The rows equal those of the CLI's ``summary.csv`` (and ``summary.json``) for the same
    ``sinsrot sweep``: the core expands the sweep (``sins_core::sweep::expand``) in a fixed
    order (motion, gyro, tilt, tilt_sf, rate, mode, structure, the ``vary`` keys in their
    order, seed) and every row holds the run's parameters, its varied keys, its statistics
    and ``delta_<stat>`` = run − twin (the twin has every tilt zero: the delta is what the
    misalignment itself costs). An empty list (or None) keeps the base scenario's value.

    Args:
        gyro: gyro grades, °/h: the constant bias of every gyro (each in [0, 3600]);
            ``--gyro``.
        tilt: g-s tilt triples [α, β, γ], ° (each |x| ≤ 10); one triple or a list of them;
            ``--tilt``.
        tilt_sf: s-f tilt triples [a, b, c], °; ``--tilt-sf``.
        motion: shipped scenarios: "static", "land", "air"; ``--motion``.
        rate_dps: table rates, °/s (|x| ≤ 360): continuous rotation at that rate, 0 = no
            rotation; ``--rate``. Left at its default, it gives way to a ``vary`` of
            ``turntable.rate_dps`` or ``turntable.schedule`` (given explicitly, such a
            ``vary`` is refused, as on the command line).
        duration_s: duration of every run, s; ``--duration``.
        runs: Monte Carlo runs per combination, seeds ``seed``, ``seed + 1``, …; ``--runs``.
        seed: the first seed; ``--seed``.
        overrides: ``{dotted key: value}`` applied to every run before the sweep's own (as
            :meth:`Scenario.with_overrides`); ``--set``.
        client: a ``dask.distributed.Client``: one task per run on its workers, gathered in
            order (results identical to a local sweep). None runs locally on threads.
        mode: fidelity modes "equivalent", "physical"; ``--mode``.
        structure: sensor placements "modified", "traditional"; ``--structure``.
        imu_rate_hz: IMU rate of every run, Hz; ``--imu-rate``.
        scenario: sweep this scenario instead of the shipped ones (rows labelled with its
            ``label``); ``--scenario``. Then ``motion`` must be left at its default.
        jobs: local threads (default: all cores); results do not depend on it.
        analytic: also predict every run with the analytic model, as ``--analytic``: each
            row gains the ``pred_`` columns after the others. Monte Carlo runs of one
            combination share one prediction (it does not depend on the seed); local and
            cluster sweeps give the same rows.
        scheme: named schemes ("4-stage", "16-position", …) commanding the table instead
            of its schedule; ``--scheme``. A ``scheme`` column says which (given, the
            default ``rate_dps`` gives way to it).
        vary: ``{dotted key: [values]}``: any scenario key swept over its values, as
            ``--vary KEY=V1;V2;…`` (values converted as ``overrides`` converts them, so
            ``{"imu.accel.bias_ug": [[10, 10, 10], [100, 100, 100]]}`` or
            ``{"turntable.rate_dps": [3, 6, 9]}``); Cartesian with the other lists, the
            first key outermost, after ``structure`` and before the seeds. Each key becomes
            a column named after it in canonical form (``segment[1].duration_s``), after
            the parameter columns, holding the value in force: a number as float64, any
            other value as text (a word as the word, a list as its TOML literal, e.g.
            ``"[10.0, 10.0, 10.0]"``); ``duration_s`` is a column already and is not
            repeated. A key varied twice, also set by ``overrides`` or by a list given here
            (e.g. ``imu.gyro.bias_dph`` beside ``gyro``), ``seed``, or an empty list of
            values is refused.
        yes: start even above 1,000 runs or 1,000 simulated run-hours (``--yes``; a
            typo that multiplies a sweep would otherwise start days of work unseen).

    Returns:
        One row per run in expansion order, columns in the order of the CLI's
        ``summary.csv``: ``run_id``, ``motion``, ``structure``, ``mode``, ``scheme`` (text),
        ``seed`` (int64), every other column float64 (NaN or ±inf where a statistic is not finite;
        the CLI's ``summary.json`` writes those as null).

        A ``pandas.DataFrame`` with a default integer index (pandas is a dependency of the
        package: a plain ``pip install`` brings it). ``dict(zip(f.columns, (f[c].to_numpy()
        for c in f.columns)))`` is the dict of NumPy columns that ``sweep`` returned without
        pandas before it was required.

    Raises:
        ScenarioError: a value the CLI refuses (a ``ValueError``), with the core's message
            and its ``key``, ``value`` and ``allowed`` (e.g. ``gyro=-1``, a NaN, an unknown
            motion, mode or key, a tilt that is not three angles in [-10, 10]°, a ``vary``
            key that is unknown, varied twice or set elsewhere, or has no values).
        ValueError: more than 10⁵ runs, a run beyond the IMU-sample limit, or both
            ``motion`` and ``scenario``.
        WorkLimitError: above 1,000 runs or 1,000 simulated run-hours without
            ``yes=True`` (a ``ValueError``; nothing was started).
        TypeError: an argument of the wrong kind (a str where numbers go, ``analytic`` not
            a bool), naming it.
        KeyboardInterrupt: Ctrl-C during a local sweep (every thread stops).
    """
    if rate_dps is _DEFAULT_RATE and scheme is not None:
        # A scheme commands the table instead of the schedule that rate_dps sets.
        rate_dps = None
    if rate_dps is _DEFAULT_RATE and vary is not None:
        keys = vary.keys() if hasattr(vary, "keys") else [k for k, _ in vary]
        if any(isinstance(k, str) and k.strip() in _RATE_KEYS for k in keys):
            rate_dps = None
    plan = _core.plan_sweep(
        gyro=gyro,
        tilt=tilt,
        tilt_sf=tilt_sf,
        motion=motion,
        rate_dps=rate_dps,
        duration_s=duration_s,
        runs=runs,
        seed=seed,
        overrides=overrides,
        mode=mode,
        structure=structure,
        imu_rate_hz=imu_rate_hz,
        scenario=scenario,
        jobs=jobs,
        analytic=analytic,
        vary=vary,
        scheme=scheme,
        yes=yes,
    )
    return frame(plan.run() if client is None else _sweep_on(client, plan))


def _sweep_on(client: Any, plan: "_core.SweepPlan") -> List[Dict[str, Any]]:
    """One task per run on ``client``'s workers; the rows in expansion order."""
    tasks = plan.tasks()
    if not tasks:
        return []
    run_tomls, twin_tomls, run_ids, motions, analytic, varied = (list(c) for c in zip(*tasks))
    # The key names what is computed: a run with and without the prediction are two tasks.
    prefix = "sinsrot-analytic" if plan.analytic else "sinsrot"
    futures = client.map(
        _simulate_task,
        run_tomls,
        twin_tomls,
        run_ids,
        motions,
        analytic,
        varied,
        key=[f"{prefix}-{rid}" for rid in run_ids],
    )
    try:
        return list(client.gather(futures))
    except BaseException:
        client.cancel(futures)
        raise
