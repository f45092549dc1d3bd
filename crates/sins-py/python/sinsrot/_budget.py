"""The error budget: :func:`budget`, the rows of ``sinsrot budget``."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Optional

from . import _core
from ._core import Scenario
from ._frame import frame

if TYPE_CHECKING:  # pragma: no cover
    import pandas  # type: ignore[import-untyped]

__all__ = ["budget"]

#: Monte Carlo runs per random source of ``verify=True`` by default (``--runs``).
DEFAULT_RUNS = 50


def budget(
    scenario: Scenario,
    at_s: Optional[float] = None,
    verify: bool = False,
    runs: int = DEFAULT_RUNS,
    jobs: Optional[int] = None,
    sort: str = "horiz",
    yes: bool = False,
    **set: Any,
) -> "pandas.DataFrame":
    """What each error source of ``scenario``, taken alone, contributes to each error, as
    ``sinsrot budget``.

    Every non-zero error term of the resolved scenario (per sensor: bias, scale factor,
    misalignment, turn-on bias, Gauss-Markov, random walks; the table; the initial errors),
    predicted by the linear model in one pass: for a deterministic source its mean error,
    for a random one its 1σ, the largest over the run (``max_…``) and the value at ``at_s``
    (``at_…``), with its share; then two rows of totals (sum of the means, root-sum-square
    of the 1σ). With ``verify``, each deterministic source simulated alone and ``runs``
    Monte Carlo seeds per random source (``sim_max_…``, ``sim_at_…``, ``agrees``).

    Args:
        scenario: a :class:`Scenario`.
        at_s: the instant of the ``at_…`` columns, s (default: the end of the run).
        verify: simulate beside the prediction (``--verify``).
        runs: Monte Carlo runs per random source, at least 2 (``--runs``).
        jobs: threads for ``verify`` (default: all cores); results do not depend on it.
        sort: the quantity the rows are sorted by (``horiz``, ``heading``, … or
            ``horiz_err_m``).
        yes: with ``verify``, start even above 1,000 simulations or 1,000 simulated
            run-hours (``--yes``).
        **set: scenario overrides, ``{dotted key: value}`` as
            :meth:`Scenario.with_overrides` (``budget(s, **{"nav.mode": "physical"})``).

    Returns:
        The rows of ``budget.csv``: columns ``source``, ``key``, ``value``, ``kind``
        (``mean``, ``sigma``, ``interaction``, ``total_mean``, ``total_sigma``), per quantity
        ``max_``/``at_``/``share_``/``sim_max_``/``sim_at_<q>_err_<unit>`` (NaN where there
        is none) and ``agrees``: a ``pandas.DataFrame`` whose ``attrs`` hold ``at_s``,
        ``sort``, ``runs``, ``chi2_ratio_interval`` and ``largest_angle_rad``.

    Raises:
        ValueError: an unknown ``sort``, ``at_s`` outside the run, ``runs`` < 2 with
            ``verify``, a bad override (each message names the key, the value and what is
            allowed, as the CLI's).
        WorkLimitError: ``verify`` above 1,000 simulations or 1,000 simulated run-hours
            without ``yes=True`` (a ``ValueError``; nothing was started).
        TypeError: ``scenario`` is not a :class:`Scenario`.
        KeyboardInterrupt: Ctrl-C.
    """
    if set:
        scenario = scenario.with_overrides(set)
    rows, meta = _core.budget(scenario, at_s, verify, runs, sort, jobs, yes)
    return frame(rows, meta)
