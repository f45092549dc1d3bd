"""Sweeps: :func:`sweep`, on local threads or a ``dask.distributed`` cluster."""

from __future__ import annotations

import numbers
import operator
from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Union

from . import _core
from ._core import Scenario
from ._run import _check_flag

__all__ = ["sweep"]

_MOTIONS = ("static", "land", "air")

Number = Union[float, int]


def _floats(name: str, values: Any, unit: str) -> List[float]:
    """A list of floats from None (empty), a number or an iterable of numbers."""
    if values is None:
        return []
    if isinstance(values, (numbers.Real, str)):
        values = [values]
    out = []
    for x in values:
        if isinstance(x, bool) or not isinstance(x, numbers.Real):
            raise TypeError(f"{name}: expected numbers ({unit}), got {x!r}")
        out.append(float(x))
    return out


def _float(name: str, value: Any, unit: str) -> Optional[float]:
    """None or one number."""
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name}: expected a number ({unit}) or None, got {value!r}")
    return float(value)


def _triples(name: str, values: Any) -> List[List[float]]:
    """A list of angle triples (°) from None, one triple or an iterable of triples."""
    if values is None:
        return []
    values = list(values.tolist() if hasattr(values, "tolist") else values)
    if values and all(isinstance(x, numbers.Real) for x in values):
        values = [values]  # one triple
    out = []
    for t in values:
        if isinstance(t, (str, bytes)) or not isinstance(t, Iterable):
            raise TypeError(f"{name}: expected triples [x, y, z] of angles in degrees, got {t!r}")
        out.append(_floats(name, list(t), "°"))
    return out


def _words(name: str, values: Any) -> List[str]:
    """A list of str from None, a str or an iterable of str."""
    if values is None:
        return []
    if isinstance(values, str):
        return [values]
    out = []
    for w in values:
        if not isinstance(w, str):
            raise TypeError(f"{name}: expected words (str), got {w!r}")
        out.append(w)
    return out


def _index(name: str, value: Any) -> int:
    try:
        return operator.index(value)
    except TypeError:
        raise TypeError(f"{name}: expected an integer, got {value!r}") from None


def _simulate_task(
    run_toml: str, twin_toml: str, run_id: str, motion: str, analytic: bool = False
) -> Dict[str, Any]:
    """One sweep run on a cluster worker: its summary row (as a local sweep computes it)."""
    return _core.simulate_row_toml(run_toml, twin_toml, run_id, motion, analytic)


def sweep(
    *,
    gyro: Union[Number, Sequence[Number], None],
    tilt: Union[Sequence[Number], Sequence[Sequence[Number]], None],
    tilt_sf: Union[Sequence[Number], Sequence[Sequence[Number]], None] = None,
    motion: Union[str, Sequence[str]] = _MOTIONS,
    rate_dps: Union[Number, Sequence[Number], None] = (6.0,),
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
) -> List[Dict[str, Any]]:
    """The Cartesian product of parameter lists, each run with its coincident-frame twin.

    The rows equal those of the CLI's ``summary.csv`` (and ``summary.json``) for the same
    ``sinsrot sweep``: the core expands the sweep (``sins_core::sweep::expand``) in a fixed
    order (motion, gyro, tilt, tilt_sf, rate, mode, structure, seed) and every row holds the
    run's parameters, its statistics and ``delta_<stat>`` = run − twin (the twin has every
    tilt zero: the delta is what the misalignment itself costs). An empty list (or None)
    keeps the base scenario's value.

    Args:
        gyro: gyro grades, °/h: the constant bias of every gyro (each in [0, 3600]);
            ``--gyro``.
        tilt: g-s tilt triples [α, β, γ], ° (each |x| ≤ 10); one triple or a list of them;
            ``--tilt``.
        tilt_sf: s-f tilt triples [a, b, c], °; ``--tilt-sf``.
        motion: shipped scenarios: "static", "land", "air"; ``--motion``.
        rate_dps: table rates, °/s (|x| ≤ 360): continuous rotation at that rate, 0 = no
            rotation; ``--rate``.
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

    Returns:
        One dict per run in expansion order, keys in the CSV's column order: ``run_id``,
        ``motion``, ``structure``, ``mode`` (str), ``seed`` (int), every other value a float
        (None where a statistic is NaN or infinite, as JSON null).

    Raises:
        ValueError: a value the CLI refuses, with the core's message (e.g. ``gyro=-1``, a NaN,
            an unknown motion or key); more than 10⁵ runs.
        KeyboardInterrupt: Ctrl-C during a local sweep (every thread stops).
    """
    analytic = _check_flag("analytic", analytic)
    if scenario is not None:
        if not isinstance(scenario, Scenario):
            raise TypeError(f"scenario: expected a sinsrot.Scenario, not {type(scenario).__name__}")
        if tuple(_words("motion", motion)) != _MOTIONS:
            raise ValueError("pass either motion (shipped scenarios) or scenario, not both")
    plan = _core.plan_sweep(
        gyro=_floats("gyro", gyro, "°/h"),
        tilt=_triples("tilt", tilt),
        tilt_sf=_triples("tilt_sf", tilt_sf),
        motion=_words("motion", motion),
        rate_dps=_floats("rate_dps", rate_dps, "°/s"),
        duration_s=_float("duration_s", duration_s, "s"),
        runs=_index("runs", runs),
        seed=_index("seed", seed),
        overrides=overrides,
        mode=_words("mode", mode),
        structure=_words("structure", structure),
        imu_rate_hz=_float("imu_rate_hz", imu_rate_hz, "Hz"),
        scenario=scenario,
    )
    if client is None:
        if jobs is not None:
            jobs = _index("jobs", jobs)
            if jobs < 1:
                raise ValueError(
                    f"jobs: {jobs} is not allowed: expected an integer >= 1 (or None: all cores)"
                )
        return plan.run(jobs, analytic)
    return _sweep_on(client, plan, analytic)


def _sweep_on(client: Any, plan: "_core.SweepPlan", analytic: bool) -> List[Dict[str, Any]]:
    """One task per run on ``client``'s workers; the rows in expansion order."""
    tasks = plan.tasks()
    if not tasks:
        return []
    run_tomls, twin_tomls, run_ids, motions = (list(c) for c in zip(*tasks))
    # The key names what is computed: a run with and without the prediction are two tasks.
    prefix = "sinsrot-analytic" if analytic else "sinsrot"
    futures = client.map(
        _simulate_task,
        run_tomls,
        twin_tomls,
        run_ids,
        motions,
        [analytic] * len(run_ids),
        key=[f"{prefix}-{rid}" for rid in run_ids],
    )
    try:
        return list(client.gather(futures))
    except BaseException:
        client.cancel(futures)
        raise
