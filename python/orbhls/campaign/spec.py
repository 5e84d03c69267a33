"""The campaign file: its keys, their checks, and the resolved form written to
``DIR/campaign.toml``.

A campaign file (TOML) has the keys ``description``, ``scenario`` (relative to the file),
``methods``, ``runs``, ``seed``, ``[overrides]``, ``[[dispersion]]`` and ``[[grid]]``; see
``docs/campaigns.md``. Everything here is checked before any run starts; the scenario's own
ranges are checked by :mod:`orbhls.campaign.plan`.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .errors import CampaignError
from .keys import KeyPathError, flatten_table, split

TOP_KEYS = ("description", "scenario", "methods", "runs", "seed", "overrides", "dispersion", "grid")
"""The keys of a campaign file."""

DISTRIBUTIONS: dict[str, tuple[str, ...]] = {
    "uniform": ("low", "high"),
    "normal": ("mean", "std"),
    "lognormal": ("mean", "sigma"),
    "choice": ("values",),
}
"""Each distribution and its parameters."""

RESERVED = ("seed",)
"""Scenario keys a campaign sets itself (the noise seed of each run)."""


@dataclass(frozen=True)
class Dispersion:
    """A ``[[dispersion]]`` entry: the scenario key ``key`` drawn from ``dist`` with
    ``params`` (uniform ``low``, ``high``; normal ``mean``, ``std``; lognormal ``mean``,
    ``sigma`` of the underlying normal; choice ``values``)."""

    key: str
    dist: str
    params: dict[str, Any]


@dataclass(frozen=True)
class GridAxis:
    """A ``[[grid]]`` entry: the scenario key ``key`` set to each of ``values`` in turn."""

    key: str
    values: list[Any]


@dataclass(frozen=True)
class CampaignSpec:
    """A checked campaign file.

    Attributes
    ----------
    path
        The campaign file.
    description
        Free text.
    scenario
        The base scenario file, absolute.
    methods
        The methods every run is done with, lower case, in the file's order.
    runs
        Monte-Carlo draws per grid cell.
    seed
        The master seed.
    overrides
        The ``[overrides]`` table as given.
    dispersions
        The ``[[dispersion]]`` entries, in declaration order.
    grid
        The ``[[grid]]`` axes, in declaration order (the last one varies fastest).
    """

    path: Path
    description: str
    scenario: Path
    methods: tuple[str, ...]
    runs: int
    seed: int
    overrides: dict[str, Any] = field(default_factory=dict)
    dispersions: tuple[Dispersion, ...] = ()
    grid: tuple[GridAxis, ...] = ()

    @property
    def cells(self) -> int:
        """Number of grid cells (1 without a grid)."""
        return math.prod(len(a.values) for a in self.grid)

    @property
    def total(self) -> int:
        """Number of runs, ``runs x cells`` (each done with every method)."""
        return self.runs * self.cells

    def error(self, what: str) -> CampaignError:
        """A :class:`CampaignError` naming this file."""
        return CampaignError(f"campaign {self.path}: {what}")

    def resolved(self) -> dict[str, Any]:
        """The campaign as written to ``DIR/campaign.toml``: the same keys as the file, with
        ``scenario`` absolute and ``runs`` and ``seed`` explicit."""
        out: dict[str, Any] = {
            "description": self.description,
            "scenario": str(self.scenario),
            "methods": list(self.methods),
            "runs": self.runs,
            "seed": self.seed,
        }
        if self.overrides:
            out["overrides"] = self.overrides
        if self.dispersions:
            out["dispersion"] = [
                {"key": d.key, "dist": d.dist, **d.params} for d in self.dispersions
            ]
        if self.grid:
            out["grid"] = [{"key": a.key, "values": a.values} for a in self.grid]
        return out


def _fail(path: Path, what: str) -> CampaignError:
    return CampaignError(f"campaign {path}: {what}")


def _is_int(v: Any) -> bool:
    return isinstance(v, int) and not isinstance(v, bool)


def _is_real(v: Any) -> bool:
    return (_is_int(v) or isinstance(v, float)) and math.isfinite(v)


def _check_key(path: Path, where: str, key: Any) -> str:
    if not isinstance(key, str):
        raise _fail(path, f"{where}: `key` must be a string, got {key!r}")
    try:
        split(key)
    except KeyPathError as e:
        raise _fail(path, f'{where} key "{key}": {e}') from None
    if key in RESERVED:
        raise _fail(
            path, f'{where} key "{key}": the seed of each run is drawn from the master `seed`'
        )
    return key


def _parse_dispersion(path: Path, entry: Any) -> Dispersion:
    if not isinstance(entry, dict):
        raise _fail(path, "[[dispersion]]: each entry must be a table")
    key = _check_key(path, "[[dispersion]]", entry.get("key"))
    where = f'[[dispersion]] key "{key}"'
    dist = entry.get("dist")
    if dist not in DISTRIBUTIONS:
        raise _fail(path, f"{where}: `dist` = {dist!r}: expected one of {', '.join(DISTRIBUTIONS)}")
    names = DISTRIBUTIONS[dist]
    params = {k: v for k, v in entry.items() if k not in ("key", "dist")}
    for k in params:
        if k not in names:
            raise _fail(
                path, f"{where}: unknown parameter `{k}` of {dist} (expected {', '.join(names)})"
            )
    for k in names:
        if k not in params:
            raise _fail(path, f"{where}: {dist} needs `{k}`")
    if dist == "choice":
        values = params["values"]
        if not isinstance(values, list) or not values:
            raise _fail(path, f"{where}: choice `values` must be a non-empty list")
        return Dispersion(key, dist, {"values": values})
    for k in names:
        if not _is_real(params[k]):
            raise _fail(path, f"{where}: `{k}` = {params[k]!r}: must be a finite number")
    checks = {
        "uniform": (params.get("low", 0) < params.get("high", 0), "`low` must be below `high`"),
        "normal": (params.get("std", 0) > 0, "`std` must be positive"),
        "lognormal": (params.get("sigma", 0) > 0, "`sigma` must be positive"),
    }
    ok, why = checks[dist]
    if not ok:
        shown = ", ".join(f"{k} = {params[k]!r}" for k in names)
        raise _fail(path, f"{where}: {why} ({shown})")
    return Dispersion(key, dist, {k: float(params[k]) for k in names})


def _parse_axis(path: Path, entry: Any) -> GridAxis:
    if not isinstance(entry, dict):
        raise _fail(path, "[[grid]]: each entry must be a table")
    key = _check_key(path, "[[grid]]", entry.get("key"))
    where = f'[[grid]] key "{key}"'
    for k in entry:
        if k not in ("key", "values"):
            raise _fail(path, f"{where}: unknown field `{k}` (expected key, values)")
    values = entry.get("values")
    if not isinstance(values, list):
        raise _fail(path, f"{where}: `values` must be a list")
    if not values:
        raise _fail(path, f"{where}: empty grid: `values` is empty")
    return GridAxis(key, values)


def _table_list(path: Path, raw: dict[str, Any], name: str) -> list[Any]:
    v = raw.get(name, [])
    if not isinstance(v, list):
        raise _fail(path, f"`{name}` must be an array of tables ([[{name}]])")
    return v


def _parse_methods(path: Path, raw: dict[str, Any]) -> tuple[str, ...]:
    methods = raw.get("methods")
    if not isinstance(methods, list) or not methods or not all(isinstance(m, str) for m in methods):
        raise _fail(path, '`methods` must be a non-empty list of method names, e.g. ["m1", "p1"]')
    low = tuple(m.lower() for m in methods)
    if len(set(low)) != len(low):
        raise _fail(path, f"`methods` = {methods}: a method is listed twice")
    return low


def _parse_counts(path: Path, raw: dict[str, Any], has_grid: bool) -> tuple[int, int]:
    runs = raw.get("runs")
    if runs is None:
        if not has_grid:
            raise _fail(path, "give `runs` (Monte-Carlo draws), a [[grid]], or both")
        runs = 1
    if not _is_int(runs) or runs < 1:
        raise _fail(path, f"`runs` = {runs!r}: must be a positive integer")
    seed = raw.get("seed", 0)
    if not _is_int(seed) or seed < 0:
        raise _fail(path, f"`seed` = {seed!r}: must be a non-negative integer")
    return runs, seed


def _check_overrides(path: Path, overrides: Any) -> dict[str, Any]:
    if not isinstance(overrides, dict):
        raise _fail(path, "`overrides` must be a table ([overrides])")
    for key, _ in flatten_table(overrides):
        _check_key(path, "[overrides]", key)
    return overrides


def parse(path: Path, raw: dict[str, Any]) -> CampaignSpec:
    """Checks a campaign file's table.

    Parameters
    ----------
    path
        The file (named in errors; ``scenario`` is relative to its folder).
    raw
        Its parsed content.

    Raises
    ------
    CampaignError
        An unknown key, a missing or mistyped value, a bad distribution parameter, an empty
        grid, or a key given twice among the dispersions and the grid.
    """
    for k in raw:
        if k not in TOP_KEYS:
            raise _fail(path, f"unknown key `{k}` (expected one of {', '.join(TOP_KEYS)})")
    description = raw.get("description", "")
    if not isinstance(description, str):
        raise _fail(path, "`description` must be a string")
    scenario = raw.get("scenario")
    if not isinstance(scenario, str) or not scenario:
        raise _fail(path, "`scenario` must be the path of a scenario file (relative to this file)")
    dispersions = tuple(_parse_dispersion(path, e) for e in _table_list(path, raw, "dispersion"))
    grid = tuple(_parse_axis(path, e) for e in _table_list(path, raw, "grid"))
    seen: set[str] = set()
    for key in [d.key for d in dispersions] + [a.key for a in grid]:
        if key in seen:
            raise _fail(path, f'key "{key}" is dispersed or gridded twice')
        seen.add(key)
    runs, seed = _parse_counts(path, raw, bool(grid))
    return CampaignSpec(
        path=path,
        description=description,
        scenario=(path.parent / scenario).resolve(),
        methods=_parse_methods(path, raw),
        runs=runs,
        seed=seed,
        overrides=_check_overrides(path, raw.get("overrides", {})),
        dispersions=dispersions,
        grid=grid,
    )


def load(path: str | Path) -> CampaignSpec:
    """Reads and checks a campaign file (see :func:`parse`).

    Raises
    ------
    CampaignError
        The file cannot be read, is not TOML, or fails a check of :func:`parse`.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as e:
        raise _fail(path, f"cannot be read: {e.strerror or e}") from None
    try:
        raw = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise _fail(path, f"not valid TOML: {e}") from None
    return parse(path, raw)
