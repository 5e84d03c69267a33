"""Scenario 1 on the fixed-base LWR-4 (paper Sec. VI-A): the momentum map and the contacts of
P1 and M1 (Fig. 8), an impact-like push, the spacecraft twist (Fig. 9), and P0's drift from
the residual torques."""

from __future__ import annotations

import math

import numpy as np

from .analysis import contact_windows, norm3, position, push_metrics, smooth
from .context import Context
from .plotting import COLORS, log_drift, plot6, plt, same_ylim, shade
from .report import Section, fmt
from .runs import Result, Run, Settings, exact_facility, merged

SCENARIO = "scenario1_lwr4"
MAIN = frozenset(
    {
        "momentum",
        "base_twist",
        "base_pose",
        "q",
        "f_e_measured",
        "contact",
        "tau_hat",
        "plant_qd",
        "ref_momentum",
        "ref_base_twist",
        "ref_base_pose",
    }
)
P0_SERIES = frozenset({"momentum", "base_pose", "ref_base_pose", "tau_hat"})
IMPACT_SERIES = frozenset({"momentum", "ref_momentum"})


def main_run(st: Settings, method: str, keep: frozenset[str] = MAIN) -> Run:
    """The scenario with the duration of this section."""
    return Run(f"s1_{method}", SCENARIO, method, {"duration": st.d_s1}, keep)


def runs(st: Settings) -> list[Run]:
    n = st.nq(SCENARIO)
    d1 = {"duration": st.d_s1}
    p = st.scenario(SCENARIO)["push"][0]
    k = p["duration"] / 0.03
    impact = {
        "duration": p["start"] + 1.5,
        "push": [
            {
                "start": p["start"],
                "duration": 0.03,
                "force": [0.0, 0.0, p["force"][2] * k],
                "torque": [0.0, 0.0, 0.0],
            }
        ],
    }
    no_gravity_error = {"facility": {"errors": {"gravity": 0.0}}}
    return [
        main_run(st, "p1"),
        main_run(st, "m1"),
        *(Run(f"s1_imp_{m}", SCENARIO, m, impact, IMPACT_SERIES) for m in ("p1", "m1")),
        Run("s1_p0_default", SCENARIO, "p0", d1, P0_SERIES),
        Run("s1_p0_nograv", SCENARIO, "p0", merged(no_gravity_error, d1), P0_SERIES),
        Run("s1_p0_exact", SCENARIO, "p0", merged(exact_facility(n), d1), P0_SERIES),
        Run("s1_m1_exact", SCENARIO, "m1", merged(exact_facility(n), d1), P0_SERIES),
    ]


