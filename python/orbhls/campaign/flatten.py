"""A run's summary as flat table columns: nested tables joined with dots
(``tracking_error.q_max``), lists of numbers one column per entry (``key.0``, ``key.1``,
...), lists of tables (``contacts``, ``faults``) left out (they stay in the run's summary
JSON; the first fault's message is the row's ``reason``), other lists as JSON text."""

from __future__ import annotations

import json
from typing import Any


def _is_number(v: Any) -> bool:
    return v is None or (isinstance(v, int | float) and not isinstance(v, bool))


def flatten(obj: dict[str, Any], prefix: str = "") -> dict[str, Any]:
    """The leaves of a summary, ``{dotted key: value}``, in the summary's order."""
    out: dict[str, Any] = {}
    for k, v in obj.items():
        key = f"{prefix}{k}"
        if isinstance(v, dict):
            out.update(flatten(v, key + "."))
        elif isinstance(v, list):
            if all(_is_number(x) for x in v):
                out.update({f"{key}.{i}": x for i, x in enumerate(v)})
            elif not all(isinstance(x, dict) for x in v):
                out[key] = json.dumps(v)
        else:
            out[key] = v
    return out
