"""The theorems as figures: Theorem 1 (M1 on fixed-base OGFMs with different arms) and
Theorem 2 (the paper's vehicle map against the general map, M2 on the impedance vehicle)."""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

from .analysis import norm3, position, rotation_angle
from .context import Context
from .plotting import plt, ticker
from .report import Section, cell, fmt
from .runs import Result, Run, Settings, exact_facility, ideal_sensors, merged

T1 = "scenario1_lwr4"
T2 = "scenario1_impedance"
T1_SERIES = frozenset({"q", "ref_q", "base_pose", "ref_base_pose"})
T2_SERIES = frozenset({"base_pose", "ref_base_pose", "locked_velocity", "ref_locked_velocity"})
# Link factors of the known, different OGFM arm (as crates/core/tests/theorems.rs).
FACTORS = (1.4, 0.6, 1.25, 0.75, 1.35, 0.65, 1.2, 0.8)


def perturbed_urdf(src: Path, dst: Path) -> None:
    """The arm of ``src`` with each moving link's mass, centre of mass and inertia changed by
    up to ±40 % (factors f = 1.4, 0.6, 1.25, ...: mass × f, com × (f, 2 − f, f), inertia ×
    (2 − f)), written to ``dst``.

    Theorem 1's "known" arm must be both the HLS's model of the facility and the true facility
    arm: ``facility.errors`` changes only the true arm (unknown to the HLS), so the arm is
    given as a model file through ``facility.arm_urdf``."""
    tree = ET.parse(src)
    moving = {
        j.find("child").get("link")
        for j in tree.getroot().iter("joint")
        if j.get("type") != "fixed"
    }
    k = 0
    for link in tree.getroot().iter("link"):
        inertial = link.find("inertial")
        if inertial is None or link.get("name") not in moving:
            continue
        k += 1
        f = FACTORS[k % len(FACTORS)]
        m = inertial.find("mass")
        m.set("value", repr(float(m.get("value")) * f))
        o = inertial.find("origin")
        xyz = [float(x) for x in o.get("xyz").split()]
        o.set("xyz", " ".join(repr(c * s) for c, s in zip(xyz, (f, 2 - f, f), strict=True)))
        ine = inertial.find("inertia")
        for a in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz"):
            ine.set(a, repr(float(ine.get(a)) * (2 - f)))
    tree.write(dst)


def t2_tag(vmap: str, dt: float) -> str:
    return f"t2_{vmap}_dt{dt * 1e3:g}ms"


def runs(st: Settings) -> list[Run]:
    n = st.nq(T1)
    arm = st.work / "lwr4_ogfm_pm40.urdf"
    perturbed_urdf(st.model_path(T1, "arm_urdf"), arm)
    dt1 = {"duration": st.d_t1}
    clean = merged(exact_facility(n), ideal_sensors())
    out = [
        Run("t1_same", T1, "m1", merged(clean, dt1), T1_SERIES),
        Run(
            "t1_known40",
            T1,
            "m1",
            merged(clean, {"duration": st.d_t1, "facility": {"arm_urdf": str(arm)}}),
            T1_SERIES,
        ),
        Run("t1_default", T1, "m1", dict(dt1), T1_SERIES),
    ]
    for e in st.unknown_errors:
        errors = {"mass": e, "com": e, "inertia": e, "gravity": 0.003}
        out.append(
            Run(
                f"t1_unknown{e:g}",
                T1,
                "m1",
                {"duration": st.d_t1, "facility": {"errors": errors}},
                T1_SERIES,
            )
        )
    # Theorem 2: the paper's vehicle map against the general one on the impedance vehicle.
    exact = merged(ideal_sensors(), exact_facility(n))
    for dt in st.t2_dts:
        for vmap in ("paper", "general"):
            ov = merged(exact, {"duration": st.d_t2, "dt": dt, "hls": {"vehicle_map": vmap}})
            out.append(
                Run(t2_tag(vmap, dt), T2, "m2", ov, T2_SERIES if dt == 1e-3 else frozenset())
            )
    body105 = {"mass": 105.0, "com": [0.0, 0.0, -0.6], "inertia": [47.5, 34.9, 46.2]}
    for vmap in ("paper", "general"):
        ov = merged(
            exact,
            {
                "duration": st.d_t2,
                "hls": {"vehicle_map": vmap},
                "facility": {"vehicle_body": body105},
            },
        )
        out.append(
            Run(f"t2_{vmap}_body105", T2, "m2", ov, T2_SERIES if vmap == "paper" else frozenset())
        )
    # M2 with the default facility errors, friction and sensors (the paper's stated limit).
    default_fac = {
        "facility": {
            "errors": {"mass": 0.02, "com": 0.02, "inertia": 0.05, "gravity": 0.003},
            "friction": {
                "viscous": [0.02, 0.02, 0.01, 0.01, 0.002, 0.001, 1e-4][:n],
                "coulomb": [0.05, 0.05, 0.02, 0.02, 0.005, 0.002, 2e-4][:n],
            },
        }
    }
    out.append(Run("t2_general_errors", T2, "m2", merged(default_fac, {"duration": st.d_t2})))
    out.append(Run("t2_general_nominal", T2, "m2", {"duration": st.d_t2}))
    return out


