"""The self-alignment alone: :func:`align`, the history of ``sinsrot align``."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from . import _core
from ._core import Scenario
from ._frame import frame

if TYPE_CHECKING:  # pragma: no cover
    import pandas  # type: ignore[import-untyped]

__all__ = ["align"]


def align(scenario: Scenario, **set: Any) -> "pandas.DataFrame":
    """The self-alignment of ``scenario`` (``nav.init = "self-align"``, set first), as
    ``sinsrot align``: the same core entry point the run uses before it navigates.

    Args:
        scenario: a :class:`Scenario`; its ``[alignment]`` keys apply.
        **set: scenario overrides, ``{dotted key: value}`` as
            :meth:`Scenario.with_overrides` (``align(s, **{"alignment.table": "still"})``),
            applied after ``nav.init = "self-align"``.

    Returns:
        The 1 Hz history: ``t_s``, ``stage`` (``coarse``/``fine``), ``phi_{e,n,u}_arcsec``
        (the aligned frame against truth), ``body_phi_{e,n,u}_arcsec``,
        ``sigma_{e,n,u}_arcsec`` (NaN in the coarse stage), ``gyro_bias_{x,y,z}_dph`` and
        ``accel_bias_{x,y,z}_ug`` (estimates, in the sensor frame): a ``pandas.DataFrame``
        whose ``attrs`` hold the final values under the keys of ``align.json``
        (``phi_arcsec``, ``body_phi_arcsec``, ``sigma_arcsec``, ``closed_form_arcsec``,
        ``gyro_bias_estimate_dph``, ``accel_bias_estimate_ug``, ``heading_err_arcsec``,
        ``duration_s``, ``table``, ``mode``).

    Raises:
        ScenarioError: a bad override or ``[alignment]`` value (naming the key).
        RuntimeError: the filter lost positive definiteness.
        TypeError: ``scenario`` is not a :class:`Scenario`.
    """
    s = scenario.with_overrides({"nav.init": "self-align", **set})
    rows, final = _core.align(s)
    return frame(rows, final)
