#!/usr/bin/env python3
"""Regenerates the validation evidence of orbhls against Mishra et al., "Inertia-decoupled
equations for hardware-in-the-loop simulation of an orbital robot with external forces"
(Sec. VI, Figs. 8, 9, 11, 12), plus the theorem checks and the delay and filter sweeps.

    python3 scripts/make_validation.py [--quick] [--out docs] [--jobs 2]

Builds the release `orbhls` binary with cargo, runs every experiment through its CLI (scenario
TOML copies with the changed parameters in a temporary folder), reads the time series from the
MCAP logs (only the channels needed; each log is deleted once read) and the numbers from the
summary JSON, and writes `OUT/validation.md` and the figures `OUT/validation/*.png`. The
report is also printed to stdout: every number in it comes from the runs of this invocation.

Needs Python >= 3.11 with numpy, matplotlib (>= 3.7) and mcap, and cargo on the PATH.
`--quick` shortens the runs and the sweeps (for CI).
"""

from __future__ import annotations

import argparse
import json
import math
import shutil
import subprocess
import sys
import tempfile
import time
import tomllib
import xml.etree.ElementTree as ET
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.text  # noqa: E402
import matplotlib.ticker  # noqa: E402
import numpy as np  # noqa: E402
from mcap.reader import make_reader  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
EXIT_SAFETY_FAULT = 3  # `orbhls run`: the safety supervisor stopped the run
SCENARIOS = ROOT / "assets" / "scenarios"
LIN = ("x", "y", "z")
COLORS = ("tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown")
plt.rcParams.update(
    {
        "font.size": 10,
        "axes.titlesize": 11,
        "axes.labelsize": 10,
        "legend.fontsize": 8.5,
        "axes.grid": True,
        "grid.alpha": 0.35,
        "figure.dpi": 110,
        "savefig.dpi": 110,
    }
)


def log(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


# --------------------------------------------------------------------------------------------
# Build and locate the binary
# --------------------------------------------------------------------------------------------


def build_binary() -> Path:
    """`cargo build --release -p orbhls-sim --bin orbhls`; returns the executable's path."""
    log("building the release orbhls binary (cargo) ...")
    cmd = [
        "cargo",
        "build",
        "--release",
        "-p",
        "orbhls-sim",
        "--bin",
        "orbhls",
        "--message-format=json-render-diagnostics",
    ]
    p = subprocess.run(cmd, cwd=ROOT, stdout=subprocess.PIPE, text=True)
    if p.returncode != 0:
        sys.exit(f"cargo build failed (exit {p.returncode})")
    exe = None
    for line in p.stdout.splitlines():
        try:
            msg = json.loads(line)
        except json.JSONDecodeError:
            continue
        if msg.get("reason") == "compiler-artifact" and msg.get("executable"):
            if msg.get("target", {}).get("name") == "orbhls":
                exe = msg["executable"]
    if exe is None or not Path(exe).exists():
        sys.exit("cargo did not report the orbhls executable")
    return Path(exe)


# --------------------------------------------------------------------------------------------
# Scenario TOML copies
# --------------------------------------------------------------------------------------------


def _toml_key(k: str) -> str:
    return k if k.replace("_", "").replace("-", "").isalnum() else json.dumps(k)


def _toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, list):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    raise TypeError(f"cannot write {type(v)} to TOML")


def _is_table_array(v) -> bool:
    return isinstance(v, list) and len(v) > 0 and all(isinstance(x, dict) for x in v)


def toml_dumps(d: dict) -> str:
    lines: list[str] = []

    def emit(table: dict, prefix: list[str]) -> None:
        for k, v in table.items():
            if not isinstance(v, dict) and not _is_table_array(v):
                lines.append(f"{_toml_key(k)} = {_toml_value(v)}")
        for k, v in table.items():
            name = prefix + [_toml_key(k)]
            if isinstance(v, dict):
                lines.extend(["", "[" + ".".join(name) + "]"])
                emit(v, name)
            elif _is_table_array(v):
                for item in v:
                    lines.extend(["", "[[" + ".".join(name) + "]]"])
                    emit(item, name)

    emit(d, [])
    return "\n".join(lines) + "\n"


def deep_merge(base: dict, over: dict) -> dict:
    for k, v in over.items():
        if isinstance(v, dict) and isinstance(base.get(k), dict):
            deep_merge(base[k], v)
        else:
            base[k] = v
    return base


def load_scenario(name: str) -> dict:
    src = SCENARIOS / f"{name}.toml"
    with open(src, "rb") as f:
        cfg = tomllib.load(f)
    cfg["orbital"]["urdf"] = str((src.parent / cfg["orbital"]["urdf"]).resolve())
    fac = cfg["facility"]
    fac["arm_urdf"] = str((src.parent / fac.get("arm_urdf", "../lwr4.urdf")).resolve())
    return cfg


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


def perturbed_urdf(src: Path, dst: Path) -> None:
    """The arm with each moving link's mass, centre of mass and inertia changed by up to
    ±40 % (factors f = 1.4, 0.6, 1.25, ...: mass × f, com × (f, 2 − f, f), inertia × (2 − f))."""
    factors = [1.4, 0.6, 1.25, 0.75, 1.35, 0.65, 1.2, 0.8]
    tree = ET.parse(src)
    moving = {j.find("child").get("link") for j in tree.getroot().iter("joint") if j.get("type") != "fixed"}
    k = 0
    for link in tree.getroot().iter("link"):
        inertial = link.find("inertial")
        if inertial is None or link.get("name") not in moving:
            continue
        k += 1
        f = factors[k % len(factors)]
        m = inertial.find("mass")
        m.set("value", repr(float(m.get("value")) * f))
        o = inertial.find("origin")
        xyz = [float(x) for x in o.get("xyz").split()]
        o.set("xyz", " ".join(repr(c * s) for c, s in zip(xyz, (f, 2 - f, f))))
        ine = inertial.find("inertia")
        for a in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz"):
            ine.set(a, repr(float(ine.get(a)) * (2 - f)))
    tree.write(dst)


# --------------------------------------------------------------------------------------------
# Runs
# --------------------------------------------------------------------------------------------


@dataclass
class Run:
    tag: str
    scenario: str
    method: str
    overrides: dict = field(default_factory=dict)
    topics: dict | None = None  # topic -> {name: field path}; None: no MCAP


@dataclass
class Result:
    run: Run
    config: dict
    summary: dict | None = None
    series: dict = field(default_factory=dict)
    error: str | None = None
    stopped: bool = False
    wall: float = 0.0

    @property
    def ok(self) -> bool:
        return self.error is None


def _get(d, path: str):
    for p in path.split("."):
        if d is None:
            return None
        d = d[p]
    if isinstance(d, dict) and set(d) == {"x", "y", "z", "w"}:
        return [d["x"], d["y"], d["z"], d["w"]]
    return d


def read_mcap(path: Path, topics: dict) -> dict:
    """Reads only `topics` (topic -> {name: dotted field}) into numpy arrays, with `t`."""
    out = {t: {"t": []} | {k: [] for k in f} for t, f in topics.items()}
    with open(path, "rb") as fh:
        for _, channel, message in make_reader(fh).iter_messages(topics=list(topics)):
            m = json.loads(message.data)
            o = out[channel.topic]
            o["t"].append(m["t"])
            for k, p in topics[channel.topic].items():
                o[k].append(_get(m, p))
    res = {}
    for topic, cols in out.items():
        res[topic] = {}
        for k, v in cols.items():
            if v and any(x is None for x in v):
                width = next((len(x) for x in v if isinstance(x, list)), 1)
                v = [([math.nan] * width if width > 1 else math.nan) if x is None else x for x in v]
            res[topic][k] = np.asarray(v, dtype=float)
    return res


class Runner:
    def __init__(self, exe: Path, work: Path, jobs: int):
        self.exe, self.work, self.jobs = exe, work, jobs

    def one(self, r: Run) -> Result:
        cfg = load_scenario(r.scenario)
        deep_merge(cfg, json.loads(json.dumps(r.overrides)))
        toml = self.work / f"{r.tag}.toml"
        toml.write_text(toml_dumps(cfg))
        res = Result(r, cfg)
        summ = self.work / f"{r.tag}.json"
        cmd = [str(self.exe), "run", str(toml), "--method", r.method, "--summary", str(summ)]
        mcap = self.work / f"{r.tag}.mcap"
        if r.topics:
            cmd += ["--out", str(mcap)]
        t0 = time.perf_counter()
        p = subprocess.run(cmd, capture_output=True, text=True)
        res.wall = time.perf_counter() - t0
        try:
            if p.returncode == EXIT_SAFETY_FAULT and summ.exists():
                # The supervisor stopped the run: the summary and the log up to the fault exist.
                res.summary = json.loads(summ.read_text())
                f = (res.summary.get("faults") or [{}])[0]
                res.error = f"safety stop at t = {f.get('t', math.nan):.3f} s: {f.get('message', 'fault')}"
                res.stopped = True
                if r.topics and mcap.exists():
                    res.series = read_mcap(mcap, r.topics)
                log(f"  {r.tag}: {res.error}")
                return res
            if p.returncode != 0:
                res.error = (p.stderr.strip().splitlines() or [f"exit {p.returncode}"])[-1]
                log(f"  {r.tag}: FAILED: {res.error}")
                return res
            res.summary = json.loads(summ.read_text())
            if r.topics:
                res.series = read_mcap(mcap, r.topics)
        finally:
            mcap.unlink(missing_ok=True)
        log(f"  {r.tag} ({r.method}) done in {res.wall:.1f} s")
        return res

    def all(self, runs: list[Run]) -> dict[str, Result]:
        tags = [r.tag for r in runs]
        assert len(set(tags)) == len(tags), "duplicate run tags"
        with ThreadPoolExecutor(max_workers=self.jobs) as pool:
            results = list(pool.map(self.one, runs))
        return {r.run.tag: r for r in results}


# --------------------------------------------------------------------------------------------
# Kinematics: the wrench at {B} from the measured joints (J_b^T F_e)
# --------------------------------------------------------------------------------------------


def _rpy(r, p, y):
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    return np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )


class Chain:
    """The serial chain from the URDF's root link to `tip`, evaluated for many q at once."""

    def __init__(self, urdf: str, tip: str = "tool"):
        root = ET.parse(urdf).getroot()
        by_child = {j.find("child").get("link"): j for j in root.iter("joint")}
        chain, link = [], tip
        while link in by_child:
            chain.append(by_child[link])
            link = by_child[link].find("parent").get("link")
        self.joints = []
        for j in reversed(chain):
            o = j.find("origin")
            xyz = np.array([float(x) for x in (o.get("xyz", "0 0 0") if o is not None else "0 0 0").split()])
            rpy = [float(x) for x in (o.get("rpy", "0 0 0") if o is not None else "0 0 0").split()]
            a = j.find("axis")
            axis = np.array([float(x) for x in (a.get("xyz") if a is not None else "1 0 0").split()])
            self.joints.append((j.get("type"), xyz, _rpy(*rpy), axis / np.linalg.norm(axis)))

    def pose(self, q: np.ndarray):
        """(R, p) of the tip in the root frame, shapes (N, 3, 3) and (N, 3)."""
        n = q.shape[0]
        R = np.broadcast_to(np.eye(3), (n, 3, 3)).copy()
        p = np.zeros((n, 3))
        i = 0
        for kind, xyz, ro, axis in self.joints:
            p = p + R @ xyz
            R = R @ ro
            if kind in ("revolute", "continuous"):
                th = q[:, i]
                i += 1
                k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
                s, c = np.sin(th)[:, None, None], np.cos(th)[:, None, None]
                rot = np.eye(3) + s * k + (1 - c) * (k @ k)
                R = R @ rot
            elif kind == "prismatic":
                p = p + (R @ axis) * q[:, i : i + 1]
                i += 1
        return R, p


def wrench_at_base(chain: Chain, q: np.ndarray, f_e: np.ndarray) -> np.ndarray:
    """J_b^T F_e = Ad_{g_be}^{-T} F_e: the tool wrench [f; n] moved to {B}."""
    R, p = chain.pose(q)
    f = np.einsum("nij,nj->ni", R, f_e[:, :3])
    n = np.einsum("nij,nj->ni", R, f_e[:, 3:]) + np.cross(p, f)
    return np.hstack([f, n])


def quat_angle(q1: np.ndarray, q2: np.ndarray) -> np.ndarray:
    d = np.abs(np.sum(q1 * q2, axis=1)) / (np.linalg.norm(q1, axis=1) * np.linalg.norm(q2, axis=1))
    return 2.0 * np.arccos(np.clip(d, 0.0, 1.0))


# --------------------------------------------------------------------------------------------
# Helpers for numbers and figures
# --------------------------------------------------------------------------------------------