def analyse(ctx: Context, res: dict[str, Result]) -> Section:
    st = ctx.settings
    ft1, rows, t1 = theorem1(ctx, res)
    ft2, t2rows, t2 = theorem2(ctx, res)
    nl = "\n"
    text = f"""
## 4. The theorems as figures

### Theorem 1: an OGFM with different arm parameters follows the orbital robot

`scenario1_lwr4` under M1 for {st.d_t1:g} s. "Known" means the HLS's model of the facility arm
(`facility.arm_urdf`) is an LWR-4 whose link masses, centres of mass and inertias differ from the
orbital arm's by up to ±40 % (the same factors as `crates/core/tests/theorems.rs`), and the facility is that
arm exactly; "unknown" errors are `facility.errors` (the true arm differs from the HLS's model).
Ideal sensors: no noise, bias, quantization, F/T contact threshold or measurement delay; joint
velocities by differencing.

{ft1}

| case | max joint error (rad) | max position error (m) | max rotation error (rad) | note |
|---|---|---|---|---|
{nl.join(rows)}

### Theorem 2: the paper's vehicle map against the general map

The impedance vehicle (M2, `scenario1_impedance`, {st.d_t2:g} s; the scenario key
`hls.vehicle_map = "paper" | "general"` selects the map): the LWR-4 on a 20 kg vehicle body (inertias 0.4, 0.5,
0.3 kg m²) simulates the 105 kg spacecraft; exact facility and ideal sensors unless stated. The
paper's map keeps μ but the pose follows μ − Ā_l q̇ ≠ μ − Â_l q̇; with the vehicle body equal to
the spacecraft (Ā_l = Â_l) the gap closes.

{ft2}

Whole-run errors against the reference (`tracking_error_total`):

| case | position (m) | rotation (rad) | twist (6-norm) | joints (rad) |
|---|---|---|---|---|
{nl.join(t2rows)}

The general map's error halves with the control period (it is the discretization of a
zero-order-hold command on an open-loop vehicle); the paper map's rotation error does not
change with the period: it is the structural gap.
"""
    measured = {}
    if "t1_known40" in t1 and "t1_same" in t1:
        measured["theorem1"] = dict(
            known=t1["t1_known40"],
            same=t1["t1_same"],
            unknown={e: t1.get(f"t1_unknown{e:g}") for e in st.unknown_errors},
        )
    gp, gg, g105 = (
        t2.get(t2_tag("paper", 1e-3) + "_sum"),
        t2.get(t2_tag("general", 1e-3) + "_sum"),
        t2.get("t2_paper_body105_sum"),
    )
    if gp and gg and g105:
        measured["theorem2"] = dict(
            paper=gp,
            general=gg,
            body105=g105,
            mu_paper=t2.get(t2_tag("paper", 1e-3), math.nan),
            dts=list(st.t2_dts),
            paper_by_dt=[t2.get(t2_tag("paper", dt) + "_sum") for dt in st.t2_dts],
        )
    ge, gn = t2.get("t2_general_errors_sum"), t2.get("t2_general_nominal_sum")
    if ge and gn:
        r = res["t2_general_errors"]
        measured["m2_limit"] = dict(
            errors=ge,
            nominal=gn,
            fault=r.summary["faults"][0] if r.stopped else None,
            duration=st.d_t2,
        )
    return Section(text, measured)


