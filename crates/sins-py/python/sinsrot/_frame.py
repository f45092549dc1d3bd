"""Rows of the core as ``pandas.DataFrame``\\ s: what :func:`sinsrot.sweep`,
:func:`sinsrot.budget` and :func:`sinsrot.tolerance` return.

pandas is a required dependency of the package; it is imported here when a frame is first
made, not when ``sinsrot`` is imported (importing pandas takes a noticeable fraction of a
second).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Dict, List, Mapping, Optional

import numpy as np

if TYPE_CHECKING:  # pragma: no cover
    import pandas  # type: ignore[import-untyped]

__all__ = ["columns", "frame"]


def columns(rows: List[Dict[str, Any]]) -> Dict[str, np.ndarray]:
    """The rows as one array per column, in the rows' column order.

    Text columns are object arrays of str, the seed int64, every other column float64.
    """
    if not rows:
        return {}
    out: Dict[str, np.ndarray] = {}
    for name, first in rows[0].items():
        values = [r[name] for r in rows]
        if isinstance(first, str):
            column = np.empty(len(values), dtype=object)
            column[:] = values
        elif isinstance(first, int):
            column = np.array(values, dtype=np.int64)
        else:
            column = np.array(values, dtype=np.float64)
        out[name] = column
    return out


def frame(
    rows: List[Dict[str, Any]], attrs: Optional[Mapping[str, Any]] = None
) -> "pandas.DataFrame":
    """The rows as a ``pandas.DataFrame`` with a default integer index (the column types
    of :func:`columns`), with ``attrs`` in its ``attrs``."""
    try:
        import pandas as pd
    except ImportError as e:
        raise ImportError(
            "sinsrot needs pandas, a dependency of the package that is missing here "
            "(installed with --no-deps, or removed since): pip install pandas"
        ) from e
    out = pd.DataFrame(columns(rows))
    if attrs:
        out.attrs.update(attrs)
    return out