def analyse(ctx: Context, res: dict[str, Result]) -> Section:
    st = ctx.settings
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
        t = s["t"]
        wb = ctx.wrench_at_base(r)
        win = contact_windows(t, s["contact"])
        data[r.method] = dict(
            t=t,
            J=s["momentum"],
            Jr=s["ref_momentum"],
            v=s["base_twist"],
            vr=s["ref_base_twist"],
            wb=wb,
            win=win,
        )
        name = r.method.upper()
        ax = axes[0, col]
        plot6(ax, t, s["momentum"], 0, label_prefix=f"{name} ")
        plot6(ax, t, s["ref_momentum"], 0, style="--", lw=0.9, label_prefix="reference ", alpha=0.8)
        ax.set_title(f"{name}: momentum map 𝒥, linear part")
        ax.set_ylabel("𝒥 linear (N s)")
        ax = axes[1, col]
        plot6(ax, t, s["momentum"], 1, label_prefix=f"{name} ")
        plot6(ax, t, s["ref_momentum"], 1, style="--", lw=0.9, label_prefix="reference ", alpha=0.8)
        ax.set_title(f"{name}: momentum map 𝒥, angular part")
        ax.set_ylabel("𝒥 angular (N m s)")
        ax = axes[2, col]
        pre = t < t_c
        J = s["momentum"]
        dl = norm3(J[:, :3] - J[0, :3])
        da = norm3(J[:, 3:] - J[0, 3:])
        ax.axvspan(*t_move, color="tab:blue", alpha=0.08, label="arm motion")
        log_drift(
            ax,
            t[pre],
            [
                ("|𝒥_lin(t) − 𝒥_lin(0)| (N s)", dl[pre], "k", "-"),
                ("|𝒥_ang(t) − 𝒥_ang(0)| (N m s)", da[pre], "tab:red", "-"),
            ],
        )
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
    same_ylim(axes, (0, 1, 3, 4))
    fig.suptitle(
        "Scenario 1 on the fixed-base LWR-4 (paper Fig. 8): P1 (left) and M1 (right)", fontsize=13
    )
    f8 = ctx.figures.save(
        fig,
        "s1_lwr4_momentum_contact.png",
        "Scenario 1, fixed-base LWR-4: momentum map 𝒥(t) (reference dashed), its drift before contact, and the contact wrench at {B} (grey: contact).",
    )

    rows, spike, fimp = impact(ctx, res, data, cfg)
    f9, vb_rows, ratio = base_twist(ctx, data, t_c)
    fp0, p0rows, p0, t_rest = p0_drift(ctx, res, t_move, t_c)

    sp1, sm1 = p1.summary, m1.summary
    err = cfg["facility"]["errors"]
    nl = "\n"
    text = f"""
## 1. Scenario 1 on the fixed-base LWR-4 (paper Sec. VI-A, Figs. 8 and 9)

`assets/scenarios/scenario1_lwr4.toml`, {st.d_s1:g} s: the 105 kg spacecraft, a free-floating
joint-space PD moving the arm from {t_move[0]:g} s to {t_move[1]:g} s, half-sine pushes at the
flange from {t_c:g} s (the paper's manual contacts), the scenario's facility errors (masses
{err["mass"]:.0%}, centres of mass {err["com"]:.0%}, inertias {err["inertia"]:.0%}, gravity {err["gravity"]:.1%}), joint friction and
default sensors. 𝒥(0) = 0.

{f8}

Momentum drift before the first contact (`momentum_drift_free`, max |𝒥(t) − 𝒥(0)|): P1
{fmt(sp1["momentum_drift_free"]["linear"])} N s / {fmt(sp1["momentum_drift_free"]["angular"])} N m s,
M1 {fmt(sm1["momentum_drift_free"]["linear"])} N s / {fmt(sm1["momentum_drift_free"]["angular"])} N m s.
Momentum gained in the pushes (|𝒥(end) − 𝒥(first contact)|, linear): P1
{fmt(sp1["contact"]["momentum_gain"]["linear"])} N s, M1 {fmt(sm1["contact"]["momentum_gain"]["linear"])} N s,
reference {fmt(sm1["reference"]["contact"]["momentum_gain"]["linear"])} N s.

Contacts. For each push: the largest deviation of the momentum increment from the reference's,
max |(𝒥_lin(t) − 𝒥_lin(t_0)) − (𝒥_lin,ref(t) − 𝒥_lin,ref(t_0))| from the push start t_0 to 0.3 s
after its end, in N s and relative to the reference's increment ("spike"), and the final
increment relative to the reference's. The impact stands for the paper's manual, impact-like
contacts: a single 30 ms half-sine push along the tool axis (through the wrist joints) with the
impulse of the first shipped push's axial component (a lateral impact of that size swings the
LWR-4's wrist beyond its velocity limits and the safety supervisor stops the run).

| method | push | max deviation (N s) | spike (relative) | increment ratio |
|---|---|---|---|---|
{nl.join(rows)}

{fimp}

{f9}

P1 against M1 (the paper's comparison; same facility, same noise): the ratio of the peaks of
|V_b,i| before the first contact, and the least-squares slope k of V_b,i(P1) on V_b,i(M1)
(k < 1: P1 underestimates), both on 50 ms moving averages. The last two columns are the RMS errors against the reference
orbital robot relative to its RMS (M1's error is the facility's: model errors, friction, sensors).

| basis | M1 peak | peak P1 / M1 | slope k | P1 RMS error | M1 RMS error |
|---|---|---|---|---|---|
{nl.join(vb_rows)}

{fp0}

P0 (the full Hamel equations driven by the OBSW's τ̂). "τ̂ at rest" is the largest |mean τ̂_i| over
{t_rest[0]:g}–{t_rest[1]:g} s (arm at rest, before the push); the drift rate is |Δ𝒥_lin| / Δt over the same window.

| run | τ̂ at rest (N m) | momentum drift before contact (N s / N m s) | drift rate at rest (N) | base position error before contact (m) | base rotation error (rad) |
|---|---|---|---|---|---|
{nl.join(p0rows)}
"""

    def worst(label, m):
        return max((x[0] for x in spike.get(label, {}).get(m, [])), default=math.nan)

    measured = {
        "m1_momentum": dict(drift=sm1["momentum_drift_free"]),
        "p1_momentum": dict(drift=sp1["momentum_drift_free"], m1=sm1["momentum_drift_free"]),
        "p1_twist": dict(slopes=[ratio[i][1] for i in range(6)]),
        "contact_spikes": dict(
            shipped={m: worst("shipped pushes", m) for m in ("p1", "m1")},
            impact={m: worst("impact", m) for m in ("p1", "m1")},
            shipped_durations=[p["duration"] for p in cfg["push"]],
            impact_duration=res["s1_imp_m1"].config["push"][0]["duration"],
        ),
    }
    if all(k in p0 for k in ("s1_p0_default", "s1_p0_nograv", "s1_p0_exact")):
        measured["p0_drift"] = dict(
            default=p0["s1_p0_default"],
            no_gravity_error=p0["s1_p0_nograv"],
            exact=p0["s1_p0_exact"],
            m1_position=sm1["tracking_error"]["base_position_max"],
        )
    return Section(text, measured)


