"""Reading an MCAP log of a run back into NumPy arrays, for those who do not open Foxglove.

The log (``orbhls run --out``, ``Scenario.run(log=...)``) holds protobuf messages whose
schemas are in the file; :func:`read_log` decodes every message with its schema (through the
``mcap`` and ``mcap-protobuf-support`` packages: ``pip install orbhls[log]``) and gives, per
channel, one array per field, one row per message::

    from orbhls.log import read_log

    log = read_log("run.mcap")
    log["/orbital_state"]["q"]          # (k, n) joint positions, rad
    log["/orbital_state"]["t"]          # (k,) simulated time, s
    log["/orbital_state"]["log_time"]   # (k,) the messages' time stamps, ns
    log["/tf"]["hls/spacecraft.translation"]  # (k, 3), m

The fields keep the names of the schemas (``crates/sim/src/log.rs`` lists them with their
units): a nested message's fields are joined with dots (``g_b.position`` (k, 3),
``g_b.orientation.w`` (k,), ``facility.wrench`` (k, 6) on ``/contact``); a repeated field is
a column per element. A field that no message of a channel has (``vehicle`` on a fixed-base
facility) is not in the dict; an optional field that some messages lack is NaN there.
``/tf`` (``foxglove.FrameTransforms``) is given per frame: ``FRAME.translation`` (k, 3),
``FRAME.rotation`` (k, 4, ``x, y, z, w``) and ``FRAME.parent_frame_id`` (k,).

The scene (``/scene`` and ``/scene/wrenches``, ``foxglove.SceneUpdate``) is given per
entity: ``ENTITY.frame_id`` (k,), ``ENTITY.frame_locked`` (k,) and each primitive's fields
under ``ENTITY.KIND.J.`` (``KIND`` one of ``arrows``, ``cubes``, ``spheres``, ``cylinders``,
``models``, ``J`` its index), Foxglove's vectors, quaternions and colours as arrays::

    log["/scene/wrenches"]["facility/ft_force.arrows.0.pose.orientation"]  # (k, 4)
    log["/scene/wrenches"]["facility/ft_force.arrows.0.shaft_length"]      # (k,), m
    log["/scene"]["hls/link_1.cylinders.0.size"]                            # (k, 3), m

A message without that primitive (an arrow not drawn) is NaN there.
"""

from __future__ import annotations

import os
from collections.abc import Iterable
from typing import Any

import numpy as np

__all__ = ["read_log"]

_TF_SCHEMA = "foxglove.FrameTransforms"
_SCENE_SCHEMA = "foxglove.SceneUpdate"
# Foxglove's small messages given as arrays, their fields in order.
_VECTORS = {
    "foxglove.Vector3": ("x", "y", "z"),
    "foxglove.Point3": ("x", "y", "z"),
    "foxglove.Quaternion": ("x", "y", "z", "w"),
    "foxglove.Color": ("r", "g", "b", "a"),
}


def _repeated(field: Any) -> bool:
    is_repeated = getattr(field, "is_repeated", None)
    if is_repeated is not None:
        return bool(is_repeated)
    return field.label == field.LABEL_REPEATED


def _flatten(msg: Any, prefix: str, out: dict[str, Any]) -> None:
    """The leaves of `msg` under dotted names."""
    for field in msg.DESCRIPTOR.fields:
        name = prefix + field.name
        value = getattr(msg, field.name)
        vector = field.message_type is not None and _VECTORS.get(field.message_type.full_name)
        if vector and not _repeated(field):
            if msg.HasField(field.name):
                out[name] = [getattr(value, k) for k in vector]
        elif field.type == field.TYPE_MESSAGE:
            if _repeated(field):
                for i, m in enumerate(value):
                    _flatten(m, f"{name}.{i}.", out)
            elif msg.HasField(field.name):
                _flatten(value, name + ".", out)
        elif _repeated(field):
            out[name] = list(value)
        elif field.has_presence and not msg.HasField(field.name):
            continue
        else:
            out[name] = value


