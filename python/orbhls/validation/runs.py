"""The runs of the report: shipped scenarios with some keys changed, run through
:meth:`orbhls.Scenario.run`, keeping only the time series each experiment reads."""

from __future__ import annotations

import copy
import math
import sys
import tomllib
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

import orbhls


def log(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


@dataclass(frozen=True)
class Settings:
    """Where the scenarios are, and the durations (s) and sweep points of the runs."""

    quick: bool
    root: Path
    work: Path
    d_s1: float
    d_s1v: float
    d_s2: float
    d_t1: float
    d_t2: float
    d_sweep_fixed: float
    d_sweep_vehicle: float
    delays: tuple[int, ...]
    setpoint_delays: tuple[int, ...]
    cutoffs: tuple[float, ...]
    t2_dts: tuple[float, ...]
    noisy_encoder: float = 1e-4
    unknown_errors: tuple[float, ...] = (0.1, 0.2)

    @property
    def scenarios(self) -> Path:
        return self.root / "assets" / "scenarios"

    def scenario(self, name: str) -> dict[str, Any]:
        """The shipped scenario ``name`` as a dict (``tomllib``)."""
        with open(self.scenarios / f"{name}.toml", "rb") as f:
            return tomllib.load(f)

    def model_path(self, name: str, key: str = "urdf") -> Path:
        """A model file of the shipped scenario ``name``: ``orbital.urdf`` (``key="urdf"``) or
        ``facility.arm_urdf`` (``key="arm_urdf"``)."""
        cfg = self.scenario(name)
        rel = (
            cfg["orbital"]["urdf"]
            if key == "urdf"
            else cfg["facility"].get("arm_urdf", "../lwr4.urdf")
        )
        return (self.scenarios / rel).resolve()

    def nq(self, name: str) -> int:
        return len(self.scenario(name)["orbital"]["q0"])


def settings(quick: bool, root: Path, work: Path) -> Settings:
    """The full runs, or with ``quick`` shortened runs and sweeps."""
    q = quick
    return Settings(
        quick=quick,
        root=root,
        work=work,
        d_s1=11.0 if q else 14.0,
        d_s1v=12.0 if q else 17.0,
        d_s2=10.0 if q else 20.0,
        d_t1=8.0 if q else 14.0,
        d_t2=6.0 if q else 10.0,
        d_sweep_fixed=9.0 if q else 14.0,
        d_sweep_vehicle=12.0 if q else 17.0,
        delays=(0, 1, 2, 20) if q else (0, 1, 2, 3, 5, 10, 20),
        setpoint_delays=(0, 8, 20) if q else (0, 4, 8, 12, 16, 20),
        cutoffs=(2.0, 10.0, 50.0) if q else (2.0, 5.0, 10.0, 20.0, 50.0),
        t2_dts=(1e-3, 5e-4) if q else (1e-3, 5e-4, 2.5e-4),
    )


# --------------------------------------------------------------------------------------------
# Changed keys
# --------------------------------------------------------------------------------------------


def deep_merge(base: dict, over: dict) -> dict:
    """``base`` with the keys of ``over`` set, tables merged key by key (in place)."""
    for k, v in over.items():
        if isinstance(v, dict) and isinstance(base.get(k), dict):
            deep_merge(base[k], v)
        else:
            base[k] = copy.deepcopy(v)
    return base


def merged(*tables: dict) -> dict:
    """The tables merged left to right into a new dict."""
    out: dict = {}
    for t in tables:
        deep_merge(out, t)
    return out


def ideal_sensors() -> dict:
    """Sensors without noise, bias, filtering lag or measurement delay."""
    return {
        "sensors": {
            "encoder_resolution": 0.0,
            "encoder_noise": 0.0,
            "velocity_cutoff_hz": 1.0e6,
            "ft_force_noise": 0.0,
            "ft_torque_noise": 0.0,
            "ft_force_bias": [0.0, 0.0, 0.0],
            "ft_torque_bias": [0.0, 0.0, 0.0],
            "vehicle_twist_cutoff_hz": 1.0e6,
            "ft_force_threshold": 0.0,
            "ft_torque_threshold": 0.0,
            "measurement_delay": 0,
        }
    }


def loop_delay(d: int) -> dict:
    """A loop delay of d control periods: the measurement delay (default 1) first, the rest as
    command delay."""
    m = min(d, 1)
    return {"measurement_delay": m, "command_delay": d - m}


def exact_facility(n: int) -> dict:
    """A facility arm equal to the HLS's model: no model errors and no friction."""
    return {
        "facility": {
            "errors": {"mass": 0.0, "com": 0.0, "inertia": 0.0, "gravity": 0.0},
            "friction": {"viscous": [0.0] * n, "coulomb": [0.0] * n},
        }
    }


# --------------------------------------------------------------------------------------------
# Runs
# --------------------------------------------------------------------------------------------

POSE_SERIES = ("base_pose", "ref_base_pose")


@dataclass(frozen=True)
class Run:
    """One run: the shipped ``scenario`` with the keys of ``overrides`` set, under ``method``;
    ``keep`` names the series of :meth:`orbhls.Scenario.run` kept for the analysis."""

    tag: str
    scenario: str
    method: str
    overrides: dict = field(default_factory=dict, hash=False, compare=False)
    keep: frozenset[str] = frozenset()


@dataclass
class Result:
    run: Run
    config: dict
    summary: dict | None = None
    series: dict[str, np.ndarray] = field(default_factory=dict)
    error: str | None = None
    stopped: bool = False

    @property
    def ok(self) -> bool:
        return self.error is None

    @property
    def method(self) -> str:
        return self.run.method


def combine(runs: list[Run]) -> list[Run]:
    """The runs by tag, in first-seen order; a tag listed twice must name the same run, and
    the kept series are the union."""
    by_tag: dict[str, Run] = {}
    for r in runs:
        seen = by_tag.get(r.tag)
        if seen is None:
            by_tag[r.tag] = r
            continue
        if (seen.scenario, seen.method, seen.overrides) != (r.scenario, r.method, r.overrides):
            raise ValueError(f"run {r.tag!r} is listed twice with different settings")
        by_tag[r.tag] = Run(r.tag, r.scenario, r.method, r.overrides, seen.keep | r.keep)
    return list(by_tag.values())


def execute(settings: Settings, r: Run) -> Result:
    cfg = deep_merge(settings.scenario(r.scenario), r.overrides)
    cfg["name"] = r.tag
    res = Result(r, cfg)
    try:
        out = orbhls.Scenario.from_dict(cfg, base_dir=settings.scenarios).run(r.method)
    except orbhls.OrbhlsError as e:
        res.error = str(e)
        log(f"  {r.tag}: FAILED: {res.error}")
        return res
    res.summary = out["summary"]
    res.series = {k: out[k] for k in sorted(r.keep | {"t"})}
    faults = res.summary.get("faults") or []
    if faults:
        # The supervisor stopped the run: the summary and the series up to the fault exist.
        f = faults[0]
        res.error = f"safety stop at t = {f.get('t', math.nan):.3f} s: {f.get('message', 'fault')}"
        res.stopped = True
        log(f"  {r.tag}: {res.error}")
    else:
        log(f"  {r.tag} ({r.method}) done")
    return res


def run_all(settings: Settings, runs: list[Run], jobs: int) -> dict[str, Result]:
    """Every run (``jobs`` at a time: each releases the GIL), by tag."""
    with ThreadPoolExecutor(max_workers=jobs) as pool:
        results = list(pool.map(lambda r: execute(settings, r), runs))
    return {r.run.tag: r for r in results}