def theorem1(ctx: Context, res: dict[str, Result]):
    st = ctx.settings
    cases = [
        ("t1_same", "identical arm, exact facility, ideal sensors", "tab:blue", "-"),
        ("t1_known40", "OGFM arm ±40 % (known), exact, ideal sensors", "tab:green", "--"),
        (
            "t1_default",
            "identical arm, default errors (2–5 %), friction, sensors",
            "tab:orange",
            "-",
        ),
    ] + [
        (
            f"t1_unknown{e:g}",
            f"identical arm model, {e:.0%} unknown errors, friction, sensors",
            c,
            "-.",
        )
        for e, c in zip(st.unknown_errors, ("tab:red", "tab:purple", "tab:brown"), strict=False)
    ]
    fig, axes = plt.subplots(1, 3, figsize=(15, 5.4))
    rows = []
    t1 = {}
    for tag, label, c, ls in cases:
        r = res[tag]
        if not r.series:
            rows.append(f"| {cell(label)} | run failed: {cell(r.error)} | | |")
            continue
        s = r.series
        t = s["t"]
        if r.stopped:
            label = f"{label} (stopped at {t[-1]:.2f} s)"
        eq = np.max(np.abs(s["q"] - s["ref_q"]), axis=1)
        ep = norm3(position(s["base_pose"]) - position(s["ref_base_pose"]))
        er = rotation_angle(s["base_pose"], s["ref_base_pose"])
        axes[0].semilogy(t, np.maximum(eq, 1e-12), ls, color=c, label=label)
        axes[1].semilogy(t, np.maximum(ep, 1e-12), ls, color=c, label=label)
        axes[2].semilogy(t, np.maximum(er, 1e-12), ls, color=c, label=label)
        if r.stopped:
            for a, y in zip(axes, (eq, ep, er), strict=True):
                a.plot([t[-1]], [max(y[-1], 1e-12)], "x", color=c, ms=10, mew=2)
        else:
            t1[tag] = (eq.max(), ep.max(), er.max())
        rows.append(
            f"| {cell(label)} | {fmt(eq.max())} | {fmt(ep.max())} | {fmt(er.max())} |"
            + (f" {cell(r.error)} |" if r.stopped else " |")
        )
    for a, yl, ttl in zip(
        axes,
        ("max_i |q_i − q_i,ref| (rad)", "|p_b − p_b,ref| (m)", "rotation error of g_b (rad)"),
        ("joint positions", "spacecraft position", "spacecraft orientation"),
        strict=True,
    ):
        a.set_xlabel("time (s)")
        a.set_ylabel(yl)
        a.set_title(ttl)
        a.set_ylim(1e-10, 1)
    h, lab = axes[0].get_legend_handles_labels()
    fig.legend(h, lab, loc="outside lower center", ncol=3, fontsize=8.5)
    fig.suptitle(
        "Theorem 1: M1 on fixed-base OGFMs with different arms, trajectory error against the reference orbital robot",
        fontsize=12,
    )
    ft1 = ctx.figures.save(
        fig,
        "theorem1_ogfm_arms.png",
        "Theorem 1: M1's trajectory error against the reference with the same arm, a known ±40 % different arm, and unknown model errors.",
    )
    return ft1, rows, t1