def fmt(x, digits=3) -> str:
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "n/a"
    if x == 0:
        return "0"
    if abs(x) >= 1e4 or abs(x) < 1e-3:
        return f"{x:.{digits - 1}e}"
    return f"{x:.{digits}g}"


def norm3(a: np.ndarray) -> np.ndarray:
    return np.linalg.norm(a, axis=1)


def contact_windows(t: np.ndarray, active: np.ndarray) -> list[tuple[float, float]]:
    a = active.astype(bool)
    out, start = [], None
    for ti, ai in zip(t, a):
        if ai and start is None:
            start = ti
        elif not ai and start is not None:
            out.append((start, ti))
            start = None
    if start is not None:
        out.append((start, t[-1]))
    return out


def shade(ax, windows, label=True):
    for i, (a, b) in enumerate(windows):
        ax.axvspan(a, b, color="0.85", zorder=0, label="contact" if (label and i == 0) else None)


def plot6(ax, t, x, sl, style="-", label_prefix="", lw=1.2, alpha=1.0, labels=True):
    for k in range(3):
        i = sl * 3 + k
        ax.plot(
            t,
            x[:, i],
            style,
            color=COLORS[i],
            lw=lw,
            alpha=alpha,
            label=f"{label_prefix}{LIN[k]}" if labels else None,
        )


def save(fig, out_dir: Path, name: str) -> str:
    path = out_dir / name
    fig.savefig(path, bbox_inches="tight")
    plt.close(fig)
    return name


MATHTEXT = (
    ("𝒥̃", r"$\tilde{\mathcal{J}}$"),
    ("𝒥_lin,ref", r"$\mathcal{J}_\mathrm{lin,ref}$"),
    ("𝒥_lin", r"$\mathcal{J}_\mathrm{lin}$"),
    ("𝒥_ang", r"$\mathcal{J}_\mathrm{ang}$"),
    ("𝒥", r"$\mathcal{J}$"),
    ("τ̂", r"$\hat{\tau}$"),
    ("F̂_b", r"$\hat{F}_b$"),
    ("J_bᵀF_e", r"$J_b^T F_e$"),
    ("V_b,ref", r"$V_{b,\mathrm{ref}}$"),
    ("V_b", r"$V_b$"),
    ("p_b,ref", r"$p_{b,\mathrm{ref}}$"),
    ("p_b", r"$p_b$"),
    ("q_i,ref", r"$q_{i,\mathrm{ref}}$"),
    ("μ_ref", r"$\mu_\mathrm{ref}$"),
)


def mathtext(fig) -> None:
    """Writes the Unicode symbols of the labels as mathtext (the default font lacks 𝒥)."""
    for t in fig.findobj(matplotlib.text.Text):
        s = t.get_text()
        if "$" in s:
            continue
        for a, b in MATHTEXT:
            s = s.replace(a, b)
        t.set_text(s)


def cell(s: str) -> str:
    """A markdown table cell: pipes escaped."""
    return str(s).replace("|", "\\|")


def smooth(x: np.ndarray, n: int) -> np.ndarray:
    """Centred moving average over n samples (columns independently)."""
    k = np.ones(n) / n
    if x.ndim == 1:
        return np.convolve(x, k, mode="same")
    return np.column_stack([np.convolve(x[:, i], k, mode="same") for i in range(x.shape[1])])


def log_drift(ax, t, series, ylim=(1e-7, 1.0), n=50):
    """Semilog plot of non-negative series [(label, y, color, style)] as n-sample moving averages;
    an identically zero series is named in a note instead (it has no place on a log axis)."""
    zero = []
    for label, y, c, ls in series:
        if np.all(y == 0):
            zero.append(label)
        else:
            ax.semilogy(t, np.maximum(smooth(y, n), ylim[0] * 1e-3), ls, color=c, lw=1.4, label=label)
    ax.set_yscale("log")
    ax.set_ylim(*ylim)
    if zero:
        ax.text(0.5, 0.2, "exactly 0 over the whole window (not drawn on a log axis):\n" + "\n".join(zero), transform=ax.transAxes, fontsize=9, ha="center", va="center", bbox=dict(fc="white", ec="0.6", alpha=0.95))


def push_metrics(t, J, Jr, a, b):
    """Deviation of the linear momentum increment from the reference's over [a, b]: (max
    deviation relative to the reference's increment, final increment ratio, max deviation)."""
    i0, i1 = np.searchsorted(t, a), min(np.searchsorted(t, b), len(t) - 1)
    dev = (J[i0 : i1 + 1, :3] - J[i0, :3]) - (Jr[i0 : i1 + 1, :3] - Jr[i0, :3])
    ref = np.linalg.norm(Jr[i1, :3] - Jr[i0, :3])
    inc = np.linalg.norm(J[i1, :3] - J[i0, :3])
    e = float(np.max(norm3(dev)))
    return e / ref, inc / ref, e


def duration_of(cfg: dict) -> float:
    return float(cfg["duration"])


# --------------------------------------------------------------------------------------------
# The experiments
# --------------------------------------------------------------------------------------------

STATE = {"J": "momentum_map", "v_b": "v_b", "mu": "mu", "q": "q", "pos": "g_b.position", "quat": "g_b.orientation"}