def impact(ctx: Context, res: dict[str, Result], data: dict, cfg: dict):
    """The momentum increment of each push against the reference's, for the shipped half-sine
    pushes and an impact-like push of the same impulse; the impact figure."""
    imp = {m: res[f"s1_imp_{m}"] for m in ("p1", "m1")}
    rows, spike = [], {}
    for label, src, pushes in (
        ("shipped pushes", {m: data[m] for m in ("p1", "m1")}, cfg["push"]),
        (
            "impact",
            {
                m: dict(
                    t=imp[m].series["t"],
                    J=imp[m].series["momentum"],
                    Jr=imp[m].series["ref_momentum"],
                )
                for m in ("p1", "m1")
                if imp[m].ok
            },
            imp["m1"].config["push"],
        ),
    ):
        for m, d in src.items():
            for k, pu in enumerate(pushes):
                sp, ir, e = push_metrics(
                    d["t"], d["J"], d["Jr"], pu["start"], pu["start"] + pu["duration"] + 0.3
                )
                spike.setdefault(label, {}).setdefault(m, []).append((sp, ir))
                rows.append(
                    f"| {m.upper()} | {label} {k + 1}: {pu['duration'] * 1e3:g} ms, peak {fmt(float(np.linalg.norm(pu['force'])))} N | {fmt(e)} | {fmt(sp)} | {ir:.4f} |"
                )
    fig, axes = plt.subplots(2, 2, figsize=(12, 7.5), sharex=True)
    for col, m in enumerate(("p1", "m1")):
        if not imp[m].ok:
            continue
        pu = imp[m].config["push"][0]
        s = imp[m].series
        t, J, Jr = s["t"], s["momentum"], s["ref_momentum"]
        w = (t >= pu["start"] - 0.2) & (t <= pu["start"] + pu["duration"] + 0.5)
        plot6(axes[0, col], t[w], J[w], 0, label_prefix=f"{m.upper()} ")
        plot6(axes[0, col], t[w], Jr[w], 0, style=":", lw=1.4, label_prefix="reference ")
        axes[0, col].set_title(f"{m.upper()}: 𝒥 linear during a {pu['duration'] * 1e3:g} ms push")
        axes[0, col].set_ylabel("𝒥 linear (N s)")
        axes[0, col].legend(loc="upper left", ncol=2)
        i0 = np.searchsorted(t, pu["start"])
        dev = (J[:, :3] - J[i0, :3]) - (Jr[:, :3] - Jr[i0, :3])
        plot6(axes[1, col], t[w], dev[w], 0, label_prefix="Δ𝒥 − Δ𝒥_ref ")
        axes[1, col].set_title(f"{m.upper()}: increment of 𝒥 minus the reference's increment")
        axes[1, col].set_ylabel("N s")
        axes[1, col].set_xlabel("time (s)")
        axes[1, col].legend(loc="upper right")
        for a in axes[:, col]:
            a.axvspan(pu["start"], pu["start"] + pu["duration"], color="0.85", zorder=0)
    same_ylim(axes, (0, 1))
    fig.suptitle(
        "Scenario 1, fixed-base LWR-4: a 30 ms axial impact, P1 (left) and M1 (right)", fontsize=12
    )
    fimp = ctx.figures.save(
        fig,
        "s1_lwr4_impact.png",
        "An impact-like push: P1's momentum map spikes, M1's follows the reference's step.",
    )
    return rows, spike, fimp


