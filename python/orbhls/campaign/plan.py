"""The concrete runs of a campaign: the base scenario with the overrides, each run's
dispersed and grid values and its noise seed, every one checked by the scenario's own
validation (:meth:`orbhls.Scenario.from_dict`) before any run starts.

Run index ``i = cell * runs + k``: grid cell ``cell`` (the grid's full factorial, the last
``[[grid]]`` axis varying fastest) and Monte-Carlo draw ``k``, whose draws and noise seed
are the same in every cell (common random numbers: the grid levels are compared on the
same draws).
"""

from __future__ import annotations

import copy
import itertools
import os
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .._orbhls import OrbhlsError, Scenario
from .keys import KeyPathError, flatten_table, set_path
from .sample import sample
from .spec import CampaignSpec

DEFAULT_ARM_URDF = "../lwr4.urdf"
"""The default of the scenario key ``facility.arm_urdf`` (``crates/sim/src/scenario/config.rs``),
written out so that a concrete scenario file does not depend on its folder."""

PATH_KEYS = ("orbital.urdf", "orbital.arm_urdf", "facility.arm_urdf")
"""Scenario keys that hold paths relative to the scenario file."""


@dataclass(frozen=True)
class Run:
    """One concrete run of a campaign (done with every method of the campaign).

    Attributes
    ----------
    run_id
        ``"r"`` and the index on six digits at least: ``r000042``.
    index
        ``cell * runs + draw``.
    cell
        The grid cell (0 without a grid).
    draw
        The Monte-Carlo draw ``k``.
    seed
        The noise seed (the scenario's ``seed``).
    values
        The dispersed and grid values, ``{dotted key: value}`` (dispersions first, in
        declaration order, then the grid axes).
    scenario
        The concrete scenario, a dict with the keys of a scenario file (paths absolute).
    """

    run_id: str
    index: int
    cell: int
    draw: int
    seed: int
    values: dict[str, Any]
    scenario: dict[str, Any]


def run_id(index: int) -> str:
    """The run id of run ``index``: ``r000042``."""
    return f"r{index:06d}"


def _absolute_paths(config: dict[str, Any], base_dir: Path) -> None:
    facility = config.get("facility")
    if isinstance(facility, dict):
        facility.setdefault("arm_urdf", DEFAULT_ARM_URDF)
    for key in PATH_KEYS:
        table, name = key.split(".")
        sub = config.get(table)
        if isinstance(sub, dict) and isinstance(sub.get(name), str):
            sub[name] = os.path.abspath(base_dir / sub[name])


def _apply(spec: CampaignSpec, config: dict[str, Any], where: str, key: str, value: Any) -> None:
    try:
        set_path(config, key, value)
    except KeyPathError as e:
        raise spec.error(f'{where} key "{key}": {e}') from None


def _check(config: dict[str, Any], base_dir: Path) -> Scenario:
    full = copy.deepcopy(config)
    _absolute_paths(full, base_dir)
    return Scenario.from_dict(full, base_dir)


def _base(spec: CampaignSpec) -> tuple[dict[str, Any], Scenario]:
    try:
        raw = tomllib.loads(spec.scenario.read_text(encoding="utf-8"))
    except (OSError, tomllib.TOMLDecodeError) as e:
        raise spec.error(f"scenario {spec.scenario}: cannot be read: {e}") from None
    raw.setdefault("name", spec.scenario.stem)
    base = copy.deepcopy(raw)
    overrides = flatten_table(spec.overrides)
    for key, value in overrides:
        _apply(spec, base, "[overrides]", key, value)
    try:
        return base, _check(base, spec.scenario.parent)
    except OrbhlsError:
        pass
    # Which override (or the base scenario itself) is refused: one at a time.
    try:
        _check(raw, spec.scenario.parent)
    except OrbhlsError as e:
        raise spec.error(f"scenario {spec.scenario}: {e}") from None
    for key, value in overrides:
        set_path(raw, key, value)
        try:
            _check(raw, spec.scenario.parent)
        except OrbhlsError as e:
            raise spec.error(f'[overrides] key "{key}": {e}') from None
    raise AssertionError("unreachable: the overrides are refused together but not one at a time")


def _check_methods(spec: CampaignSpec, scenario: Scenario) -> None:
    valid = list(scenario.methods)
    for m in spec.methods:
        if m not in valid:
            raise spec.error(
                f'methods: "{m}" is not valid on scenario {spec.scenario.name} '
                f"(valid: {', '.join(valid)})"
            )


def _culprit(spec: CampaignSpec, base: dict[str, Any], run: Run, err: OrbhlsError) -> Exception:
    grid_keys = {a.key for a in spec.grid}
    for key, value in run.values.items():
        trial = copy.deepcopy(base)
        set_path(trial, key, value)
        try:
            _check(trial, spec.scenario.parent)
        except OrbhlsError as e:
            table = "[[grid]]" if key in grid_keys else "[[dispersion]]"
            return spec.error(f'{table} key "{key}": value {value!r} (run {run.run_id}): {e}')
    keys = ", ".join(f'"{k}"' for k in run.values)
    return spec.error(f"run {run.run_id}: the values of {keys} together: {err}")


def _cells(spec: CampaignSpec) -> list[dict[str, Any]]:
    axes = [a.values for a in spec.grid]
    return [
        dict(zip([a.key for a in spec.grid], combo, strict=True))
        for combo in itertools.product(*axes)
    ]


def _concrete(
    spec: CampaignSpec,
    base: dict[str, Any],
    index: int,
    draw: tuple[int, dict[str, Any]],
    cell: dict[str, Any],
) -> Run:
    seed, drawn = draw
    values = {**drawn, **cell}
    config = copy.deepcopy(base)
    for key, value in drawn.items():
        _apply(spec, config, "[[dispersion]]", key, value)
    for key, value in cell.items():
        _apply(spec, config, "[[grid]]", key, value)
    config["seed"] = seed
    _absolute_paths(config, spec.scenario.parent)
    return Run(run_id(index), index, index // spec.runs, index % spec.runs, seed, values, config)


def plan(spec: CampaignSpec) -> tuple[list[Run], list[Scenario]]:
    """Every concrete run of the campaign, in index order, each checked by the scenario's
    validation, and the campaign's methods checked against the scenario's.

    Returns
    -------
    runs : list of Run
    scenarios : list of orbhls.Scenario
        Each run's scenario as built by the check (for local runs: built once).

    Raises
    ------
    CampaignError
        The base scenario cannot be read or is invalid; an override, a dispersed or a grid
        value is refused by the scenario's validation (an unknown key, a value out of its
        range), or a method is not valid on the scenario. The message names the campaign
        file and the key, with the scenario's message.
    """
    base, scenario = _base(spec)
    _check_methods(spec, scenario)
    draws = [sample(spec.seed, k, spec.dispersions) for k in range(spec.runs)]
    runs: list[Run] = []
    scenarios: list[Scenario] = []
    for c, cell in enumerate(_cells(spec)):
        for k in range(spec.runs):
            run = _concrete(spec, base, c * spec.runs + k, draws[k], cell)
            try:
                scenarios.append(Scenario.from_dict(run.scenario, spec.scenario.parent))
            except OrbhlsError as e:
                raise _culprit(spec, base, run, e) from None
            runs.append(run)
    return runs, scenarios
