"""Reading the MCAP logs that the ``sinsrot`` CLI writes (via the ``mcap`` package)."""

from __future__ import annotations

import json
import os
from typing import Any, Dict, List, Union

import numpy as np

__all__ = ["read_mcap", "read_mcap_metadata"]

PathLike = Union[str, "os.PathLike[str]"]


def _reader(f: Any) -> Any:
    try:
        from mcap.reader import make_reader
    except ImportError as e:  # pragma: no cover - mcap is a dependency
        raise ImportError("read_mcap needs the mcap package: pip install mcap") from e
    return make_reader(f)


def _flatten(value: Any, prefix: str, out: Dict[str, Any]) -> None:
    """Nested objects become dotted keys (``timestamp.sec``); lists stay values."""
    if isinstance(value, dict):
        for k, v in value.items():
            _flatten(v, f"{prefix}.{k}" if prefix else k, out)
    else:
        out[prefix] = value


def _column(values: List[Any]) -> np.ndarray:
    """One field over all messages of a topic as the most specific array.

    bool → bool; int → int64; numbers (null → NaN) → float64; lists of numbers → 2-D
    float64 (one row per message); anything else (str, mixed) → object.
    """
    present = [v for v in values if v is not None]
    if present and all(isinstance(v, bool) for v in present) and len(present) == len(values):
        return np.array(values, dtype=bool)
    if present and all(isinstance(v, int) and not isinstance(v, bool) for v in present):
        if len(present) == len(values):
            return np.array(values, dtype=np.int64)
        return np.array([np.nan if v is None else float(v) for v in values])
    if all(v is None or (isinstance(v, (int, float)) and not isinstance(v, bool)) for v in values):
        return np.array([np.nan if v is None else v for v in values], dtype=np.float64)
    if present and all(isinstance(v, list) for v in values):
        lengths = {len(v) for v in values}
        numeric = all(
            isinstance(x, (int, float)) and not isinstance(x, bool) or x is None
            for v in values
            for x in v
        )
        if len(lengths) == 1 and numeric:
            rows = [[np.nan if x is None else x for x in v] for v in values]
            return np.array(rows, dtype=np.float64).reshape(len(values), lengths.pop())
    out = np.empty(len(values), dtype=object)
    out[:] = values
    return out


def _numeric_fields(schema: Any) -> List[str]:
    """The top-level ``number`` fields a JSON schema declares (none for other encodings)."""
    if schema is None or getattr(schema, "encoding", None) != "jsonschema":
        return []
    try:
        props = json.loads(schema.data).get("properties", {})
    except (ValueError, AttributeError):
        return []
    return [k for k, v in props.items() if isinstance(v, dict) and v.get("type") == "number"]


def read_mcap(path: PathLike) -> Dict[str, Dict[str, np.ndarray]]:
    """Every topic of an MCAP file written by ``sinsrot run`` or ``sinsrot sweep``.

    Returns ``{topic: {field: numpy.ndarray}}`` with one entry per message in log-time order:
    ``log_time_s`` (the message's log time, simulation time in s), then the message's JSON
    fields, nested objects flattened with dots (``timestamp.sec``, ``translation.x``,
    ``rotation.w``), list fields as 2-D arrays (``position_covariance`` is (N, 9),
    ``delta_theta_rad`` (N, 3)), integer fields as int64, string fields (``frame_id``) as
    object arrays. The topics (units in the field names, see the CLI's README):

    - ``/errors``: every error quantity, ``<name>_err_<unit>`` (°, m, m/s);
    - ``/truth/fix``, ``/nav/fix``: foxglove.LocationFix, ``latitude``, ``longitude`` (°),
      ``altitude`` (m), ``heading`` (rad, clockwise from north), ``velocity.x/y/z`` (m/s, ENU);
    - ``/truth/pose``, ``/nav/pose``: foxglove.FrameTransform, ``translation`` (m, ENU from the
      start point) and ``rotation`` (quaternion x, y, z, w of C_b^n);
    - ``/turntable``: ``angle_deg``, ``rate_dps``, ``encoder_deg``;
    - ``/imu``: ``delta_theta_rad``, ``delta_v_mps`` (the increments the mechanization used);
    - ``/analytic`` (``--analytic`` only): the analytic prediction at the ``/errors`` instants,
      ``<name>_err_<unit>`` (predicted mean) and ``<name>_err_<unit>_sigma`` (1σ), the
      arrays of :func:`sinsrot.predict`.

    JSON has no NaN: the CLI leaves a value that is not finite out of its ``/errors`` and
    ``/analytic`` messages (older logs wrote a NaN error as null). Both read back as NaN: a
    ``number`` field that the channel's schema declares is a float64 column even where (or
    when every message) leaves it out.

    Raises:
        ValueError: the file is not MCAP, or a channel's messages are not JSON.
        OSError: the file cannot be read.
    """
    rows: Dict[str, List[Dict[str, Any]]] = {}
    declared: Dict[str, List[str]] = {}
    with open(os.fspath(path), "rb") as f:
        try:
            reader = _reader(f)
            summary = reader.get_summary()
            if summary is not None:
                for ch in sorted(summary.channels.values(), key=lambda c: c.id):
                    rows.setdefault(ch.topic, [])
                    declared[ch.topic] = _numeric_fields(summary.schemas.get(ch.schema_id))
            for schema, channel, message in reader.iter_messages(log_time_order=True):
                if channel.topic not in declared:
                    declared[channel.topic] = _numeric_fields(schema)
                if channel.message_encoding != "json":
                    raise ValueError(
                        f"`{os.fspath(path)}`: topic `{channel.topic}` has message encoding "
                        f"`{channel.message_encoding}`, expected `json`"
                    )
                flat: Dict[str, Any] = {"log_time_s": message.log_time / 1e9}
                try:
                    decoded = json.loads(message.data)
                except ValueError as e:
                    raise ValueError(
                        f"`{os.fspath(path)}`: a message on `{channel.topic}` is not JSON: {e}"
                    ) from e
                _flatten(decoded, "", flat)
                rows.setdefault(channel.topic, []).append(flat)
        except (ValueError, ImportError):
            raise
        except Exception as e:  # the mcap package's own errors
            raise ValueError(f"`{os.fspath(path)}` is not a complete MCAP file: {e}") from e
    out: Dict[str, Dict[str, np.ndarray]] = {}
    for topic, msgs in rows.items():
        keys: Dict[str, None] = {"log_time_s": None}
        for m in msgs:
            keys.update(dict.fromkeys(m))
        columns = {k: _column([m.get(k) for m in msgs]) for k in keys}
        for k in declared.get(topic, []):
            if k not in columns:
                columns[k] = np.full(len(msgs), np.nan)
        out[topic] = columns
    return out


def read_mcap_metadata(path: PathLike) -> Dict[str, Dict[str, str]]:
    """The metadata records of an MCAP file: ``{name: {key: value}}``.

    The CLI writes ``scenario`` (``toml``: the resolved scenario, ``name``: the run's name) and
    ``sinsrot`` (``version``, ``imu_full_rate``); ``Scenario.from_toml(meta["scenario"]["toml"])``
    gives back the scenario of the run.
    """
    with open(os.fspath(path), "rb") as f:
        try:
            reader = _reader(f)
            return {m.name: dict(m.metadata) for m in reader.iter_metadata()}
        except ImportError:
            raise
        except Exception as e:
            raise ValueError(f"`{os.fspath(path)}` is not a complete MCAP file: {e}") from e