def base_twist(ctx: Context, data: dict, t_c: float):
    """Fig. 9: V_b before the first contact; the P1 / M1 ratios per basis."""
    fig, axes = plt.subplots(3, 2, figsize=(12, 9.5), sharex=True)
    t = data["m1"]["t"]
    pre = t < t_c
    for sl, col in ((0, 0), (1, 1)):
        ax = axes[0, col]
        for k in range(3):
            i = sl * 3 + k
            ax.plot(
                t[pre], data["m1"]["v"][pre, i], "-", color=COLORS[i], lw=1.6, label=f"M1 e{i + 1}"
            )
            ax.plot(
                t[pre], data["p1"]["v"][pre, i], "--", color=COLORS[i], lw=1.4, label=f"P1 e{i + 1}"
            )
            ax.plot(
                t[pre],
                data["m1"]["vr"][pre, i],
                ":",
                color="k",
                lw=1.0,
                label="reference" if k == 0 else None,
            )
        ax.set_title(
            f"V_b {'linear' if sl == 0 else 'angular'} (e{sl * 3 + 1}–e{sl * 3 + 3}), before the first contact"
        )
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
                ax.semilogy(
                    t[pre],
                    np.maximum(err, 1e-12),
                    ls,
                    color=COLORS[i],
                    lw=1.2,
                    label=f"{m.upper()} e{i + 1}",
                )
        ax.set_ylim(1e-7, 1e-2)
        ax.set_title(
            f"|V_b − V_b,ref|, 50 ms moving RMS, M1 (solid), P1 (dashed) ({'m/s' if sl == 0 else 'rad/s'})"
        )
        ax.set_ylabel("m/s" if sl == 0 else "rad/s")
        ax.legend(loc="lower right", ncol=3)
    for a in axes[2]:
        a.set_xlabel("time (s)")
    fig.suptitle(
        "Scenario 1 on the fixed-base LWR-4 (paper Fig. 9): spacecraft twist V_b, M1 (solid), P1 (dashed), reference (dotted)",
        fontsize=12,
    )
    f9 = ctx.figures.save(
        fig,
        "s1_lwr4_base_twist.png",
        "Scenario 1: V_b(t) before the first contact for M1, P1 and the reference orbital robot; P1 − M1; the errors against the reference.",
    )
    rows, ratio = [], {}
    for i in range(6):
        vr = data["m1"]["vr"][pre, i]
        vm, vp = smooth(data["m1"]["v"][pre, i], 50), smooth(data["p1"]["v"][pre, i], 50)
        peak = np.max(np.abs(vp)) / np.max(np.abs(vm))
        slope = float(np.dot(vp, vm) / np.dot(vm, vm))
        ep = np.sqrt(np.mean((vp - vr) ** 2)) / np.sqrt(np.mean(vr**2))
        em = np.sqrt(np.mean((vm - vr) ** 2)) / np.sqrt(np.mean(vr**2))
        ratio[i] = (peak, slope, ep, em)
        unit = "m/s" if i < 3 else "rad/s"
        rows.append(
            f"| e{i + 1} | {fmt(np.max(np.abs(vm)))} {unit} | {peak:.4f} | {slope:.4f} | {fmt(ep)} | {fmt(em)} |"
        )
    return f9, rows, ratio


