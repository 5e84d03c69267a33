"""Sweep of P1's low-pass cut-off (``hls.p1_cutoff_hz``) in scenario 1, on the fixed base and on
the admittance vehicle, with M1 and M3 for comparison."""

from __future__ import annotations

import numpy as np

from .context import Context
from .plotting import plt, ticker
from .report import Section, fmt, summary_value, sweep_row
from .runs import Result, Run, Settings

FIXED = "scenario1_lwr4"
VEHICLE = "scenario1_vehicle"


def runs(st: Settings) -> list[Run]:
    out = []
    for fc in st.cutoffs:
        out.append(
            Run(
                f"sw_fixed_fc{fc:g}_p1",
                FIXED,
                "p1",
                {"duration": st.d_sweep_fixed, "hls": {"p1_cutoff_hz": fc}},
            )
        )
        out.append(
            Run(
                f"sw_veh_fc{fc:g}_p1",
                VEHICLE,
                "p1",
                {"duration": st.d_sweep_vehicle, "hls": {"p1_cutoff_hz": fc}},
            )
        )
    out.append(Run("sw_fixed_ref_m1", FIXED, "m1", {"duration": st.d_sweep_fixed}))
    out.append(Run("sw_veh_ref_m3", VEHICLE, "m3", {"duration": st.d_sweep_vehicle}))
    return out


def drift(s: dict) -> float:
    return s["momentum_drift_free"]["linear"]


def twist_error(s: dict) -> float:
    return s["tracking_error"]["base_twist_max"]


def gain(s: dict) -> float:
    return s["contact"]["momentum_gain"]["linear"]


def contact_duration(s: dict) -> float:
    return s["contact"]["duration_s"]


def analyse(ctx: Context, res: dict[str, Result]) -> Section:
    st = ctx.settings
    C = st.cutoffs

    def get(tag, f):
        return summary_value(res.get(tag), f)

    fixed = [f"sw_fixed_fc{fc:g}_p1" for fc in C]
    veh = [f"sw_veh_fc{fc:g}_p1" for fc in C]
    fig, axes = plt.subplots(1, 3, figsize=(16, 4.8))
    fixed_p1 = [get(t, drift) for t in fixed]
    veh_p1 = [get(t, drift) for t in veh]
    axes[0].loglog(C, fixed_p1, "s--", color="tab:blue", label="fixed base: P1")
    axes[0].loglog(C, veh_p1, "s--", color="tab:red", label="vehicle: P1")
    axes[0].set_title("momentum drift before contact (HLS 𝒥, linear); M1, M3: exactly 0")
    axes[0].set_ylabel("N s")
    m1_tw = get("sw_fixed_ref_m1", twist_error)
    m3_tw = get("sw_veh_ref_m3", twist_error)
    axes[1].loglog(
        C, [get(t, twist_error) for t in fixed], "s--", color="tab:blue", label="fixed base: P1"
    )
    axes[1].loglog(
        C, [get(t, twist_error) for t in veh], "s--", color="tab:red", label="vehicle: P1"
    )
    axes[1].axhline(m1_tw, color="tab:blue", lw=1.0, label="fixed base: M1")
    axes[1].axhline(m3_tw, color="tab:red", lw=1.0, label="vehicle: M3")
    axes[1].set_title("base twist error before contact, max |V_b − V_b,ref|")
    axes[1].set_ylabel("6-norm (m/s and rad/s)")
    m3g = get("sw_veh_ref_m3", gain)
    m3d = get("sw_veh_ref_m3", contact_duration)
    rg = [get(t, gain) / m3g for t in veh]
    rdd = [get(t, contact_duration) / m3d for t in veh]
    axes[2].semilogx(C, rg, "s--", color="tab:red", label="momentum gained, P1 / M3")
    axes[2].semilogx(C, rdd, "o:", color="k", label="contact duration, P1 / M3")
    axes[2].axhline(2.0, color="0.5", ls="--", lw=0.8, label="paper: ≈ 2")
    axes[2].set_title("vehicle scenario 1: P1 / M3 contact ratios")
    axes[2].set_ylabel("ratio")
    axes[2].set_ylim(0, 2.5)
    for a in axes:
        a.set_xlabel("P1 low-pass cut-off (Hz)")
        a.set_xticks(C)
        a.xaxis.set_major_formatter(ticker.FormatStrFormatter("%g"))
        a.xaxis.set_minor_formatter(ticker.NullFormatter())
        a.legend(loc="best", fontsize=8)
    fig.suptitle("HLS fidelity against P1's filter cut-off (hls.p1_cutoff_hz)", fontsize=12)
    ffc = ctx.figures.save(
        fig,
        "sweep_p1_cutoff.png",
        "HLS fidelity against P1's low-pass cut-off, with M1/M3 for comparison.",
    )

    nl = "\n"
    tab_c = nl.join(
        [
            "| run | " + " | ".join(f"{fc:g} Hz" for fc in C) + " |\n|---|" + "---|" * len(C),
            sweep_row(
                "fixed base P1: drift (N s) / twist error",
                [res[t] for t in fixed],
                (drift, twist_error),
            ),
            sweep_row(
                "vehicle P1: drift (N s) / twist error", [res[t] for t in veh], (drift, twist_error)
            ),
            "| vehicle P1 / M3: momentum gained / contact duration | "
            + " | ".join(f"{fmt(a)} / {fmt(b)}" for a, b in zip(rg, rdd, strict=True))
            + " |",
        ]
    )
    text = f"""
{ffc}

P1 cut-off sweep (M1 and M3 do not use the filter: their 𝒥 drift before contact is exactly 0 and
their twist errors are {fmt(m1_tw)} (fixed base) and {fmt(m3_tw)} (vehicle)):

{tab_c}

P1's drift flattens at high cut-offs (smallest {fmt(np.nanmin(fixed_p1))} N s on the fixed base, about
{fmt(np.nanmin(veh_p1))} N s on the vehicle at every cut-off): besides the filter lag, P1's 𝒥 carries the
measured joint-velocity noise instantly through M_bq q̇̃, which the max |𝒥 − 𝒥(0)| metric
picks up; M1's and M3's 𝒥 is their integrated state and carries none.
"""
    measured = {"p1_filter": dict(cutoffs=list(C), drift=fixed_p1)}
    return Section(text, measured)