class Validation:
    def __init__(self, args, exe: Path, work: Path, out: Path):
        self.quick = args.quick
        self.out = out
        self.fig_dir = out / "validation"
        self.fig_dir.mkdir(parents=True, exist_ok=True)
        self.work = work
        self.runner = Runner(exe, work, args.jobs)
        self.n = len(load_scenario("scenario1_lwr4")["orbital"]["q0"])
        self.chain_105 = Chain(load_scenario("scenario1_lwr4")["orbital"]["urdf"])
        self.chain_600 = Chain(load_scenario("scenario1_vehicle")["orbital"]["urdf"])
        self.ogfm_urdf = work / "lwr4_ogfm_pm40.urdf"
        perturbed_urdf(Path(load_scenario("scenario1_lwr4")["facility"]["arm_urdf"]), self.ogfm_urdf)
        self.sections: list[str] = []
        self.claims: list[tuple[str, str, str, str, str]] = []
        self.figures: list[str] = []
        # Durations (s) of the runs.
        q = self.quick
        self.d_s1 = 11.0 if q else 14.0
        self.d_s1v = 12.0 if q else 17.0
        self.d_s2 = 10.0 if q else 20.0
        self.d_t1 = 8.0 if q else 14.0
        self.d_t2 = 6.0 if q else 10.0
        self.d_sweep_fixed = 9.0 if q else 14.0
        self.d_sweep_vehicle = 12.0 if q else 17.0
        self.delays = [0, 1, 2, 20] if q else [0, 1, 2, 3, 5, 10, 20]
        self.setpoint_delays = [0, 8, 20] if q else [0, 4, 8, 12, 16, 20]
        self.cutoffs = [2.0, 10.0, 50.0] if q else [2.0, 5.0, 10.0, 20.0, 50.0]
        self.t2_dts = [1e-3, 5e-4] if q else [1e-3, 5e-4, 2.5e-4]
        self.noisy_encoder = 1e-4
        self.unknown_errors = [0.1, 0.2]

    # ---------------------------------------------------------------- run list
    def runs(self) -> list[Run]:
        n = self.n
        R: list[Run] = []
        s1_topics = {
            "/orbital_state": STATE,
            "/reference_state": {"J": "momentum_map", "v_b": "v_b", "q": "q", "pos": "g_b.position", "quat": "g_b.orientation"},
            "/measurement": {"f_e": "f_e", "q": "q"},
            "/contact": {"active": "facility.active", "ref_active": "reference.active"},
            "/obsw_command": {"tau": "tau_hat"},
            "/plant_state": {"qd": "qd"},
        }
        d1 = {"duration": self.d_s1}
        R += [Run("s1_p1", "scenario1_lwr4", "p1", d1, s1_topics), Run("s1_m1", "scenario1_lwr4", "m1", d1, s1_topics)]
        p = load_scenario("scenario1_lwr4")["push"][0]
        k = p["duration"] / 0.03
        impact = {
            "duration": p["start"] + 1.5,
            "push": [{"start": p["start"], "duration": 0.03, "force": [0.0, 0.0, p["force"][2] * k], "torque": [0.0, 0.0, 0.0]}],
        }
        imp_topics = {"/orbital_state": {"J": "momentum_map"}, "/reference_state": {"J": "momentum_map"}}
        R += [Run(f"s1_imp_{m}", "scenario1_lwr4", m, impact, imp_topics) for m in ("p1", "m1")]
        p0_topics = {
            "/orbital_state": {"J": "momentum_map", "pos": "g_b.position"},
            "/reference_state": {"pos": "g_b.position"},
            "/obsw_command": {"tau": "tau_hat"},
        }
        R += [
            Run("s1_p0_default", "scenario1_lwr4", "p0", d1, p0_topics),
            Run("s1_p0_nograv", "scenario1_lwr4", "p0", deep_merge({"facility": {"errors": {"gravity": 0.0}}}, dict(d1)), p0_topics),
            Run("s1_p0_exact", "scenario1_lwr4", "p0", deep_merge(exact_facility(n), dict(d1)), p0_topics),
            Run("s1_m1_exact", "scenario1_lwr4", "m1", deep_merge(exact_facility(n), dict(d1)), p0_topics),
        ]
        # Scenario 1 on the admittance vehicle.
        v_topics = {
            "/orbital_state": {"J": "momentum_map"},
            "/reference_state": {"J": "momentum_map"},
            "/plant_state": {"J": "momentum_map"},
            "/measurement": {"f_e": "f_e", "q": "q"},
            "/contact": {"active": "facility.active", "ref_active": "reference.active"},
        }
        dv = {"duration": self.d_s1v}
        R += [Run("s1v_p1", "scenario1_vehicle", "p1", dv, v_topics), Run("s1v_m3", "scenario1_vehicle", "m3", dv, v_topics)]
        noisy = {"duration": self.d_s1v, "sensors": {"encoder_noise": self.noisy_encoder}}
        R += [Run(f"s1v_noisy_{m}", "scenario1_vehicle", m, noisy) for m in ("p1", "m3")]
        # Scenario 2.
        s2_topics = {
            "/orbital_state": {"J": "momentum_map"},
            "/reference_state": {"J": "momentum_map"},
            "/plant_state": {"J": "momentum_map"},
            "/obsw_command": {"tau": "tau_hat", "f_b": "f_b_hat"},
            "/measurement": {"f_e": "f_e", "q": "q"},
            "/contact": {"active": "facility.active", "ref_active": "reference.active"},
        }
        d2 = {"duration": self.d_s2}
        R += [Run("s2_m3", "scenario2_vehicle", "m3", d2, s2_topics), Run("s2_p1", "scenario2_vehicle", "p1", d2, s2_topics)]
        # Theorem 1: M1 with different OGFM arms.
        t1_topics = {"/orbital_state": {"q": "q", "pos": "g_b.position", "quat": "g_b.orientation"}, "/reference_state": {"q": "q", "pos": "g_b.position", "quat": "g_b.orientation"}}
        dt1 = {"duration": self.d_t1}
        clean = deep_merge(exact_facility(n), ideal_sensors())
        R += [
            Run("t1_same", "scenario1_lwr4", "m1", deep_merge(json.loads(json.dumps(clean)), dict(dt1)), t1_topics),
            Run(
                "t1_known40",
                "scenario1_lwr4",
                "m1",
                deep_merge(json.loads(json.dumps(clean)), {"duration": self.d_t1, "facility": {"arm_urdf": str(self.ogfm_urdf)}}),
                t1_topics,
            ),
            Run("t1_default", "scenario1_lwr4", "m1", dict(dt1), t1_topics),
        ]
        for e in self.unknown_errors:
            R.append(Run(f"t1_unknown{e:g}", "scenario1_lwr4", "m1", {"duration": self.d_t1, "facility": {"errors": {"mass": e, "com": e, "inertia": e, "gravity": 0.003}}}, t1_topics))
        # Theorem 2: the paper's vehicle map against the general one on the impedance vehicle.
        t2_topics = {"/orbital_state": {"pos": "g_b.position", "quat": "g_b.orientation", "mu": "mu"}, "/reference_state": {"pos": "g_b.position", "quat": "g_b.orientation", "mu": "mu"}}
        for dt in self.t2_dts:
            for vmap in ("paper", "general"):
                ov = deep_merge(deep_merge(ideal_sensors(), exact_facility(n)), {"duration": self.d_t2, "dt": dt, "hls": {"vehicle_map": vmap}})
                R.append(Run(f"t2_{vmap}_dt{dt * 1e3:g}ms", "scenario1_impedance", "m2", ov, t2_topics if dt == 1e-3 else None))
        body105 = {"mass": 105.0, "com": [0.0, 0.0, -0.6], "inertia": [47.5, 34.9, 46.2]}
        for vmap in ("paper", "general"):
            ov = deep_merge(deep_merge(ideal_sensors(), exact_facility(n)), {"duration": self.d_t2, "hls": {"vehicle_map": vmap}, "facility": {"vehicle_body": body105}})
            R.append(Run(f"t2_{vmap}_body105", "scenario1_impedance", "m2", ov, t2_topics if vmap == "paper" else None))
        # M2 with the default facility errors, friction and sensors (the paper's stated limit).
        default_fac = {"facility": {"errors": {"mass": 0.02, "com": 0.02, "inertia": 0.05, "gravity": 0.003}, "friction": {"viscous": [0.02, 0.02, 0.01, 0.01, 0.002, 0.001, 1e-4][:n], "coulomb": [0.05, 0.05, 0.02, 0.02, 0.005, 0.002, 2e-4][:n]}}}
        R.append(Run("t2_general_errors", "scenario1_impedance", "m2", deep_merge(default_fac, {"duration": self.d_t2}), None))
        R.append(Run("t2_general_nominal", "scenario1_impedance", "m2", {"duration": self.d_t2}, None))
        # Sweeps.
        for d in self.delays:
            for m in ("m1", "p1"):
                R.append(Run(f"sw_fixed_cmd{d}_{m}", "scenario1_lwr4", m, {"duration": self.d_sweep_fixed, "sensors": loop_delay(d)}))
            for m in ("m3", "p1"):
                R.append(Run(f"sw_veh_cmd{d}_{m}", "scenario1_vehicle", m, {"duration": self.d_sweep_vehicle, "sensors": loop_delay(d)}))
        for d in self.setpoint_delays:
            for m in ("m3", "p1"):
                R.append(Run(f"sw_veh_sp{d}_{m}", "scenario1_vehicle", m, {"duration": self.d_sweep_vehicle, "facility": {"vehicle": {"delay_cycles": d // 4}}}))
        for fc in self.cutoffs:
            R.append(Run(f"sw_fixed_fc{fc:g}_p1", "scenario1_lwr4", "p1", {"duration": self.d_sweep_fixed, "hls": {"p1_cutoff_hz": fc}}))
            R.append(Run(f"sw_veh_fc{fc:g}_p1", "scenario1_vehicle", "p1", {"duration": self.d_sweep_vehicle, "hls": {"p1_cutoff_hz": fc}}))
        R.append(Run("sw_fixed_ref_m1", "scenario1_lwr4", "m1", {"duration": self.d_sweep_fixed}))
        R.append(Run("sw_veh_ref_m3", "scenario1_vehicle", "m3", {"duration": self.d_sweep_vehicle}))
        return R

    # ---------------------------------------------------------------- report helpers
    def claim(self, claim: str, paper: str, measured: str, status: str, why: str):
        self.claims.append((claim, paper, measured, status, why))

    def section(self, text: str):
        self.sections.append(text.strip("\n"))

    def fig(self, fig, name: str, caption: str) -> str:
        mathtext(fig)
        fig.set_layout_engine("constrained")
        save(fig, self.fig_dir, name)
        self.figures.append(name)
        return f"![{caption}](validation/{name})\n\n*{caption}*"

    # ---------------------------------------------------------------- 1. Scenario 1, LWR-4
    def scenario1_lwr4(self, res: dict[str, Result]):
        p1, m1 = res["s1_p1"], res["s1_m1"]
        for r in (p1, m1):
            if not r.series:
                raise RuntimeError(f"{r.run.tag} failed: {r.error}")
        cfg = m1.config
        obsw = cfg["obsw"]
        t_move = (obsw["t_start"], obsw["t_start"] + obsw["duration"])
        t_c = min(p["start"] for p in cfg["push"])
        fig, axes = plt.subplots(5, 2, figsize=(12, 14), sharex=True)
        data = {}
        for col, r in enumerate((p1, m1)):
            s = r.series
            os_, rs, me, ct = s["/orbital_state"], s["/reference_state"], s["/measurement"], s["/contact"]
            t = os_["t"]
            wb = wrench_at_base(self.chain_105, me["q"], me["f_e"])
            win = contact_windows(ct["t"], ct["active"])
            data[r.run.method] = dict(t=t, J=os_["J"], Jr=rs["J"], v=os_["v_b"], vr=rs["v_b"], wb=wb, win=win)
            name = r.run.method.upper()
            ax = axes[0, col]
            plot6(ax, t, os_["J"], 0, label_prefix=f"{name} ")
            plot6(ax, t, rs["J"], 0, style="--", lw=0.9, label_prefix="reference ", alpha=0.8)
            ax.set_title(f"{name}: momentum map 𝒥, linear part")
            ax.set_ylabel("𝒥 linear (N s)")
            ax = axes[1, col]
            plot6(ax, t, os_["J"], 1, label_prefix=f"{name} ")
            plot6(ax, t, rs["J"], 1, style="--", lw=0.9, label_prefix="reference ", alpha=0.8)
            ax.set_title(f"{name}: momentum map 𝒥, angular part")
            ax.set_ylabel("𝒥 angular (N m s)")
            ax = axes[2, col]
            pre = t < t_c
            dl = norm3(os_["J"][:, :3] - os_["J"][0, :3])
            da = norm3(os_["J"][:, 3:] - os_["J"][0, 3:])
            ax.axvspan(*t_move, color="tab:blue", alpha=0.08, label="arm motion")
            log_drift(ax, t[pre], [("|𝒥_lin(t) − 𝒥_lin(0)| (N s)", dl[pre], "k", "-"), ("|𝒥_ang(t) − 𝒥_ang(0)| (N m s)", da[pre], "tab:red", "-")])
            ax.set_title(f"{name}: momentum drift before the first contact (50 ms moving average)")
            ax.set_ylabel("drift (N s, N m s)")
            ax = axes[3, col]
            plot6(ax, t, wb, 0, label_prefix="f ")
            ax.set_title(f"{name}: contact wrench at {{B}}, J_bᵀF_e (F/T measured), force")
            ax.set_ylabel("force (N)")
            ax = axes[4, col]
            plot6(ax, t, wb, 1, label_prefix="n ")
            ax.set_title(f"{name}: contact wrench at {{B}}, J_bᵀF_e, moment")
            ax.set_ylabel("moment (N m)")
            ax.set_xlabel("time (s)")
            for a in axes[[0, 1, 3, 4], col]:
                shade(a, win)
        for a in axes.ravel():
            a.legend(loc="lower right" if a in axes[2] else "upper left", ncol=2)
        for row in (0, 1, 3, 4):
            lo = min(axes[row, c].get_ylim()[0] for c in range(2))
            hi = max(axes[row, c].get_ylim()[1] for c in range(2))
            for c in range(2):
                axes[row, c].set_ylim(lo, hi)
        fig.suptitle("Scenario 1 on the fixed-base LWR-4 (paper Fig. 8): P1 (left) and M1 (right)", fontsize=13)
        f8 = self.fig(fig, "s1_lwr4_momentum_contact.png", "Scenario 1, fixed-base LWR-4: momentum map 𝒥(t) (reference dashed), its drift before contact, and the contact wrench at {B} (grey: contact).")

        # The facility's high-frequency joint motion at rest (M1).
        ps = m1.series.get("/plant_state")
        if ps is not None:
            tt = ps["t"]
            win_rest = (t_move[1] + 0.5, t_c)
            sel = (tt >= win_rest[0]) & (tt < win_rest[1])
            qd = ps["qd"][sel] - ps["qd"][sel].mean(axis=0)
            f = np.fft.rfftfreq(qd.shape[0], float(cfg.get("dt", 1e-3)))
            A = np.abs(np.fft.rfft(qd, axis=0))
            hf = f > 20.0
            rms_hf = np.sqrt(2 * np.sum(A[hf] ** 2, axis=0)) / qd.shape[0]
            j = int(np.argmax(rms_hf))
            self.osc = dict(window=win_rest, joint=j, freq=float(f[hf][np.argmax(A[hf, j])]), rms=float(rms_hf[j]))

        # Contact behaviour: the momentum increment of each push against the reference's, for
        # the shipped half-sine pushes and an impact-like push of the same impulse.
        imp = {m: res[f"s1_imp_{m}"] for m in ("p1", "m1")}
        rows, spike = [], {}
        for label, src, pushes in (
            ("shipped pushes", {m: data[m] for m in ("p1", "m1")}, cfg["push"]),
            ("impact", {m: dict(t=imp[m].series["/orbital_state"]["t"], J=imp[m].series["/orbital_state"]["J"], Jr=imp[m].series["/reference_state"]["J"]) for m in ("p1", "m1") if imp[m].ok}, imp["m1"].config["push"]),
        ):
            for m, d in src.items():
                for k, pu in enumerate(pushes):
                    sp, ir, e = push_metrics(d["t"], d["J"], d["Jr"], pu["start"], pu["start"] + pu["duration"] + 0.3)
                    spike.setdefault(label, {}).setdefault(m, []).append((sp, ir))
                    rows.append(f"| {m.upper()} | {label} {k + 1}: {pu['duration'] * 1e3:g} ms, peak {fmt(float(np.linalg.norm(pu['force'])))} N | {fmt(e)} | {fmt(sp)} | {ir:.4f} |")
        fig, axes = plt.subplots(2, 2, figsize=(12, 7.5), sharex=True)
        for col, m in enumerate(("p1", "m1")):
            if not imp[m].ok:
                continue
            pu = imp[m].config["push"][0]
            o, rf = imp[m].series["/orbital_state"], imp[m].series["/reference_state"]
            t = o["t"]
            w = (t >= pu["start"] - 0.2) & (t <= pu["start"] + pu["duration"] + 0.5)
            plot6(axes[0, col], t[w], o["J"][w], 0, label_prefix=f"{m.upper()} ")
            plot6(axes[0, col], t[w], rf["J"][w], 0, style=":", lw=1.4, label_prefix="reference ")
            axes[0, col].set_title(f"{m.upper()}: 𝒥 linear during a {pu['duration'] * 1e3:g} ms push")
            axes[0, col].set_ylabel("𝒥 linear (N s)")
            axes[0, col].legend(loc="upper left", ncol=2)
            i0 = np.searchsorted(t, pu["start"])
            dev = (o["J"][:, :3] - o["J"][i0, :3]) - (rf["J"][:, :3] - rf["J"][i0, :3])
            plot6(axes[1, col], t[w], dev[w], 0, label_prefix="Δ𝒥 − Δ𝒥_ref ")
            axes[1, col].set_title(f"{m.upper()}: increment of 𝒥 minus the reference's increment")
            axes[1, col].set_ylabel("N s")
            axes[1, col].set_xlabel("time (s)")
            axes[1, col].legend(loc="upper right")
            for a in axes[:, col]:
                a.axvspan(pu["start"], pu["start"] + pu["duration"], color="0.85", zorder=0)
        for row in range(2):
            lo = min(axes[row, c].get_ylim()[0] for c in range(2))
            hi = max(axes[row, c].get_ylim()[1] for c in range(2))
            for c in range(2):
                axes[row, c].set_ylim(lo, hi)
        fig.suptitle("Scenario 1, fixed-base LWR-4: a 30 ms axial impact, P1 (left) and M1 (right)", fontsize=12)
        fimp = self.fig(fig, "s1_lwr4_impact.png", "An impact-like push: P1's momentum map spikes, M1's follows the reference's step.")

        # Fig. 9: V_b before the first contact.
        fig, axes = plt.subplots(3, 2, figsize=(12, 9.5), sharex=True)
        t = data["m1"]["t"]
        pre = t < t_c
        for sl, col in ((0, 0), (1, 1)):
            ax = axes[0, col]
            for k in range(3):
                i = sl * 3 + k
                ax.plot(t[pre], data["m1"]["v"][pre, i], "-", color=COLORS[i], lw=1.6, label=f"M1 e{i + 1}")
                ax.plot(t[pre], data["p1"]["v"][pre, i], "--", color=COLORS[i], lw=1.4, label=f"P1 e{i + 1}")
                ax.plot(t[pre], data["m1"]["vr"][pre, i], ":", color="k", lw=1.0, label="reference" if k == 0 else None)
            ax.set_title(f"V_b {'linear' if sl == 0 else 'angular'} (e{sl * 3 + 1}–e{sl * 3 + 3}), before the first contact")
            ax.set_ylabel("m/s" if sl == 0 else "rad/s")
            ax.legend(loc="upper left", ncol=3)
            ax = axes[1, col]
            for k in range(3):
                i = sl * 3 + k
                diff = data["p1"]["v"][pre, i] - data["m1"]["v"][pre, i]
                ax.plot(t[pre], diff, color=COLORS[i], lw=0.5, alpha=0.25)
                ax.plot(t[pre], smooth(diff, 50), color=COLORS[i], lw=1.6, label=f"e{i + 1}")
            ax.set_title("P1 − M1, same facility and noise (bold: 50 ms moving average)")
            ax.set_ylabel("m/s" if sl == 0 else "rad/s")
            ax.legend(loc="upper right", ncol=3)
            ax = axes[2, col]
            for k in range(3):
                i = sl * 3 + k
                for m, ls in (("m1", "-"), ("p1", "--")):
                    err = np.sqrt(smooth((data[m]["v"][pre, i] - data[m]["vr"][pre, i]) ** 2, 50))
                    ax.semilogy(t[pre], np.maximum(err, 1e-12), ls, color=COLORS[i], lw=1.2, label=f"{m.upper()} e{i + 1}")
            ax.set_ylim(1e-7, 1e-2)
            ax.set_title(f"|V_b − V_b,ref|, 50 ms moving RMS, M1 (solid), P1 (dashed) ({'m/s' if sl == 0 else 'rad/s'})")
            ax.set_ylabel("m/s" if sl == 0 else "rad/s")
            ax.legend(loc="lower right", ncol=3)
        for a in axes[2]:
            a.set_xlabel("time (s)")
        fig.suptitle("Scenario 1 on the fixed-base LWR-4 (paper Fig. 9): spacecraft twist V_b, M1 (solid), P1 (dashed), reference (dotted)", fontsize=12)
        f9 = self.fig(fig, "s1_lwr4_base_twist.png", "Scenario 1: V_b(t) before the first contact for M1, P1 and the reference orbital robot; P1 − M1; the errors against the reference.")
        vb_rows, ratio = [], {}
        for i in range(6):
            vr = data["m1"]["vr"][pre, i]
            vm, vp = smooth(data["m1"]["v"][pre, i], 50), smooth(data["p1"]["v"][pre, i], 50)
            peak = np.max(np.abs(vp)) / np.max(np.abs(vm))
            slope = float(np.dot(vp, vm) / np.dot(vm, vm))
            ep = np.sqrt(np.mean((vp - vr) ** 2)) / np.sqrt(np.mean(vr**2))
            em = np.sqrt(np.mean((vm - vr) ** 2)) / np.sqrt(np.mean(vr**2))
            ratio[i] = (peak, slope, ep, em)
            unit = "m/s" if i < 3 else "rad/s"
            vb_rows.append(f"| e{i + 1} | {fmt(np.max(np.abs(vm)))} {unit} | {peak:.4f} | {slope:.4f} | {fmt(ep)} | {fmt(em)} |")

        # P0 and the residual torques.
        p0rows = []
        t_rest = (t_move[1] + 0.5, t_c)
        p0 = {}
        for tag, label in (
            ("s1_p0_default", "P0, default facility (2–5 % model errors, friction, 0.3 % gravity error)"),
            ("s1_p0_nograv", "P0, gravity-compensation error 0 (other errors and friction as default)"),
            ("s1_p0_exact", "P0, exact facility (no model error, no friction)"),
            ("s1_m1", "M1, default facility"),
            ("s1_m1_exact", "M1, exact facility"),
        ):
            r = res[tag]
            if not r.ok:
                p0rows.append(f"| {label} | run failed: {r.error} | | | | |")
                continue
            s = r.series
            ts = s["/orbital_state"]["t"]
            rest = (ts >= t_rest[0]) & (ts < t_rest[1])
            tau = s["/obsw_command"]["tau"][rest]
            J = s["/orbital_state"]["J"]
            i0, i1 = np.flatnonzero(rest)[[0, -1]]
            rate = np.linalg.norm(J[i1, :3] - J[i0, :3]) / (ts[i1] - ts[i0])
            pos_err = norm3(s["/orbital_state"]["pos"] - s["/reference_state"]["pos"])
            summ = r.summary
            p0[tag] = dict(t=ts, perr=pos_err, J=J, tau_rest=np.max(np.abs(tau.mean(axis=0))), rate=rate, drift=summ["momentum_drift_free"], track=summ["tracking_error"])
            p0rows.append(
                f"| {label} | {fmt(np.max(np.abs(tau.mean(axis=0))))} | {fmt(summ['momentum_drift_free']['linear'])} / {fmt(summ['momentum_drift_free']['angular'])} | {fmt(rate)} | {fmt(summ['tracking_error']['base_position_max'])} | {fmt(summ['tracking_error']['base_rotation_max'])} |"
            )
        fig, axes = plt.subplots(1, 2, figsize=(12, 5.4))
        styles = {"s1_p0_default": ("tab:red", "-"), "s1_p0_nograv": ("tab:orange", "--"), "s1_p0_exact": ("tab:purple", "-."), "s1_m1": ("tab:blue", "-"), "s1_m1_exact": ("tab:cyan", ":")}
        names = {"s1_p0_default": "P0, default errors", "s1_p0_nograv": "P0, no gravity-comp. error", "s1_p0_exact": "P0, exact facility", "s1_m1": "M1, default errors", "s1_m1_exact": "M1, exact facility"}
        for tag, d in p0.items():
            c, ls = styles[tag]
            axes[0].semilogy(d["t"], np.maximum(d["perr"], 1e-9), ls, color=c, label=names[tag])
            axes[1].semilogy(d["t"], np.maximum(norm3(d["J"][:, :3] - d["J"][0, :3]), 1e-16), ls, color=c, label=names[tag])
        for a in axes:
            a.axvspan(*t_move, color="tab:blue", alpha=0.08, label="arm motion")
            a.axvspan(*t_rest, color="tab:green", alpha=0.08, label="at rest (τ̂ window)")
            a.axvline(t_c, color="0.4", lw=0.8, ls="--", label="first push")
            a.set_xlabel("time (s)")
        h, lab = axes[0].get_legend_handles_labels()
        fig.legend(h, lab, loc="outside lower center", ncol=4)
        axes[0].set_ylabel("|p_b − p_b,ref| (m)")
        axes[0].set_title("spacecraft position error against the reference")
        axes[0].set_ylim(1e-8, 10)
        axes[1].set_ylabel("|𝒥_lin(t) − 𝒥_lin(0)| (N s)")
        axes[1].set_title("linear momentum drift (M1: exactly 0 before the push, not shown)")
        axes[1].set_ylim(1e-6, 10)
        fig.suptitle("Scenario 1, baseline P0 (full Hamel equations driven by τ̂) against M1", fontsize=12)
        fp0 = self.fig(fig, "s1_lwr4_p0_drift.png", "P0's spacecraft drift with and without the gravity-compensation error, against M1.")

        sp1, sm1 = p1.summary, m1.summary
        err = cfg["facility"]["errors"]
        self.section(
            f"""
## 1. Scenario 1 on the fixed-base LWR-4 (paper Sec. VI-A, Figs. 8 and 9)

`assets/scenarios/scenario1_lwr4.toml`, {self.d_s1:g} s: the 105 kg spacecraft, a free-floating
joint-space PD moving the arm from {t_move[0]:g} s to {t_move[1]:g} s, half-sine pushes at the
flange from {t_c:g} s (the paper's manual contacts), the scenario's facility errors (masses
{err['mass']:.0%}, centres of mass {err['com']:.0%}, inertias {err['inertia']:.0%}, gravity {err['gravity']:.1%}), joint friction and
default sensors. 𝒥(0) = 0.

{f8}

Momentum drift before the first contact (`momentum_drift_free`, max |𝒥(t) − 𝒥(0)|): P1
{fmt(sp1['momentum_drift_free']['linear'])} N s / {fmt(sp1['momentum_drift_free']['angular'])} N m s,
M1 {fmt(sm1['momentum_drift_free']['linear'])} N s / {fmt(sm1['momentum_drift_free']['angular'])} N m s.
Momentum gained in the pushes (|𝒥(end) − 𝒥(first contact)|, linear): P1
{fmt(sp1['contact']['momentum_gain']['linear'])} N s, M1 {fmt(sm1['contact']['momentum_gain']['linear'])} N s,
reference {fmt(sm1['reference']['contact']['momentum_gain']['linear'])} N s.

Contacts. For each push: the largest deviation of the momentum increment from the reference's,
max |(𝒥_lin(t) − 𝒥_lin(t_0)) − (𝒥_lin,ref(t) − 𝒥_lin,ref(t_0))| from the push start t_0 to 0.3 s
after its end, in N s and relative to the reference's increment ("spike"), and the final
increment relative to the reference's. The impact stands for the paper's manual, impact-like
contacts: a single 30 ms half-sine push along the tool axis (through the wrist joints) with the
impulse of the first shipped push's axial component (a lateral impact of that size swings the
LWR-4's wrist beyond its velocity limits and the safety supervisor stops the run).

| method | push | max deviation (N s) | spike (relative) | increment ratio |
|---|---|---|---|---|
{chr(10).join(rows)}

{fimp}

{f9}

P1 against M1 (the paper's comparison; same facility, same noise): the ratio of the peaks of
|V_b,i| before the first contact, and the least-squares slope k of V_b,i(P1) on V_b,i(M1)
(k < 1: P1 underestimates), both on 50 ms moving averages. The last two columns are the RMS errors against the reference
orbital robot relative to its RMS (M1's error is the facility's: model errors, friction, sensors).

| basis | M1 peak | peak P1 / M1 | slope k | P1 RMS error | M1 RMS error |
|---|---|---|---|---|---|
{chr(10).join(vb_rows)}

{fp0}

P0 (the full Hamel equations driven by the OBSW's τ̂). "τ̂ at rest" is the largest |mean τ̂_i| over
{t_rest[0]:g}–{t_rest[1]:g} s (arm at rest, before the push); the drift rate is |Δ𝒥_lin| / Δt over the same window.

| run | τ̂ at rest (N m) | momentum drift before contact (N s / N m s) | drift rate at rest (N) | base position error before contact (m) | base rotation error (rad) |
|---|---|---|---|---|---|
{chr(10).join(p0rows)}
"""
        )
        # Claims.
        dp1 = sp1["momentum_drift_free"]
        dm1 = sm1["momentum_drift_free"]
        self.claim(
            "M1 keeps 𝒥 = 𝒥(0) during arm motion (Fig. 8 right)",
            "𝒥 constant until the first contact",
            f"max |𝒥 − 𝒥(0)| = {fmt(dm1['linear'])} N s, {fmt(dm1['angular'])} N m s",
            "reproduced" if max(dm1.values()) < 1e-9 else "not reproduced",
            "𝒥 is the integrated state: with no wrench it is constant to the last bit, whatever the noise on q, q̇",
        )
        self.claim(
            "P1 violates 𝒥(0) during arm motion (Fig. 8 left)",
            "visible drift of 𝒥 before contact",
            f"max |𝒥 − 𝒥(0)| = {fmt(dp1['linear'])} N s, {fmt(dp1['angular'])} N m s",
            "reproduced" if dp1["linear"] > 1e3 * max(dm1["linear"], 1e-15) else "not reproduced",
            "the filtered, differentiated q̇ lags the true q̈; the size depends on the sensor noise and the filter (see the cut-off sweep)",
        )
        ks = [ratio[i][1] for i in range(6)]
        lowest = sorted(range(6), key=lambda i: ks[i])[:2]
        under45 = ks[3] < 1 and ks[4] < 1
        visible = min(ks[3], ks[4]) < 0.99
        st = "reproduced" if under45 and visible and set(lowest) == {3, 4} else ("partly" if under45 or set(lowest) & {3, 4} else "not reproduced")
        self.claim(
            "P1 underestimates V_b, most in e4, e5 (Fig. 9)",
            "P1's |V_b| below M1's, mostly in e4, e5",
            "slope k of P1 on M1: " + ", ".join(f"e{i + 1} {ks[i]:.4f}" for i in range(6)),
            st,
            "k < 1 means underestimation; with the simulated encoders (2 µrad noise) P1's error is a filter lag of a few per mille, far below the paper's visibly lower curves",
        )
        def worst(label, m):
            return max((x[0] for x in spike.get(label, {}).get(m, [])), default=math.nan)

        sh = {m: worst("shipped pushes", m) for m in ("p1", "m1")}
        im = {m: worst("impact", m) for m in ("p1", "m1")}
        self.claim(
            "P1 shows spikes in 𝒥 at contacts, M1 consistent increments (Fig. 8)",
            "spikes (P1) against steps (M1)",
            f"largest deviation from the reference's increment, relative: shipped 0.4–0.5 s pushes P1 {fmt(sh['p1'])}, M1 {fmt(sh['m1'])}; 30 ms impact P1 {fmt(im['p1'])}, M1 {fmt(im['m1'])}",
            "reproduced" if im["p1"] > 0.1 and im["p1"] > 2 * im["m1"] else ("partly" if im["p1"] > im["m1"] else "not reproduced"),
            "P1's 𝒥 follows M_bq q̈̃ through the 10 Hz filter: a sharp contact accelerates the arm faster than the filter, so 𝒥 overshoots and comes back; smooth pushes are slower than the filter and show no spike. M1's residual deviation is the F/T sensor's one-period delay",
        )
        d0 = p0.get("s1_p0_default")
        dng = p0.get("s1_p0_nograv")
        dex = p0.get("s1_p0_exact")
        if d0 and dng and dex:
            order = [d0, dng, dex]
            monotone = sorted(order, key=lambda d: d["tau_rest"]) == sorted(order, key=lambda d: d["rate"])
            self.claim(
                "P0 drifts from residual torques in τ̂ (~0.1 N m at rest from gravity-compensation error)",
                "non-physical spacecraft motion at rest",
                f"τ̂ at rest / drift rate at rest: default {fmt(d0['tau_rest'])} N m / {fmt(d0['rate'])} N; no gravity-scale error {fmt(dng['tau_rest'])} N m / {fmt(dng['rate'])} N; exact facility {fmt(dex['tau_rest'])} N m / {fmt(dex['rate'])} N. Base position error before contact {fmt(d0['track']['base_position_max'])} m (M1: {fmt(sm1['tracking_error']['base_position_max'])} m)",
                "reproduced" if monotone and dex["rate"] < 0.1 * d0["rate"] else "partly",
                "the drift rate follows the residual τ̂ the OBSW applies to hold the real arm. Removing only the 0.3 % gravity-scale error does not remove the residual: the mass and centre-of-mass errors also miscompensate gravity (here the two partly cancel, so the residual grows); only an exact facility removes it",
            )

    # ---------------------------------------------------------------- 2. Scenario 1, vehicle
    def scenario1_vehicle(self, res: dict[str, Result]):
        p1, m3 = res["s1v_p1"], res["s1v_m3"]
        for r in (p1, m3):
            if not r.series:
                raise RuntimeError(f"{r.run.tag} failed: {r.error}")
        fig, axes = plt.subplots(5, 2, figsize=(12, 14), sharex=True)
        info = {}
        for col, r in enumerate((p1, m3)):
            s = r.series
            os_, rs, ps, me, ct = s["/orbital_state"], s["/reference_state"], s["/plant_state"], s["/measurement"], s["/contact"]
            t = os_["t"]
            win = contact_windows(ct["t"], ct["active"])
            wb = wrench_at_base(self.chain_600, me["q"], me["f_e"])
            name = r.run.method.upper()
            first = win[0][0] if win else t[-1]
            info[r.run.method] = dict(win=win, t=t)
            for row, sl, unit in ((0, 0, "N s"), (1, 1, "N m s")):
                ax = axes[row, col]
                plot6(ax, t, ps["J"], sl, label_prefix="𝒥̃ measured ")
                plot6(ax, t, os_["J"], sl, style="--", lw=0.9, label_prefix="𝒥 HLS ", alpha=0.9)
                plot6(ax, t, rs["J"], sl, style=":", lw=1.2, label_prefix="𝒥 reference ", alpha=0.9)
                ax.set_ylabel(f"𝒥 {'linear' if sl == 0 else 'angular'} ({unit})")
                ax.set_title(f"{name}: momentum map, {'linear' if sl == 0 else 'angular'} part")
                shade(ax, win)
                ax.legend(loc="lower left", ncol=3)
            ax = axes[2, col]
            pre = t < first
            log_drift(
                ax,
                t[pre],
                [
                    ("|𝒥̃| measured, linear (N s)", norm3(ps["J"][pre, :3]), "0.2", "-"),
                    ("|𝒥̃| measured, angular (N m s)", norm3(ps["J"][pre, 3:]), "0.6", "-"),
                    ("|𝒥| HLS, linear (N s)", norm3(os_["J"][pre, :3]), "tab:red", "-"),
                    ("|𝒥| HLS, angular (N m s)", norm3(os_["J"][pre, 3:]), "tab:orange", "--"),
                ],
                ylim=(1e-6, 1.0),
            )
            ax.set_title(f"{name}: |𝒥| before the first contact (50 ms moving average)")
            ax.set_ylabel("N s, N m s")
            ax.legend(loc="upper left", fontsize=7.5, ncol=2)
            for row, sl, unit in ((3, 0, "N"), (4, 1, "N m")):
                ax = axes[row, col]
                plot6(ax, t, wb, sl, label_prefix="f " if sl == 0 else "n ")
                ax.set_ylabel(f"{'force' if sl == 0 else 'moment'} ({unit})")
                ax.set_title(f"{name}: contact wrench at {{B}}, J_bᵀF_e, {'force' if sl == 0 else 'moment'}")
                shade(ax, win)
                ax.legend(loc="upper left", ncol=4)
            axes[4, col].set_xlabel("time (s)")
        for row in (0, 1, 3, 4):
            lo = min(axes[row, c].get_ylim()[0] for c in range(2))
            hi = max(axes[row, c].get_ylim()[1] for c in range(2))
            for c in range(2):
                axes[row, c].set_ylim(lo, hi)
        fig.suptitle("Scenario 1 on the admittance vehicle (paper Fig. 11): P1 (left) and M3 (right)", fontsize=13)
        f11 = self.fig(fig, "s1_vehicle_momentum_contact.png", "Scenario 1 on the admittance vehicle: momentum map measured on the facility 𝒥̃ (solid), the HLS's 𝒥 (dashed) and the reference (dotted); |𝒥| before contact; contact wrench at {B}.")
        sp, sm = p1.summary, m3.summary
        end = duration_of(m3.config)
        rows = []
        for lab, s in (("P1", sp), ("M3", sm), ("reference", sm["reference"])):
            c = s["contact"]
            rows.append(f"| {lab} | {fmt(c['first_s'])} | {fmt(c['duration_s'])} | {c['count']} | {fmt(c['momentum_gain']['linear'])} | {fmt(c['momentum_gain']['angular'])} |")
        nz = {m: res[f"s1v_noisy_{m}"] for m in ("p1", "m3")}
        if all(r.ok for r in nz.values()):
            a, b = nz["p1"].summary, nz["m3"].summary
            noisy_txt = (
                f"With {fmt(self.noisy_encoder)} rad encoder noise (50 times the default 2e-6 rad), P1's momentum error before contact grows to "
                f"{fmt(a['momentum_drift_free']['linear'])} N s (M3: {fmt(b['momentum_drift_free']['linear'])}), and the ratios P1 / M3 become: contact duration "
                f"{a['contact']['duration_s'] / b['contact']['duration_s']:.4f}, momentum gained {a['contact']['momentum_gain']['linear'] / b['contact']['momentum_gain']['linear']:.4f} (linear)."
            )
            self.noisy_ratio = a["contact"]["momentum_gain"]["linear"] / b["contact"]["momentum_gain"]["linear"]
        else:
            noisy_txt = "The runs with noisier encoders stopped: " + "; ".join(f"{m.upper()}: {r.error}" for m, r in nz.items() if not r.ok) + "."
            self.noisy_ratio = math.nan
        rd = sp["contact"]["duration_s"] / sm["contact"]["duration_s"]
        rgl = sp["contact"]["momentum_gain"]["linear"] / sm["contact"]["momentum_gain"]["linear"]
        rga = sp["contact"]["momentum_gain"]["angular"] / sm["contact"]["momentum_gain"]["angular"]
        ended = {m: (info[m]["win"][-1][1] < end - 2e-3) if info[m]["win"] else False for m in info}
        fdp, fdm = sp["facility_momentum_drift_free"], sm["facility_momentum_drift_free"]
        if all(ended.values()):
            contact_note = "the shipped file runs 15 s and stops during the contact; this run lets the contact end, at " + ", ".join(f"{m.upper()} {info[m]['win'][-1][1]:.2f} s" for m in ("p1", "m3"))
        else:
            contact_note = "the contact had not ended when the run stopped, so the contact durations and momenta are truncated at the end of the run"
        self.p1m3 = (rd, rgl, rga)
        self.section(
            f"""
## 2. Scenario 1 on the admittance vehicle (paper Sec. VI-B1, Fig. 11)

`assets/scenarios/scenario1_vehicle.toml`, run for {end:g} s ({contact_note}): the 600 kg spacecraft, a free-floating Cartesian PD
driving the end-effector towards a stationary client plane, the LWR-4 on a position-controlled
vehicle (8 Hz servo, 2 interface cycles of set-point delay). 𝒥̃ is the momentum map measured on
the facility (vehicle pose, its 10 Hz-filtered differentiated twist, the joints), the paper's
plotted quantity.

{f11}

| run | first contact (s) | contact duration (s) | contacts | momentum gained after the first contact, linear (N s) | angular (N m s) |
|---|---|---|---|---|---|
{chr(10).join(rows)}

Ratios P1 / M3: contact duration **{rd:.4f}**, momentum gained **{rgl:.4f}** (linear) and
**{rga:.4f}** (angular); the paper reports a longer contact and about 2× the momentum for P1.
Contact ended before the end of the run: P1 {'yes' if ended['p1'] else 'no'}, M3 {'yes' if ended['m3'] else 'no'}.
Momentum before the first contact: HLS state P1 {fmt(sp['momentum_drift_free']['linear'])} N s /
{fmt(sp['momentum_drift_free']['angular'])} N m s, M3 {fmt(sm['momentum_drift_free']['linear'])} /
{fmt(sm['momentum_drift_free']['angular'])}; measured on the facility (𝒥̃) P1 {fmt(fdp['linear'])} /
{fmt(fdp['angular'])}, M3 {fmt(fdm['linear'])} / {fmt(fdm['angular'])}.

Why the ratio is {rgl:.2f} and not 2: the paper explains the difference by P1's erroneous V_b
changing the contact. Here P1's momentum error before contact
({fmt(sp['momentum_drift_free']['linear'])} N s) is about {fmt(sp['momentum_drift_free']['linear'] / max(sm['contact']['momentum_gain']['linear'], 1e-12))} of the
momentum exchanged in the contact, and its base twist error before contact is
{fmt(sp['tracking_error']['base_twist_max'])} (M3: {fmt(sm['tracking_error']['base_twist_max'])}):
with the simulated sensors (2 µrad encoder noise, 1 µrad quantization) P1's differentiated joint
velocities are nearly exact, so both methods approach the client with the same state and the
contact is the same. {noisy_txt} The cut-off sweep (Sec. 5) shows the ratio against P1's filter.
The contact itself is set by the Cartesian PD pressing its goal 2 cm beyond the plane until the
recoiling spacecraft pulls the arm away, which a small error in the approach does not change.
"""
        )
        self.claim(
            "M3: 𝒥 → 0 before contact, violated by P1 (Fig. 11 insets)",
            "M3 keeps 𝒥̃ ≈ 0, P1 does not",
            f"HLS 𝒥 drift: M3 {fmt(sm['momentum_drift_free']['linear'])} N s, P1 {fmt(sp['momentum_drift_free']['linear'])} N s; measured 𝒥̃: M3 {fmt(fdm['linear'])}, P1 {fmt(fdp['linear'])} N s",
            "partly",
            "the simulated spacecraft's 𝒥 is exactly constant under M3 and not under P1, but the 𝒥̃ measured on the facility is dominated by the vehicle's servo lag and its 10 Hz twist filter, which are the same for both methods",
        )
        self.claim(
            "P1 keeps contact longer and gains ~2× the momentum of M3 (Fig. 11)",
            "duration P1 > M3; momentum P1 / M3 ≈ 2",
            f"duration P1 / M3 = {rd:.4f}; momentum gained P1 / M3 = {rgl:.4f} (lin), {rga:.4f} (ang); with 50× encoder noise {self.noisy_ratio:.4f}",
            "reproduced" if 1.5 < rgl < 3 else "not reproduced",
            "P1's state error before contact is negligible next to the contact impulse with the simulated sensors, so the contacts coincide (see Sec. 2 and the cut-off sweep)",
        )

    # ---------------------------------------------------------------- 3. Scenario 2
    def scenario2(self, res: dict[str, Result]):
        m3 = res["s2_m3"]
        if not m3.series:
            raise RuntimeError(f"s2_m3 failed: {m3.error}")
        s = m3.series
        os_, ob, me, ct, ps = s["/orbital_state"], s["/obsw_command"], s["/measurement"], s["/contact"], s["/plant_state"]
        t = os_["t"]
        win = contact_windows(ct["t"], ct["active"])
        wb = wrench_at_base(self.chain_600, me["q"], me["f_e"])
        # Settling of 𝒥 → 0.
        frac = 0.02

        def settle(r: Result):
            s = r.series["/orbital_state"]
            t = s["t"]
            out = {}
            for part, sl in (("linear", slice(0, 3)), ("angular", slice(3, 6))):
                nrm = norm3(s["J"][:, sl])
                thr = frac * nrm.max()
                above = np.flatnonzero(nrm > thr)
                last = t[above[-1]] if above.size else 0.0
                out[part] = dict(peak=nrm.max(), thr=thr, ts=last, settled=bool(above.size == 0 or above[-1] < len(t) - 1), final=nrm[-1])
            return out

        ts_m3 = settle(m3)
        fig, axes = plt.subplots(7, 1, figsize=(11, 17), sharex=True)
        for i in range(ob["tau"].shape[1]):
            axes[0].plot(t, ob["tau"][:, i], lw=1.0, label=f"τ̂{i + 1}")
        axes[0].set_ylabel("τ̂ (N m)")
        axes[0].set_title("OBSW joint torques τ̂")
        axes[0].legend(loc="upper right", ncol=7)
        plot6(axes[1], t, ob["f_b"], 0, label_prefix="F̂_b ")
        axes[1].set_ylabel("force (N)")
        axes[1].set_title("OBSW spacecraft wrench F̂_b (in {B}), force")
        plot6(axes[2], t, ob["f_b"], 1, label_prefix="F̂_b ")
        axes[2].set_ylabel("moment (N m)")
        axes[2].set_title("OBSW spacecraft wrench F̂_b, moment")
        plot6(axes[3], t, wb, 0, label_prefix="J_bᵀF_e ")
        axes[3].set_ylabel("force (N)")
        axes[3].set_title("contact wrench at {B}, J_bᵀF_e (F/T measured), force")
        plot6(axes[4], t, wb, 1, label_prefix="J_bᵀF_e ")
        axes[4].set_ylabel("moment (N m)")
        axes[4].set_title("contact wrench at {B}, moment")
        plot6(axes[5], t, os_["J"], 0, label_prefix="𝒥 ")
        plot6(axes[5], t, ps["J"], 0, style=":", lw=1.0, label_prefix="𝒥̃ ")
        axes[5].set_ylabel("𝒥 linear (N s)")
        axes[5].set_title("momentum map 𝒥 (HLS, solid) and 𝒥̃ (measured on the facility, dotted), linear")
        plot6(axes[6], t, os_["J"], 1, label_prefix="𝒥 ")
        plot6(axes[6], t, ps["J"], 1, style=":", lw=1.0, label_prefix="𝒥̃ ")
        axes[6].set_ylabel("𝒥 angular (N m s)")
        axes[6].set_title("momentum map, angular")
        axes[6].set_xlabel("time (s)")
        for a, part in ((axes[5], "linear"), (axes[6], "angular")):
            if ts_m3[part]["settled"]:
                a.axvline(ts_m3[part]["ts"], color="k", ls="--", lw=1.0, label=f"t_s = {ts_m3[part]['ts']:.2f} s ({frac:.0%} of peak)")
        for a in axes:
            shade(a, win)
        for a in axes[1:]:
            a.legend(loc="upper right", ncol=4)
        fig.suptitle("Scenario 2 (paper Fig. 12): M3 with a fully-actuated OBSW and repeated contacts", fontsize=13)
        f12 = self.fig(fig, "s2_fully_actuated.png", "Scenario 2, M3: OBSW actuation τ̂ and F̂_b, contact wrench at {B}, momentum map (grey: contact).")

        rows = []
        st = {}
        for tag in ("s2_m3", "s2_p1"):
            r = res[tag]
            if not r.ok:
                rows.append(f"| {tag[-2:].upper()} | run failed: {r.error} | | | | | |")
                continue
            st[tag] = settle(r)
            c = r.summary["contact"]
            for part in ("linear", "angular"):
                x = st[tag][part]
                unit = "N s" if part == "linear" else "N m s"
                ts = f"{x['ts']:.3f}" if x["settled"] else f"not settled (> {duration_of(r.config):g})"
                rows.append(f"| {tag[-2:].upper()} | {part} | {fmt(x['peak'])} {unit} | {fmt(x['thr'])} {unit} | {ts} | {fmt(x['final'])} {unit} | {c['count']} (first {fmt(c['first_s'])} s) |")
        # Force balance at the end.
        last = t >= t[-1] - 1.0
        fb, we = ob["f_b"][last], wb[last]
        bal = np.mean(norm3(fb[:, :3] + we[:, :3]))
        mag = np.mean(norm3(fb[:, :3]))
        bal_a = np.mean(norm3(fb[:, 3:] + we[:, 3:]))
        mag_a = np.mean(norm3(fb[:, 3:]))
        in_contact_end = bool(ct["active"][-1])
        x = st.get("s2_m3")
        self.section(
            f"""
## 3. Scenario 2: fully-actuated OBSW with repeated contacts (paper Sec. VI-B2, Fig. 12)

`assets/scenarios/scenario2_vehicle.toml`, {duration_of(m3.config):g} s: the fully-actuated OBSW holds the 600 kg
spacecraft at its initial pose and drives the end-effector into a client box fixed in the lab.

{f12}

Settling time of 𝒥 → 0: for each part (linear, angular), **t_s is the last time at which
|𝒥(t)| exceeds {frac:.0%} of its peak over the run** (HLS state, 1 kHz samples); "not settled"
when it still exceeds it at the end.

| method | part | peak \\|𝒥\\| | threshold | t_s (s) | \\|𝒥\\| at the end | contact onsets |
|---|---|---|---|---|---|---|
{chr(10).join(rows)}

Force balance over the last second (M3): mean |F̂_b,lin + (J_bᵀF_e)_lin| = {fmt(bal)} N against
mean |F̂_b,lin| = {fmt(mag)} N; moments {fmt(bal_a)} N m against {fmt(mag_a)} N m; in contact at the
end: {'yes' if in_contact_end else 'no'}.
"""
        )
        if x:
            ok = x["linear"]["settled"] and x["angular"]["settled"]
            self.claim(
                "Scenario 2: fully-actuated OBSW, multiple contacts, 𝒥 → 0 by force balance of F̂_b and J_bᵀF_e (Fig. 12)",
                "several contacts; 𝒥 → 0 after t > 50 s",
                f"{m3.summary['contact']['count']} contact onsets; t_s = {fmt(x['linear']['ts'])} s (lin), {fmt(x['angular']['ts'])} s (ang) at {frac:.0%} of peak; end residual |F̂_b + J_bᵀF_e| = {fmt(bal)} N vs |F̂_b| = {fmt(mag)} N",
                "reproduced" if ok and m3.summary["contact"]["count"] > 1 else "partly",
                "the spacecraft controller and the contact reach a static balance; the time scale differs from the paper's (different gains, client and first contact time)",
            )

    # ---------------------------------------------------------------- 4. Theorems
    def theorems(self, res: dict[str, Result]):
        cases = [
            ("t1_same", "identical arm, exact facility, ideal sensors", "tab:blue", "-"),
            ("t1_known40", "OGFM arm ±40 % (known), exact, ideal sensors", "tab:green", "--"),
            ("t1_default", "identical arm, default errors (2–5 %), friction, sensors", "tab:orange", "-"),
        ] + [
            (f"t1_unknown{e:g}", f"identical arm model, {e:.0%} unknown errors, friction, sensors", c, "-.")
            for e, c in zip(self.unknown_errors, ("tab:red", "tab:purple", "tab:brown"))
        ]
        fig, axes = plt.subplots(1, 3, figsize=(15, 5.4))
        rows = []
        t1 = {}
        for tag, label, c, ls in cases:
            r = res[tag]
            if not r.series:
                rows.append(f"| {cell(label)} | run failed: {cell(r.error)} | | |")
                continue
            if r.stopped:
                label = f"{label} (stopped at {r.series['/orbital_state']['t'][-1]:.2f} s)"
            o, rf = r.series["/orbital_state"], r.series["/reference_state"]
            t = o["t"]
            eq = np.max(np.abs(o["q"] - rf["q"]), axis=1)
            ep = norm3(o["pos"] - rf["pos"])
            er = quat_angle(o["quat"], rf["quat"])
            axes[0].semilogy(t, np.maximum(eq, 1e-12), ls, color=c, label=label)
            axes[1].semilogy(t, np.maximum(ep, 1e-12), ls, color=c, label=label)
            axes[2].semilogy(t, np.maximum(er, 1e-12), ls, color=c, label=label)
            if r.stopped:
                for a, y in zip(axes, (eq, ep, er)):
                    a.plot([t[-1]], [max(y[-1], 1e-12)], "x", color=c, ms=10, mew=2)
            else:
                t1[tag] = (eq.max(), ep.max(), er.max())
            rows.append(f"| {cell(label)} | {fmt(eq.max())} | {fmt(ep.max())} | {fmt(er.max())} |" + (f" {cell(r.error)} |" if r.stopped else " |"))
        for a, yl, ttl in zip(axes, ("max_i |q_i − q_i,ref| (rad)", "|p_b − p_b,ref| (m)", "rotation error of g_b (rad)"), ("joint positions", "spacecraft position", "spacecraft orientation")):
            a.set_xlabel("time (s)")
            a.set_ylabel(yl)
            a.set_title(ttl)
            a.set_ylim(1e-10, 1)
        h, lab = axes[0].get_legend_handles_labels()
        fig.legend(h, lab, loc="outside lower center", ncol=3, fontsize=8.5)
        fig.suptitle("Theorem 1: M1 on fixed-base OGFMs with different arms, trajectory error against the reference orbital robot", fontsize=12)
        ft1 = self.fig(fig, "theorem1_ogfm_arms.png", "Theorem 1: M1's trajectory error against the reference with the same arm, a known ±40 % different arm, and unknown model errors.")

        fig, axes = plt.subplots(1, 4, figsize=(19, 4.8))
        t2rows = []
        t2 = {}
        for tag, label, c, ls in (
            ("t2_paper_dt1ms", "paper map (Theorem 2), 20 kg vehicle", "tab:red", "-"),
            ("t2_general_dt1ms", "general map, 20 kg vehicle", "tab:blue", "-"),
            ("t2_paper_body105", "paper map, vehicle = spacecraft body (105 kg)", "tab:green", "--"),
        ):
            r = res[tag]
            if not r.ok:
                continue
            o, rf = r.series["/orbital_state"], r.series["/reference_state"]
            t = o["t"]
            ep = norm3(o["pos"] - rf["pos"])
            er = quat_angle(o["quat"], rf["quat"])
            em = np.linalg.norm(o["mu"] - rf["mu"], axis=1)
            axes[0].semilogy(t, np.maximum(ep, 1e-12), ls, color=c, label=label)
            axes[1].semilogy(t, np.maximum(er, 1e-12), ls, color=c, label=label)
            axes[2].semilogy(t, np.maximum(em, 1e-12), ls, color=c, label=label)
            t2[tag] = em.max()
        for a, yl, ttl in zip(axes, ("|p_b − p_b,ref| (m)", "rotation error (rad)", "|μ − μ_ref| (6-norm, m/s and rad/s)"), ("spacecraft position", "spacecraft orientation", "locked velocity μ")):
            a.set_xlabel("time (s)")
            a.set_ylabel(yl)
            a.set_title(ttl)
            a.set_ylim(1e-8, 1)
        for vmap, c in (("paper", "tab:red"), ("general", "tab:blue")):
            xs = [dt * 1e3 for dt in self.t2_dts]
            ys = [res[f"t2_{vmap}_dt{dt * 1e3:g}ms"].summary["tracking_error_total"]["base_rotation_max"] if res[f"t2_{vmap}_dt{dt * 1e3:g}ms"].ok else math.nan for dt in self.t2_dts]
            axes[3].loglog(xs, ys, "o-", color=c, label=f"{vmap} map, 20 kg vehicle")
        axes[3].set_xticks([dt * 1e3 for dt in self.t2_dts])
        axes[3].xaxis.set_major_formatter(matplotlib.ticker.FormatStrFormatter("%g"))
        axes[3].xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        axes[3].set_xlabel("control period dt (ms)")
        axes[3].set_ylabel("max rotation error over the run (rad)")
        axes[3].set_title("convergence with the control period")
        axes[3].legend(loc="center right", fontsize=8)
        axes[0].legend(loc="lower right", fontsize=8)
        fig.suptitle("Theorem 2 on the impedance vehicle (M2, exact facility, ideal sensors; time series at dt = 1 ms): the paper's map against the general map", fontsize=12)
        ft2 = self.fig(fig, "theorem2_gap.png", "Theorem 2 gap: pose and locked-velocity error against the reference for the paper's vehicle map and the general map.")
        for tag, label in [(f"t2_{m}_dt{dt * 1e3:g}ms", f"{m} map, 20 kg vehicle, dt = {dt * 1e3:g} ms") for dt in self.t2_dts for m in ("paper", "general")] + [
            ("t2_paper_body105", "paper map, vehicle body = spacecraft (105 kg), dt = 1 ms"),
            ("t2_general_body105", "general map, vehicle body = spacecraft (105 kg), dt = 1 ms"),
            ("t2_general_nominal", "general map, 20 kg, shipped scenario (exact facility, default sensors)"),
            ("t2_general_errors", "general map, 20 kg, default facility errors, friction and sensors"),
        ]:
            r = res[tag]
            if r.summary is None:
                t2rows.append(f"| {label} | run failed: {cell(r.error)} | | | |")
                continue
            if r.stopped:
                label = f"{label} — {r.error.split(':')[0]}"
            tr = r.summary["tracking_error_total"]
            t2rows.append(f"| {label} | {fmt(tr['base_position_max'])} | {fmt(tr['base_rotation_max'])} | {fmt(tr['base_twist_max'])} | {fmt(tr['q_max'])} |")
            t2[tag + "_sum"] = tr
        self.section(
            f"""
## 4. The theorems as figures

### Theorem 1: an OGFM with different arm parameters follows the orbital robot

`scenario1_lwr4` under M1 for {self.d_t1:g} s. "Known" means the HLS's model of the facility arm
(`facility.arm_urdf`) is an LWR-4 whose link masses, centres of mass and inertias differ from the
orbital arm's by up to ±40 % (the same factors as `tests/theorems.rs`), and the facility is that
arm exactly; "unknown" errors are `facility.errors` (the true arm differs from the HLS's model).
Ideal sensors: no noise, bias, quantization, F/T contact threshold or measurement delay; joint
velocities by differencing.

{ft1}

| case | max joint error (rad) | max position error (m) | max rotation error (rad) | note |
|---|---|---|---|---|
{chr(10).join(rows)}

### Theorem 2: the paper's vehicle map against the general map

The impedance vehicle (M2, `scenario1_impedance`, {self.d_t2:g} s; the CLI selects the map with
`hls.vehicle_map = "paper" | "general"`): the LWR-4 on a 20 kg vehicle body (inertias 0.4, 0.5,
0.3 kg m²) simulates the 105 kg spacecraft; exact facility and ideal sensors unless stated. The
paper's map keeps μ but the pose follows μ − Ā_l q̇ ≠ μ − Â_l q̇; with the vehicle body equal to
the spacecraft (Ā_l = Â_l) the gap closes.

{ft2}

Whole-run errors against the reference (`tracking_error_total`):

| case | position (m) | rotation (rad) | twist (6-norm) | joints (rad) |
|---|---|---|---|---|
{chr(10).join(t2rows)}

The general map's error halves with the control period (it is the discretization of a
zero-order-hold command on an open-loop vehicle); the paper map's rotation error does not
change with the period: it is the structural gap.
"""
        )
        if "t1_known40" in t1 and "t1_same" in t1:
            a, b = t1["t1_known40"], t1["t1_same"]
            self.claim(
                "Theorem 1: a fixed-base OGFM with a different arm reproduces (q, q̇) of the orbital robot (eq. 13)",
                "identical joint trajectories for any OGFM arm",
                f"known ±40 % arm: joint error {fmt(a[0])} rad, position {fmt(a[1])} m (identical arm: {fmt(b[0])} rad, {fmt(b[1])} m); unknown errors: " + ", ".join(f"{e:.0%}: " + (fmt(t1[f't1_unknown{e:g}'][0]) + " rad" if f"t1_unknown{e:g}" in t1 else "stopped by the supervisor") for e in self.unknown_errors),
                "reproduced" if a[0] < 10 * max(b[0], 1e-9) and a[0] < 1e-3 else "partly",
                "with the OGFM's model known the different arm adds no error beyond the 1 kHz discretization; unknown model errors are not covered by the theorem and show up as joint errors",
            )
        gp = t2.get("t2_paper_dt1ms_sum")
        gg = t2.get("t2_general_dt1ms_sum")
        g105 = t2.get("t2_paper_body105_sum")
        if gp and gg and g105:
            small = [t2.get(f"t2_paper_dt{dt * 1e3:g}ms_sum") for dt in self.t2_dts]
            self.claim(
                "Theorem 2 (eq. 14): the vehicle-manipulator reproduces (g_b, μ) of the orbital robot",
                "g_b and μ identical for any vehicle",
                f"paper map, 20 kg vehicle: rotation error {fmt(gp['base_rotation_max'])} rad, max |μ − μ_ref| {fmt(t2.get('t2_paper_dt1ms', math.nan))} (general map {fmt(gg['base_rotation_max'])} rad); vehicle = spacecraft: {fmt(g105['base_rotation_max'])} rad; paper-map rotation error at dt = {', '.join(f'{dt * 1e3:g}' for dt in self.t2_dts)} ms: {', '.join(fmt(s['base_rotation_max']) if s else 'n/a' for s in small)} rad",
                "partly",
                "μ is matched, but g_b only when Ā_l = Â_l (NOTES.md); the general inverse-dynamics map closes the gap up to a first-order discretization error",
            )
        ge, gn = t2.get("t2_general_errors_sum"), t2.get("t2_general_nominal_sum")
        if ge and gn:
            self.claim(
                "Stated limit: M2 rejects errors (e.g. gravity compensation) poorly",
                "low disturbance rejection",
                f"general map, 20 kg vehicle: position error {fmt(ge['base_position_max'])} m with the default facility errors and friction" + (f" ({res['t2_general_errors'].error.split(':')[0]}, vehicle speed beyond 2 m/s)" if res["t2_general_errors"].stopped else f" in {self.d_t2:g} s") + f", {fmt(gn['base_position_max'])} m without",
                "reproduced" if ge["base_position_max"] > 10 * gn["base_position_max"] else "partly",
                "M2 has no feedback on the vehicle pose: every residual torque accelerates the simulated spacecraft",
            )

    # ---------------------------------------------------------------- 5. Sweeps
    def sweeps(self, res: dict[str, Result]):
        def get(tag, f):
            r = res.get(tag)
            return f(r.summary) if r is not None and r.ok else math.nan

        pos = lambda s: s["tracking_error_total"]["base_position_max"]  # noqa: E731
        qerr = lambda s: s["tracking_error_total"]["q_max"]  # noqa: E731
        drift = lambda s: s["momentum_drift_free"]["linear"]  # noqa: E731
        fdrift = lambda s: (s["facility_momentum_drift_free"] or {}).get("linear", math.nan)  # noqa: E731

        def gain_err(s):
            g, gr = s["contact"]["momentum_gain"]["linear"], s["reference"]["contact"]["momentum_gain"]["linear"]
            return (g - gr) / gr if gr > 0 else math.nan

        osc = getattr(self, "osc", None)
        osc_txt = ""
        if osc:
            osc_txt = (
                f"At the default settings (d = 1) the facility's joint velocities already carry a lightly damped "
                f"oscillation: in scenario 1 under M1, at rest ({osc['window'][0]:g}–{osc['window'][1]:g} s), the spectral peak of "
                f"q̇ above 20 Hz is at {osc['freq']:.0f} Hz on joint {osc['joint'] + 1} (RMS {fmt(osc['rms'])} rad/s above 20 Hz). "
                "Each added period of delay removes phase from that loop."
            )
        D = self.delays
        SP = self.setpoint_delays
        lines = [
            ("fixed base, loop delay: M1", "sw_fixed_cmd{}_m1", D, "tab:blue", "o-"),
            ("fixed base, loop delay: P1", "sw_fixed_cmd{}_p1", D, "tab:blue", "s--"),
            ("vehicle, loop delay: M3", "sw_veh_cmd{}_m3", D, "tab:red", "o-"),
            ("vehicle, loop delay: P1", "sw_veh_cmd{}_p1", D, "tab:red", "s--"),
            ("vehicle, set-point delay: M3", "sw_veh_sp{}_m3", SP, "tab:green", "o-"),
            ("vehicle, set-point delay: P1", "sw_veh_sp{}_p1", SP, "tab:green", "s--"),
        ]

        def draw(ax, f, skip=(), log=True):
            for lab, pat, xs, c, st in lines:
                if lab in skip:
                    continue
                tags = [pat.format(d) for d in xs]
                (ax.semilogy if log else ax.plot)(xs, [get(t, f) for t in tags], st, color=c, label=lab)
                bad = [x for x, t in zip(xs, tags) if not res[t].ok]
                if bad:
                    ax.plot(bad, [0.95] * len(bad), "x" if st.startswith("o") else "+", color=c, ms=11, mew=2, transform=ax.get_xaxis_transform(), label=f"{lab.split(': ')[-1]}: run stopped (safety supervisor)")

        fixed = ("fixed base, loop delay: M1", "fixed base, loop delay: P1")
        vehicle = tuple(l[0] for l in lines if l[0] not in fixed)
        fig, axes = plt.subplots(2, 3, figsize=(17, 9.5))
        draw(axes[0, 0], pos, skip=vehicle)
        axes[0, 0].set_title("fixed base: max |p_b − p_b,ref| (whole run)")
        axes[0, 0].set_ylabel("m")
        draw(axes[0, 1], qerr, skip=vehicle, log=False)
        axes[0, 1].set_title("fixed base: max joint error (whole run)")
        axes[0, 1].set_ylabel("rad")
        draw(axes[0, 2], gain_err, skip=vehicle, log=False)
        axes[0, 2].axhline(0, color="0.3", lw=0.8)
        axes[0, 2].set_title("fixed base: (|Δ𝒥| − |Δ𝒥_ref|) / |Δ𝒥_ref| in contact (linear)")
        axes[0, 2].set_ylabel("relative error")
        draw(axes[1, 0], pos, skip=fixed)
        axes[1, 0].set_title("vehicle: max |p_b − p_b,ref| (whole run)")
        axes[1, 0].set_ylabel("m")
        draw(axes[1, 1], gain_err, skip=fixed, log=False)
        axes[1, 1].axhline(0, color="0.3", lw=0.8)
        axes[1, 1].set_title("vehicle: (|Δ𝒥| − |Δ𝒥_ref|) / |Δ𝒥_ref| in contact (linear)")
        axes[1, 1].set_ylabel("relative error")
        draw(axes[1, 2], fdrift, skip=fixed)
        axes[1, 2].set_title("vehicle: drift of the measured 𝒥̃ before contact (linear)")
        axes[1, 2].set_ylabel("N s")
        for a in axes.ravel():
            a.set_xlabel("delay (ms)")
            a.legend(loc="best", fontsize=8)
        fig.suptitle("HLS fidelity against the facility's delay, scenario 1 (loop delay = sensors.measurement_delay + command_delay; vehicle also its set-point delay, delay_cycles × 4 ms)", fontsize=12)
        fdl = self.fig(fig, "sweep_delay.png", "HLS fidelity against the command delay (fixed base and vehicle) and the vehicle's set-point delay.")

        C = self.cutoffs
        fig, axes = plt.subplots(1, 3, figsize=(16, 4.8))
        fixed_p1 = [get(f"sw_fixed_fc{fc:g}_p1", drift) for fc in C]
        veh_p1 = [get(f"sw_veh_fc{fc:g}_p1", drift) for fc in C]
        axes[0].loglog(C, fixed_p1, "s--", color="tab:blue", label="fixed base: P1")
        axes[0].loglog(C, veh_p1, "s--", color="tab:red", label="vehicle: P1")
        axes[0].set_title("momentum drift before contact (HLS 𝒥, linear); M1, M3: exactly 0")
        axes[0].set_ylabel("N s")
        fixed_pos = [get(f"sw_fixed_fc{fc:g}_p1", lambda s: s["tracking_error"]["base_twist_max"]) for fc in C]
        veh_pos = [get(f"sw_veh_fc{fc:g}_p1", lambda s: s["tracking_error"]["base_twist_max"]) for fc in C]
        m1_tw = get("sw_fixed_ref_m1", lambda s: s["tracking_error"]["base_twist_max"])
        m3_tw = get("sw_veh_ref_m3", lambda s: s["tracking_error"]["base_twist_max"])
        axes[1].loglog(C, fixed_pos, "s--", color="tab:blue", label="fixed base: P1")
        axes[1].loglog(C, veh_pos, "s--", color="tab:red", label="vehicle: P1")
        axes[1].axhline(m1_tw, color="tab:blue", lw=1.0, label="fixed base: M1")
        axes[1].axhline(m3_tw, color="tab:red", lw=1.0, label="vehicle: M3")
        axes[1].set_title("base twist error before contact, max |V_b − V_b,ref|")
        axes[1].set_ylabel("6-norm (m/s and rad/s)")
        m3g = get("sw_veh_ref_m3", lambda s: s["contact"]["momentum_gain"]["linear"])
        m3d = get("sw_veh_ref_m3", lambda s: s["contact"]["duration_s"])
        rg = [get(f"sw_veh_fc{fc:g}_p1", lambda s: s["contact"]["momentum_gain"]["linear"]) / m3g for fc in C]
        rdd = [get(f"sw_veh_fc{fc:g}_p1", lambda s: s["contact"]["duration_s"]) / m3d for fc in C]
        axes[2].semilogx(C, rg, "s--", color="tab:red", label="momentum gained, P1 / M3")
        axes[2].semilogx(C, rdd, "o:", color="k", label="contact duration, P1 / M3")
        axes[2].axhline(2.0, color="0.5", ls="--", lw=0.8, label="paper: ≈ 2")
        axes[2].set_title("vehicle scenario 1: P1 / M3 contact ratios")
        axes[2].set_ylabel("ratio")
        axes[2].set_ylim(0, 2.5)
        for a in axes:
            a.set_xlabel("P1 low-pass cut-off (Hz)")
            a.set_xticks(C)
            a.xaxis.set_major_formatter(matplotlib.ticker.FormatStrFormatter("%g"))
            a.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
            a.legend(loc="best", fontsize=8)
        fig.suptitle("HLS fidelity against P1's filter cut-off (hls.p1_cutoff_hz)", fontsize=12)
        ffc = self.fig(fig, "sweep_p1_cutoff.png", "HLS fidelity against P1's low-pass cut-off, with M1/M3 for comparison.")

        def one(t, fns):
            r = res[t]
            if not r.ok:
                return f"stopped at {r.error.split('t = ')[1].split(' s')[0]} s" if r.stopped else "failed"
            return " / ".join(fmt(get(t, f)) for f in fns)

        def row(lbl, tags, fns):
            return f"| {lbl} | " + " | ".join(one(t, fns) for t in tags) + " |"

        head = "| run | " + " | ".join(f"{d} ms" for d in D) + " |\n|---|" + "---|" * len(D)
        head_sp = "| run | " + " | ".join(f"{d} ms" for d in SP) + " |\n|---|" + "---|" * len(SP)
        fns = (pos, qerr, gain_err)
        tab_d = "\n".join(
            [
                head,
                row("fixed base M1, loop delay", [f"sw_fixed_cmd{d}_m1" for d in D], fns),
                row("fixed base P1, loop delay", [f"sw_fixed_cmd{d}_p1" for d in D], fns),
                row("vehicle M3, loop delay", [f"sw_veh_cmd{d}_m3" for d in D], fns),
                row("vehicle P1, loop delay", [f"sw_veh_cmd{d}_p1" for d in D], fns),
            ]
        )
        tab_sp = "\n".join(
            [
                head_sp,
                row("vehicle M3, set-point delay", [f"sw_veh_sp{d}_m3" for d in SP], fns),
                row("vehicle P1, set-point delay", [f"sw_veh_sp{d}_p1" for d in SP], fns),
            ]
        )
        head_c = "| run | " + " | ".join(f"{fc:g} Hz" for fc in C) + " |\n|---|" + "---|" * len(C)
        tab_c = "\n".join(
            [
                head_c,
                row("fixed base P1: drift (N s) / twist error", [f"sw_fixed_fc{fc:g}_p1" for fc in C], (drift, lambda s: s["tracking_error"]["base_twist_max"])),
                row("vehicle P1: drift (N s) / twist error", [f"sw_veh_fc{fc:g}_p1" for fc in C], (drift, lambda s: s["tracking_error"]["base_twist_max"])),
                "| vehicle P1 / M3: momentum gained / contact duration | " + " | ".join(f"{fmt(a)} / {fmt(b)}" for a, b in zip(rg, rdd)) + " |",
            ]
        )
        failed = [r.run.tag for r in res.values() if r.run.tag.startswith("sw_") and not r.ok]
        fail_txt = ""
        if failed:
            fail_txt = f"\n\n{len(failed)} sweep runs stopped before their end (marked × and + in the figure; listed at the end)."
        self.section(
            f"""
## 5. Sweeps: fidelity against the facility's delay and P1's filter (the paper's future work)

Scenario 1 on the fixed base ({self.d_sweep_fixed:g} s) and on the admittance vehicle
({self.d_sweep_vehicle:g} s). The loop delay d (control periods of 1 ms) is set as
`sensors.measurement_delay = min(d, 1)` and `sensors.command_delay = d − min(d, 1)` (d = 1 is the
default: one period of measurement delay); the command delay holds back every facility command
(arm torques and vehicle set-points). On the vehicle, the set-point delay
`facility.vehicle.delay_cycles` (4 ms interface cycles; 8 ms by default, in every other run) is
swept separately. Cells: whole-run max base position error (m) / max joint error (rad) / signed
relative error of the momentum gained in contact against the reference; "stopped" when the safety
supervisor ended the run. Δ𝒥 is the momentum gained after the first contact,
|𝒥(end) − 𝒥(first contact)| (signed relative error: above 0, the HLS gains more than the reference).

{osc_txt}

{fdl}

{tab_d}

{tab_sp}

{ffc}

P1 cut-off sweep (M1 and M3 do not use the filter: their 𝒥 drift before contact is exactly 0 and
their twist errors are {fmt(m1_tw)} (fixed base) and {fmt(m3_tw)} (vehicle)):

{tab_c}

P1's drift flattens at high cut-offs (smallest {fmt(np.nanmin(fixed_p1))} N s on the fixed base, about
{fmt(np.nanmin(veh_p1))} N s on the vehicle at every cut-off): besides the filter lag, P1's 𝒥 carries the
measured joint-velocity noise instantly through M_bq q̇̃, which the max |𝒥 − 𝒥(0)| metric
picks up; M1's and M3's 𝒥 is their integrated state and carries none.{fail_txt}
"""
        )
        ok_m1 = [d for d in D if res[f"sw_fixed_cmd{d}_m1"].ok]
        bad_m1 = [d for d in D if not res[f"sw_fixed_cmd{d}_m1"].ok]
        bad_p1 = [d for d in D if not res[f"sw_fixed_cmd{d}_p1"].ok]
        dm1 = {d: get(f"sw_fixed_cmd{d}_m1", pos) for d in ok_m1}
        dm3 = [get(f"sw_veh_sp{d}_m3", gain_err) for d in SP]
        dm3c = [get(f"sw_veh_cmd{d}_m3", gain_err) for d in D]
        stop = f"; from {min(bad_m1)} ms (M1) and {min(bad_p1) if bad_p1 else 'none'} ms (P1) the supervisor stops the fixed-base runs within {max(float(res[f'sw_fixed_cmd{d}_m1'].error.split('t = ')[1].split(' s')[0]) for d in bad_m1):.2f} s (joint velocity beyond its limit)" if bad_m1 else ""
        self.claim(
            "Future work: delays in the force loop degrade HLS fidelity",
            "stated, not measured",
            f"fixed base M1 position error {fmt(dm1[ok_m1[0]])} m at {ok_m1[0]} ms, {fmt(dm1[ok_m1[-1]])} m at {ok_m1[-1]} ms loop delay{stop}; vehicle M3 signed contact-momentum error {fmt(dm3c[0])} → {fmt(dm3c[-1])} ({D[0]} → {D[-1]} ms loop delay), {fmt(dm3[0])} → {fmt(dm3[-1])} ({SP[0]} → {SP[-1]} ms set-point delay)",
            "reproduced" if (bad_m1 or dm1[ok_m1[-1]] > 2 * dm1[ok_m1[0]]) else "partly",
            "the fixed-base facility closes the OBSW's joint loop through the real arm, and its fastest mode (the oscillation reported in Sec. 5) loses its margin with one more period of delay; on the admittance vehicle the delays only shift the momentum exchanged in the contact by about a per cent",
        )
        fp = [x for x in fixed_p1 if not math.isnan(x)]
        self.claim(
            "P1's non-physical momentum comes from differentiating and filtering q̇ (10 Hz)",
            "filter dynamics inject momentum",
            f"P1 drift before contact on the fixed base from {fmt(fixed_p1[0])} N s at {C[0]:g} Hz to {fmt(fixed_p1[-1])} N s at {C[-1]:g} Hz",
            "reproduced" if len(fp) > 1 and fp[0] > fp[-1] else "partly",
            "a lower cut-off lags q̈̃ more and injects more momentum; M1/M3 are independent of it",
        )

    # ---------------------------------------------------------------- report
    def report(self, runtime: float, n_runs: int, n_failed: int, res: dict[str, Result]) -> str:
        stopped = [r for r in res.values() if not r.ok]
        stopped_txt = "\n".join(f"- `{r.run.tag}` ({r.run.method.upper()}): {r.error}" for r in stopped) or "- none"
        claims = "\n".join(f"| {cell(c)} | {cell(p)} | {cell(m)} | **{s}** | {cell(w)} |" for c, p, m, s, w in self.claims)
        mode = "quick (shortened runs and sweeps)" if self.quick else "full"
        return f"""# Validation of orbhls against the paper's experiments

Evidence for Mishra et al., "Inertia-decoupled equations for hardware-in-the-loop simulation of
an orbital robot with external forces" (Sec. VI), reproduced on the simulated facility of the
`orbhls` CLI. Regenerate everything (figures, numbers and this file) with

```
python3 scripts/make_validation.py                         # full, writes docs/
python3 scripts/make_validation.py --quick --out /tmp/v    # shortened runs and sweeps, for CI
```

This file was generated in {mode} mode: {n_runs} CLI runs ({n_failed} stopped with an error), {runtime:.0f} s.
Every number below is printed by the command; every figure is drawn from the MCAP logs and the
summary JSON of these runs. Conventions: twists [v; ω] and wrenches [f; n] linear first; 𝒥 is the
momentum map in the inertial frame, e1–e3 its linear and e4–e6 its angular components; J_bᵀF_e
is the F/T wrench moved to {{B}}.

## Claims of the paper against what orbhls measured

| claim | paper | orbhls measured | status | why |
|---|---|---|---|---|
{claims}

{chr(10).join(s + chr(10) for s in self.sections)}
## Runs that did not reach their end

The safety supervisor of `orbhls run` (exit code 3) stops a run at the first latched fault, e.g. a
measured joint velocity beyond the URDF's limit; such runs count as failed above (their numbers
are not used) unless a section says otherwise.

{stopped_txt}

## How the runs were made

- Binary: `cargo build --release -p orbhls-sim --bin orbhls`; each run is
  `orbhls run COPY.toml --method M --summary S.json [--out L.mcap]` on a copy of a shipped
  scenario with the stated keys changed (durations, `sensors.*`, `facility.errors.*`,
  `facility.friction.*`, `facility.arm_urdf`, `facility.vehicle_body.*`, `hls.*`, `dt`).
- "Ideal sensors": `sensors.encoder_noise = encoder_resolution = ft_*_noise = ft_*_bias =
  ft_*_threshold = 0`, `velocity_cutoff_hz = vehicle_twist_cutoff_hz = 1e6`,
  `measurement_delay = 0`.
  "Exact facility": `facility.errors.* = 0` and zero friction.
- Time series come from the MCAP channels `/orbital_state`, `/reference_state`, `/plant_state`,
  `/obsw_command`, `/measurement` and `/contact`; J_bᵀF_e is `/measurement.f_e` moved to {{B}}
  with the forward kinematics of the orbital robot's URDF at `/measurement.q`.
- Numbers come from the summary JSON (`momentum_drift_free`, `tracking_error`,
  `tracking_error_total`, `contact`, `facility_momentum_drift_free`, `reference`).
"""


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="shortened runs and sweeps (CI)")
    ap.add_argument("--out", default=str(ROOT / "docs"), help="output folder (default: docs)")
    ap.add_argument("--jobs", type=int, default=2, help="parallel CLI runs (default 2)")
    args = ap.parse_args()
    start = time.perf_counter()
    exe = build_binary()
    out = Path(args.out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    work = Path(tempfile.mkdtemp(prefix="orbhls-validation-"))
    try:
        v = Validation(args, exe, work, out)
        runs = v.runs()
        log(f"running {len(runs)} scenarios with {args.jobs} parallel jobs ...")
        t0 = time.perf_counter()
        res = v.runner.all(runs)
        log(f"runs finished in {time.perf_counter() - t0:.0f} s; analysing and drawing ...")
        for step in (v.scenario1_lwr4, v.scenario1_vehicle, v.scenario2, v.theorems, v.sweeps):
            t0 = time.perf_counter()
            step(res)
            log(f"  {step.__name__}: {time.perf_counter() - t0:.1f} s")
        runtime = time.perf_counter() - start
        text = v.report(runtime, len(runs), sum(not r.ok for r in res.values()), res)
        (out / "validation.md").write_text(text)
        print(text)
        log(f"wrote {out / 'validation.md'} and {len(v.figures)} figures in {out / 'validation'} ({runtime:.0f} s)")
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
