"""Dotted keys into a scenario's nested tables: ``facility.errors.mass``; an integer
segment indexes a list (``obsw.q_goal.3``, ``push.0.start``)."""

from __future__ import annotations

from typing import Any


class KeyPathError(ValueError):
    """A dotted key that does not lead to a value that can be set."""


def split(key: str) -> list[str | int]:
    """The segments of a dotted key, integer segments as ``int``.

    Raises
    ------
    KeyPathError
        An empty key or an empty segment.
    """
    if not isinstance(key, str) or not key:
        raise KeyPathError("a key must be a non-empty string")
    parts: list[str | int] = []
    for seg in key.split("."):
        if not seg:
            raise KeyPathError("empty segment in the dotted key")
        parts.append(int(seg) if seg.isdigit() else seg)
    return parts


def _child(node: Any, seg: str | int, path: str, create: bool) -> Any:
    if isinstance(node, list):
        if not isinstance(seg, int):
            raise KeyPathError(f"`{path}` is a list: `{seg}` must be an index")
        if seg >= len(node):
            raise KeyPathError(f"index {seg} out of range: `{path}` has {len(node)} entries")
        return node[seg]
    if not isinstance(node, dict):
        raise KeyPathError(f"`{path}` is not a table (it holds {node!r})")
    name = str(seg)
    if name not in node:
        if not create:
            raise KeyPathError(f"`{path}` has no key `{name}`")
        node[name] = {}
    return node[name]


def set_path(config: dict[str, Any], key: str, value: Any) -> None:
    """Sets ``config[a][b]...[z] = value`` for the key ``a.b...z``, creating missing tables
    on the way (the scenario's validation then refuses a key it does not know).

    Raises
    ------
    KeyPathError
        A segment indexes a list out of range or descends into a value that is not a
        table or a list.
    """
    parts = split(key)
    node: Any = config
    done: list[str] = []
    for seg in parts[:-1]:
        node = _child(node, seg, ".".join(done) or "(top)", create=True)
        done.append(str(seg))
    last = parts[-1]
    where = ".".join(done) or "(top)"
    if isinstance(node, list):
        if not isinstance(last, int) or last >= len(node):
            raise KeyPathError(f"`{last}` is not an index of `{where}` ({len(node)} entries)")
        node[last] = value
    elif isinstance(node, dict):
        node[str(last)] = value
    else:
        raise KeyPathError(f"`{where}` is not a table (it holds {node!r})")


def flatten_table(table: dict[str, Any], prefix: str = "") -> list[tuple[str, Any]]:
    """The leaves of a nested table as ``(dotted key, value)`` pairs, in order: tables are
    descended into (so that ``[overrides.facility.errors]`` changes only the keys it
    gives, and an empty table changes nothing); lists and scalars are leaves."""
    out: list[tuple[str, Any]] = []
    for k, v in table.items():
        key = f"{prefix}{k}"
        if isinstance(v, dict):
            out.extend(flatten_table(v, key + "."))
        else:
            out.append((key, v))
    return out
