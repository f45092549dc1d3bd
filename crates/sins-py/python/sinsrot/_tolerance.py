"""Calibration tolerances: :func:`tolerance`, the rows of ``sinsrot tolerance``."""

from __future__ import annotations

from typing import TYPE_CHECKING, Optional

from . import _core
from ._core import Scenario
from ._frame import frame

if TYPE_CHECKING:  # pragma: no cover
    import pandas  # type: ignore[import-untyped]

__all__ = ["tolerance"]


def tolerance(
    scenario: Scenario, budget: str, *, jobs: Optional[int] = None, yes: bool = False
) -> "pandas.DataFrame":
    """How well must each angle of the turntable be calibrated, as ``sinsrot tolerance``.

    For each angle of the geometry alone (g-s α, β, γ; s-f a, b, c; the fixed layer's
    mounting x, y, z; the encoder offset; on a dual-axis table also the outer bearing's tilt
    a, b, c and the outer encoder's offset, the s-f tilt being there the inner/outer
    non-orthogonality), the largest calibration residual whose own cost (the run with the
    residual less the perfectly calibrated run, same seed) keeps the budgeted quantity inside
    the budget; then the largest residual magnitude in the worst direction of all of them
    together. From the linear model, each confirmed by a simulation at that residual
    (``simulated``, which equals the budget to the model's accuracy).

    Args:
        scenario: a :class:`Scenario` in the physical mode (``nav.mode = "physical"``).
        budget: ``"<q>_err_<unit>=MAX"`` bounds the largest |cost| over the run,
            ``"final_<q>_err_<unit>=MAX"`` the one at the end (e.g. ``"heading_err_deg=0.05"``).
        jobs: threads (default: all cores); results do not depend on it.
        yes: start even above 1,000 runs or 1,000 simulated run-hours (the predictions
            and simulations of a long run can pass them; ``--yes``).

    Returns:
        One row per angle (10 on a single-axis table, 14 on a dual-axis one), then
        ``"worst direction"``, with columns ``label``, ``key``
        (``nav.calibration.residual_gs_arcsec[0]`` …, ``all``), ``sign`` (+1 or −1:
        the residual's sign that reaches the budget first; NaN for the worst direction or
        where it is not reached), ``tolerance_arcsec``, ``simulated`` (the budget's unit) and
        ``simulated_over_budget`` (NaN where the budget is not reached within ±3600″): a
        ``pandas.DataFrame`` whose ``attrs`` hold the budget (``budget_key``, ``quantity``,
        ``final``, ``limit``), ``max_arcsec`` and ``baseline_largest_angle_rad``.

    Raises:
        ValueError: a budget that is not ``KEY=MAX`` with a known quantity that has a maximum
            and a finite bound > 0, a scenario not in the physical mode, a run too long (each
            message names the key, the value and what is allowed, as the CLI's).
        WorkLimitError: above 1,000 runs or 1,000 simulated run-hours without
            ``yes=True`` (a ``ValueError``; nothing was started).
        TypeError: ``scenario`` is not a :class:`Scenario`, ``jobs`` not an integer.
        KeyboardInterrupt: Ctrl-C.
    """
    rows, meta = _core.tolerance(scenario, budget, jobs, yes)
    return frame(rows, meta)
