"""Reading the MCAP logs that the ``sinsrot`` CLI writes (protobuf; JSON logs of earlier versions).

Both functions read through the log crate's reader (``sins-mcap``) in the native module
(``sinsrot._core``), the reader the CLI uses: a JSON log of an earlier version and a protobuf
log of the same run read back as the same arrays, every double bit for bit.
"""

from __future__ import annotations

import os
from typing import Dict, Optional, Sequence, Union

import numpy as np

from . import _core

__all__ = ["read_mcap", "read_mcap_metadata"]

PathLike = Union[str, "os.PathLike[str]"]


def read_mcap(
    path: PathLike, topics: Optional[Sequence[str]] = None
) -> Dict[str, Dict[str, np.ndarray]]:
    """Every topic of an MCAP file written by ``sinsrot run`` or ``sinsrot sweep``, or only
    those in ``topics`` (``read_mcap(path, topics=["/errors"])``: faster, and only what is
    asked for is held in memory).

    Returns ``{topic: {field: numpy.ndarray}}`` with one entry per message in log-time order:
    ``log_time_s`` (the message's log time, simulation time in s), then the message's fields,
    nested objects flattened with dots (``timestamp.sec``, ``translation.x``, ``rotation.w``),
    list fields as 2-D arrays (``delta_theta_rad`` is (N, 3); an empty list is left out),
    integer fields as int64, string fields (``frame_id``) as object arrays. The fields are the
    JSON encoding's whatever the file's encoding: a protobuf timestamp reads as
    ``timestamp.sec`` and ``timestamp.nsec``, a protobuf message as the JSON one of the same
    values. The topics (units in the field names, see the CLI's README):

    - ``/errors``: every error quantity, ``<name>_err_<unit>`` (°, m, m/s);
    - ``/truth/fix``, ``/nav/fix``: foxglove.LocationFix, ``latitude``, ``longitude`` (°),
      ``altitude`` (m), ``heading`` (rad, clockwise from north), ``velocity.x/y/z`` (m/s, ENU);
    - ``/truth/pose``, ``/nav/pose``: foxglove.FrameTransform, ``translation`` (m, ENU from the
      start point) and ``rotation`` (quaternion x, y, z, w of C_b^n);
    - ``/turntable``: ``angle_deg``, ``rate_dps``, ``encoder_deg`` and ``outer_angle_deg``,
      ``outer_rate_dps``, ``outer_encoder_deg`` (the outer axis of a dual-axis table);
    - ``/imu``: ``delta_theta_rad``, ``delta_v_mps`` (the increments the mechanization used);
    - ``/tf``: foxglove.FrameTransforms, ``transforms``, per message the list (as dicts, in an
      object array) of the table's frames: ``truth_body`` → ``table_fixed`` (C_f^b) →
      ``table_rotating`` (C_r^f·R_z(θ)) → ``imu`` (C_g^s), each ``rotation`` the quaternion of
      C_child^parent of the true geometry at the true table angle;
    - ``/analytic`` (``--analytic`` only): the analytic prediction at the ``/errors`` instants,
      ``<name>_err_<unit>`` (predicted mean) and ``<name>_err_<unit>_sigma`` (1σ), the
      arrays of :func:`sinsrot.predict`.

    A value that is not finite reads back as NaN: JSON has no NaN, so the CLI leaves such a
    value out of a JSON message (older logs wrote a NaN error as null), and a protobuf NaN is
    read as left out too. A ``number`` field (``double`` in protobuf) that the channel's
    schema declares is a float64 column even where (or when every message) leaves it out.

    Raises:
        ValueError: the file is not a complete MCAP file, a channel's messages are neither
            JSON nor protobuf with their descriptor set, or a topic of ``topics`` is not in
            the file.
        InputLimitError: a device or a directory, or a pipe past ``MAX_PIPED_MCAP_BYTES``
            (a ``ValueError`` naming the limit; a regular file is read to its length).
        OSError: the file cannot be read.
    """
    if isinstance(topics, str):
        raise TypeError(f"topics: expected a list of topic names, got the string {topics!r}")
    wanted = None if topics is None else [str(t) for t in topics]
    out: Dict[str, Dict[str, np.ndarray]] = _core.read_mcap(os.fspath(path), wanted)
    return out


def read_mcap_metadata(path: PathLike) -> Dict[str, Dict[str, str]]:
    """The metadata records of an MCAP file: ``{name: {key: value}}``.

    The CLI writes ``scenario`` (``toml``: the resolved scenario, ``name``: the run's name) and
    ``sinsrot`` (``version``, ``imu_full_rate``); ``Scenario.from_toml(meta["scenario"]["toml"])``
    gives back the scenario of the run.

    Raises:
        ValueError: the file is not a complete MCAP file.
        InputLimitError: as :func:`read_mcap`.
        OSError: the file cannot be read.
    """
    out: Dict[str, Dict[str, str]] = _core.read_mcap_metadata(os.fspath(path))
    return out
