"""Scenario 1 on the admittance vehicle (paper Sec. VI-B1, Fig. 11): P1 against M3, the
momentum map measured on the facility and the contact."""

from __future__ import annotations

import math

from .analysis import contact_windows, norm3
from .context import Context
from .plotting import log_drift, plot6, plt, same_ylim, shade
from .report import Section, fmt
from .runs import Result, Run, Settings

SCENARIO = "scenario1_vehicle"
SERIES = frozenset(
    {"momentum", "ref_momentum", "facility_momentum", "q", "f_e_measured", "contact"}
)


def runs(st: Settings) -> list[Run]:
    dv = {"duration": st.d_s1v}
    noisy = {"duration": st.d_s1v, "sensors": {"encoder_noise": st.noisy_encoder}}
    return [
        Run("s1v_p1", SCENARIO, "p1", dv, SERIES),
        Run("s1v_m3", SCENARIO, "m3", dv, SERIES),
        *(Run(f"s1v_noisy_{m}", SCENARIO, m, noisy) for m in ("p1", "m3")),
    ]


def analyse(ctx: Context, res: dict[str, Result]) -> Section:
    st = ctx.settings
    p1, m3 = res["s1v_p1"], res["s1v_m3"]
    for r in (p1, m3):
        if not r.series:
            raise RuntimeError(f"{r.run.tag} failed: {r.error}")
    fig, axes = plt.subplots(5, 2, figsize=(12, 14), sharex=True)
    info = {}
    for col, r in enumerate((p1, m3)):
        s = r.series
        t = s["t"]
        J, Jr, Jf = s["momentum"], s["ref_momentum"], s["facility_momentum"]
        win = contact_windows(t, s["contact"])
        wb = ctx.wrench_at_base(r)
        name = r.method.upper()
        first = win[0][0] if win else t[-1]
        info[r.method] = dict(win=win, t=t)
        for row, sl, unit in ((0, 0, "N s"), (1, 1, "N m s")):
            ax = axes[row, col]
            plot6(ax, t, Jf, sl, label_prefix="𝒥̃ measured ")
            plot6(ax, t, J, sl, style="--", lw=0.9, label_prefix="𝒥 HLS ", alpha=0.9)
            plot6(ax, t, Jr, sl, style=":", lw=1.2, label_prefix="𝒥 reference ", alpha=0.9)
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
                ("|𝒥̃| measured, linear (N s)", norm3(Jf[pre, :3]), "0.2", "-"),
                ("|𝒥̃| measured, angular (N m s)", norm3(Jf[pre, 3:]), "0.6", "-"),
                ("|𝒥| HLS, linear (N s)", norm3(J[pre, :3]), "tab:red", "-"),
                ("|𝒥| HLS, angular (N m s)", norm3(J[pre, 3:]), "tab:orange", "--"),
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
            ax.set_title(
                f"{name}: contact wrench at {{B}}, J_bᵀF_e, {'force' if sl == 0 else 'moment'}"
            )
            shade(ax, win)
            ax.legend(loc="upper left", ncol=4)
        axes[4, col].set_xlabel("time (s)")
    same_ylim(axes, (0, 1, 3, 4))
    fig.suptitle(
        "Scenario 1 on the admittance vehicle (paper Fig. 11): P1 (left) and M3 (right)",
        fontsize=13,
    )
    f11 = ctx.figures.save(
        fig,
        "s1_vehicle_momentum_contact.png",
        "Scenario 1 on the admittance vehicle: momentum map measured on the facility 𝒥̃ (solid), the HLS's 𝒥 (dashed) and the reference (dotted); |𝒥| before contact; contact wrench at {B}.",
    )
    sp, sm = p1.summary, m3.summary
    end = float(m3.config["duration"])
    rows = []
    for lab, s in (("P1", sp), ("M3", sm), ("reference", sm["reference"])):
        c = s["contact"]
        rows.append(
            f"| {lab} | {fmt(c['first_s'])} | {fmt(c['duration_s'])} | {c['count']} | {fmt(c['momentum_gain']['linear'])} | {fmt(c['momentum_gain']['angular'])} |"
        )
    nz = {m: res[f"s1v_noisy_{m}"] for m in ("p1", "m3")}
    if all(r.ok for r in nz.values()):
        a, b = nz["p1"].summary, nz["m3"].summary
        noisy_txt = (
            f"With {fmt(st.noisy_encoder)} rad encoder noise (50 times the default 2e-6 rad), P1's momentum error before contact grows to "
            f"{fmt(a['momentum_drift_free']['linear'])} N s (M3: {fmt(b['momentum_drift_free']['linear'])}), and the ratios P1 / M3 become: contact duration "
            f"{a['contact']['duration_s'] / b['contact']['duration_s']:.4f}, momentum gained {a['contact']['momentum_gain']['linear'] / b['contact']['momentum_gain']['linear']:.4f} (linear)."
        )
        noisy_ratio = (
            a["contact"]["momentum_gain"]["linear"] / b["contact"]["momentum_gain"]["linear"]
        )
    else:
        noisy_txt = (
            "The runs with noisier encoders stopped: "
            + "; ".join(f"{m.upper()}: {r.error}" for m, r in nz.items() if not r.ok)
            + "."
        )
        noisy_ratio = math.nan
    rd = sp["contact"]["duration_s"] / sm["contact"]["duration_s"]
    rgl = sp["contact"]["momentum_gain"]["linear"] / sm["contact"]["momentum_gain"]["linear"]
    rga = sp["contact"]["momentum_gain"]["angular"] / sm["contact"]["momentum_gain"]["angular"]
    ended = {m: (info[m]["win"][-1][1] < end - 2e-3) if info[m]["win"] else False for m in info}
    fdp, fdm = sp["facility_momentum_drift_free"], sm["facility_momentum_drift_free"]
    shipped = float(st.scenario(SCENARIO)["duration"])
    if all(ended.values()):
        ends = {m: info[m]["win"][-1][1] for m in ("p1", "m3")}
        at = ", ".join(f"{m.upper()} {e:.2f} s" for m, e in ends.items())
        if all(e > shipped for e in ends.values()):
            contact_note = f"the shipped file runs {shipped:g} s and stops during the contact; this run lets the contact end, at {at}"
        else:
            contact_note = f"the contact ends at {at}"
    else:
        contact_note = "the contact had not ended when the run stopped, so the contact durations and momenta are truncated at the end of the run"
    nl = "\n"
    text = f"""
## 2. Scenario 1 on the admittance vehicle (paper Sec. VI-B1, Fig. 11)

`assets/scenarios/scenario1_vehicle.toml`, run for {end:g} s ({contact_note}): the 600 kg spacecraft, a free-floating Cartesian PD
driving the end-effector towards a stationary client plane, the LWR-4 on a position-controlled
vehicle (8 Hz servo, 2 interface cycles of set-point delay). 𝒥̃ is the momentum map measured on
the facility (vehicle pose, its 10 Hz-filtered differentiated twist, the joints), the paper's
plotted quantity.

{f11}

| run | first contact (s) | contact duration (s) | contacts | momentum gained after the first contact, linear (N s) | angular (N m s) |
|---|---|---|---|---|---|
{nl.join(rows)}

Ratios P1 / M3: contact duration **{rd:.4f}**, momentum gained **{rgl:.4f}** (linear) and
**{rga:.4f}** (angular); the paper reports a longer contact and about 2× the momentum for P1.
Contact ended before the end of the run: P1 {"yes" if ended["p1"] else "no"}, M3 {"yes" if ended["m3"] else "no"}.
Momentum before the first contact: HLS state P1 {fmt(sp["momentum_drift_free"]["linear"])} N s /
{fmt(sp["momentum_drift_free"]["angular"])} N m s, M3 {fmt(sm["momentum_drift_free"]["linear"])} /
{fmt(sm["momentum_drift_free"]["angular"])}; measured on the facility (𝒥̃) P1 {fmt(fdp["linear"])} /
{fmt(fdp["angular"])}, M3 {fmt(fdm["linear"])} / {fmt(fdm["angular"])}.

Why the ratio is {rgl:.2f} and not 2: the paper explains the difference by P1's erroneous V_b
changing the contact. Here P1's momentum error before contact
({fmt(sp["momentum_drift_free"]["linear"])} N s) is about {fmt(sp["momentum_drift_free"]["linear"] / max(sm["contact"]["momentum_gain"]["linear"], 1e-12))} of the
momentum exchanged in the contact, and its base twist error before contact is
{fmt(sp["tracking_error"]["base_twist_max"])} (M3: {fmt(sm["tracking_error"]["base_twist_max"])}):
with the simulated sensors (2 µrad encoder noise, 1 µrad quantization) P1's differentiated joint
velocities are nearly exact, so both methods approach the client with the same state and the
contact is the same. {noisy_txt} The cut-off sweep (Sec. 5) shows the ratio against P1's filter.
The contact itself is set by the Cartesian PD pressing its goal 2 cm beyond the plane until the
recoiling spacecraft pulls the arm away, which a small error in the approach does not change.
"""
    measured = {
        "m3_momentum": dict(
            hls_m3=sm["momentum_drift_free"]["linear"],
            hls_p1=sp["momentum_drift_free"]["linear"],
            facility_m3=fdm["linear"],
            facility_p1=fdp["linear"],
        ),
        "p1_contact": dict(duration=rd, gain_linear=rgl, gain_angular=rga, noisy_gain=noisy_ratio),
    }
    return Section(text, measured)