def theorem2(ctx: Context, res: dict[str, Result]):
    st = ctx.settings
    fig, axes = plt.subplots(1, 4, figsize=(19, 4.8))
    t2rows = []
    t2 = {}
    for tag, label, c, ls in (
        (t2_tag("paper", 1e-3), "paper map (Theorem 2), 20 kg vehicle", "tab:red", "-"),
        (t2_tag("general", 1e-3), "general map, 20 kg vehicle", "tab:blue", "-"),
        ("t2_paper_body105", "paper map, vehicle = spacecraft body (105 kg)", "tab:green", "--"),
    ):
        r = res[tag]
        if not r.ok:
            continue
        s = r.series
        t = s["t"]
        ep = norm3(position(s["base_pose"]) - position(s["ref_base_pose"]))
        er = rotation_angle(s["base_pose"], s["ref_base_pose"])
        em = np.linalg.norm(s["locked_velocity"] - s["ref_locked_velocity"], axis=1)
        axes[0].semilogy(t, np.maximum(ep, 1e-12), ls, color=c, label=label)
        axes[1].semilogy(t, np.maximum(er, 1e-12), ls, color=c, label=label)
        axes[2].semilogy(t, np.maximum(em, 1e-12), ls, color=c, label=label)
        t2[tag] = em.max()
    for a, yl, ttl in zip(
        axes,
        ("|p_b − p_b,ref| (m)", "rotation error (rad)", "|μ − μ_ref| (6-norm, m/s and rad/s)"),
        ("spacecraft position", "spacecraft orientation", "locked velocity μ"),
        strict=False,  # the fourth axes: the convergence plot below
    ):
        a.set_xlabel("time (s)")
        a.set_ylabel(yl)
        a.set_title(ttl)
        a.set_ylim(1e-8, 1)
    for vmap, c in (("paper", "tab:red"), ("general", "tab:blue")):
        xs = [dt * 1e3 for dt in st.t2_dts]
        ys = [
            res[t2_tag(vmap, dt)].summary["tracking_error_total"]["base_rotation_max"]
            if res[t2_tag(vmap, dt)].ok
            else math.nan
            for dt in st.t2_dts
        ]
        axes[3].loglog(xs, ys, "o-", color=c, label=f"{vmap} map, 20 kg vehicle")
    axes[3].set_xticks([dt * 1e3 for dt in st.t2_dts])
    axes[3].xaxis.set_major_formatter(ticker.FormatStrFormatter("%g"))
    axes[3].xaxis.set_minor_formatter(ticker.NullFormatter())
    axes[3].set_xlabel("control period dt (ms)")
    axes[3].set_ylabel("max rotation error over the run (rad)")
    axes[3].set_title("convergence with the control period")
    axes[3].legend(loc="center right", fontsize=8)
    axes[0].legend(loc="lower right", fontsize=8)
    fig.suptitle(
        "Theorem 2 on the impedance vehicle (M2, exact facility, ideal sensors; time series at dt = 1 ms): the paper's map against the general map",
        fontsize=12,
    )
    ft2 = ctx.figures.save(
        fig,
        "theorem2_gap.png",
        "Theorem 2 gap: pose and locked-velocity error against the reference for the paper's vehicle map and the general map.",
    )
    cases = [
        (t2_tag(m, dt), f"{m} map, 20 kg vehicle, dt = {dt * 1e3:g} ms")
        for dt in st.t2_dts
        for m in ("paper", "general")
    ] + [
        ("t2_paper_body105", "paper map, vehicle body = spacecraft (105 kg), dt = 1 ms"),
        ("t2_general_body105", "general map, vehicle body = spacecraft (105 kg), dt = 1 ms"),
        (
            "t2_general_nominal",
            "general map, 20 kg, shipped scenario (exact facility, default sensors)",
        ),
        ("t2_general_errors", "general map, 20 kg, default facility errors, friction and sensors"),
    ]
    for tag, label in cases:
        r = res[tag]
        if r.summary is None:
            t2rows.append(f"| {label} | run failed: {cell(r.error)} | | | |")
            continue
        if r.stopped:
            label = f"{label} — {r.error.split(':')[0]}"
        tr = r.summary["tracking_error_total"]
        t2rows.append(
            f"| {label} | {fmt(tr['base_position_max'])} | {fmt(tr['base_rotation_max'])} | {fmt(tr['base_twist_max'])} | {fmt(tr['q_max'])} |"
        )
        t2[tag + "_sum"] = tr
    return ft2, t2rows, t2