def _frames(msg: Any, out: dict[str, Any]) -> None:
    """A `foxglove.FrameTransforms` per frame."""
    for e in msg.transforms:
        p, r = e.translation, e.rotation
        out[f"{e.child_frame_id}.translation"] = [p.x, p.y, p.z]
        out[f"{e.child_frame_id}.rotation"] = [r.x, r.y, r.z, r.w]
        out[f"{e.child_frame_id}.parent_frame_id"] = e.parent_frame_id


def _entities(msg: Any, out: dict[str, Any]) -> None:
    """A `foxglove.SceneUpdate` per entity."""
    for e in msg.entities:
        leaves: dict[str, Any] = {}
        _flatten(e, "", leaves)
        for name, value in leaves.items():
            if name != "id" and not name.startswith(("timestamp.", "lifetime.")):
                out[f"{e.id}.{name}"] = value


def _column(values: list[Any]) -> np.ndarray:
    """One field's column; rows without it are NaN."""
    present = [v for v in values if v is not None]
    if len(present) < len(values):
        width = np.shape(present[0])
        filler = np.full(width, np.nan) if width else np.nan
        values = [filler if v is None else v for v in values]
    try:
        return np.asarray(values)
    except ValueError:  # rows of different lengths
        column = np.empty(len(values), dtype=object)
        column[:] = [np.asarray(v) for v in values]
        return column


def read_log(
    path: str | os.PathLike[str], topics: Iterable[str] | None = None
) -> dict[str, dict[str, np.ndarray]]:
    """Reads the MCAP log at `path` into arrays: ``{channel: {field: array}}``.

    Args:
        path: the log (``orbhls run --out``, ``Scenario.run(log=...)``).
        topics: only these channels (all by default).

    Returns:
        Per channel, in the order of its first message: ``"log_time"`` (k,) ``uint64``, the
        messages' time stamps (ns, the simulated time), and one array per field, its first
        axis the k messages in the order of the log (see the module's doc for the names).

    Raises:
        ImportError: the ``mcap`` or ``mcap-protobuf-support`` package is missing.
        OSError: the file cannot be read.
        mcap.exceptions.McapError: it is not an MCAP file.
        ValueError: a channel whose encoding is not protobuf.
    """
    try:
        from mcap.reader import make_reader
        from mcap_protobuf.decoder import DecoderFactory
    except ImportError as e:
        raise ImportError(
            "reading orbhls logs needs the mcap and mcap-protobuf-support packages "
            "(pip install orbhls[log])"
        ) from e
    wanted = None if topics is None else set(topics)
    rows: dict[str, list[dict[str, Any]]] = {}
    times: dict[str, list[int]] = {}
    with open(path, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        for schema, channel, message, decoded in reader.iter_decoded_messages(
            topics=None if wanted is None else sorted(wanted)
        ):
            if channel.message_encoding != "protobuf":
                raise ValueError(
                    f"{path}: channel {channel.topic} is encoded as "
                    f"{channel.message_encoding!r}, not protobuf"
                )
            leaves: dict[str, Any] = {}
            if schema is not None and schema.name == _TF_SCHEMA:
                _frames(decoded, leaves)
            elif schema is not None and schema.name == _SCENE_SCHEMA:
                _entities(decoded, leaves)
            else:
                _flatten(decoded, "", leaves)
            rows.setdefault(channel.topic, []).append(leaves)
            times.setdefault(channel.topic, []).append(message.log_time)
    log: dict[str, dict[str, np.ndarray]] = {}
    for topic, msgs in rows.items():
        names: dict[str, None] = {}
        for m in msgs:
            names.update(dict.fromkeys(m))
        fields = {"log_time": np.asarray(times[topic], dtype=np.uint64)}
        for name in names:
            fields[name] = _column([m.get(name) for m in msgs])
        log[topic] = fields
    return log