P0_RUNS = (
    (
        "s1_p0_default",
        "P0, default facility (2–5 % model errors, friction, 0.3 % gravity error)",
        "P0, default errors",
        "tab:red",
        "-",
    ),
    (
        "s1_p0_nograv",
        "P0, gravity-compensation error 0 (other errors and friction as default)",
        "P0, no gravity-comp. error",
        "tab:orange",
        "--",
    ),
    (
        "s1_p0_exact",
        "P0, exact facility (no model error, no friction)",
        "P0, exact facility",
        "tab:purple",
        "-.",
    ),
    ("s1_m1", "M1, default facility", "M1, default errors", "tab:blue", "-"),
    ("s1_m1_exact", "M1, exact facility", "M1, exact facility", "tab:cyan", ":"),
)


def p0_drift(ctx: Context, res: dict[str, Result], t_move, t_c):
    """P0 and the residual torques at rest, against M1."""
    rows = []
    t_rest = (t_move[1] + 0.5, t_c)
    p0 = {}
    for tag, label, _, _, _ in P0_RUNS:
        r = res[tag]
        if not r.ok:
            rows.append(f"| {label} | run failed: {r.error} | | | | |")
            continue
        s = r.series
        ts = s["t"]
        rest = (ts >= t_rest[0]) & (ts < t_rest[1])
        tau = s["tau_hat"][rest]
        J = s["momentum"]
        i0, i1 = np.flatnonzero(rest)[[0, -1]]
        rate = np.linalg.norm(J[i1, :3] - J[i0, :3]) / (ts[i1] - ts[i0])
        pos_err = norm3(position(s["base_pose"]) - position(s["ref_base_pose"]))
        summ = r.summary
        tau_rest = np.max(np.abs(tau.mean(axis=0)))
        p0[tag] = dict(
            t=ts,
            perr=pos_err,
            J=J,
            tau_rest=tau_rest,
            rate=rate,
            drift=summ["momentum_drift_free"],
            track=summ["tracking_error"],
        )
        drift, track = summ["momentum_drift_free"], summ["tracking_error"]
        rows.append(
            f"| {label} | {fmt(tau_rest)} | {fmt(drift['linear'])} / {fmt(drift['angular'])} | {fmt(rate)} | {fmt(track['base_position_max'])} | {fmt(track['base_rotation_max'])} |"
        )
    fig, axes = plt.subplots(1, 2, figsize=(12, 5.4))
    for tag, _, name, c, ls in P0_RUNS:
        d = p0.get(tag)
        if d is None:
            continue
        axes[0].semilogy(d["t"], np.maximum(d["perr"], 1e-9), ls, color=c, label=name)
        axes[1].semilogy(
            d["t"], np.maximum(norm3(d["J"][:, :3] - d["J"][0, :3]), 1e-16), ls, color=c, label=name
        )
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
    fig.suptitle(
        "Scenario 1, baseline P0 (full Hamel equations driven by τ̂) against M1", fontsize=12
    )
    fp0 = ctx.figures.save(
        fig,
        "s1_lwr4_p0_drift.png",
        "P0's spacecraft drift with and without the gravity-compensation error, against M1.",
    )
    return fp0, rows, p0, t_rest
