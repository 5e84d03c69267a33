"""Scenario 2 (paper Sec. VI-B2, Fig. 12): M3 with a fully-actuated OBSW and repeated
contacts; the settling of the momentum map and the force balance at the end."""

from __future__ import annotations

import numpy as np

from .analysis import contact_windows, norm3
from .context import Context
from .plotting import plot6, plt, shade
from .report import Section, fmt
from .runs import Result, Run, Settings

SCENARIO = "scenario2_vehicle"
SERIES = frozenset(
    {"momentum", "facility_momentum", "tau_hat", "f_b_hat", "q", "f_e_measured", "contact"}
)
# The settling threshold, a fraction of the peak of |𝒥|.
FRACTION = 0.02


def runs(st: Settings) -> list[Run]:
    d2 = {"duration": st.d_s2}
    return [Run("s2_m3", SCENARIO, "m3", d2, SERIES), Run("s2_p1", SCENARIO, "p1", d2, SERIES)]


def settle(r: Result) -> dict:
    """For each part of 𝒥: the peak of |𝒥|, the threshold, the last time above it, whether
    it ends below it, and |𝒥| at the end."""
    t, J = r.series["t"], r.series["momentum"]
    out = {}
    for part, sl in (("linear", slice(0, 3)), ("angular", slice(3, 6))):
        nrm = norm3(J[:, sl])
        thr = FRACTION * nrm.max()
        above = np.flatnonzero(nrm > thr)
        last = t[above[-1]] if above.size else 0.0
        out[part] = dict(
            peak=nrm.max(),
            thr=thr,
            ts=last,
            settled=bool(above.size == 0 or above[-1] < len(t) - 1),
            final=nrm[-1],
        )
    return out


def analyse(ctx: Context, res: dict[str, Result]) -> Section:
    m3 = res["s2_m3"]
    if not m3.series:
        raise RuntimeError(f"s2_m3 failed: {m3.error}")
    s = m3.series
    t = s["t"]
    tau, f_b, J, Jf = s["tau_hat"], s["f_b_hat"], s["momentum"], s["facility_momentum"]
    win = contact_windows(t, s["contact"])
    wb = ctx.wrench_at_base(m3)
    ts_m3 = settle(m3)
    fig, axes = plt.subplots(7, 1, figsize=(11, 17), sharex=True)
    for i in range(tau.shape[1]):
        axes[0].plot(t, tau[:, i], lw=1.0, label=f"τ̂{i + 1}")
    axes[0].set_ylabel("τ̂ (N m)")
    axes[0].set_title("OBSW joint torques τ̂")
    axes[0].legend(loc="upper right", ncol=7)
    plot6(axes[1], t, f_b, 0, label_prefix="F̂_b ")
    axes[1].set_ylabel("force (N)")
    axes[1].set_title("OBSW spacecraft wrench F̂_b (in {B}), force")
    plot6(axes[2], t, f_b, 1, label_prefix="F̂_b ")
    axes[2].set_ylabel("moment (N m)")
    axes[2].set_title("OBSW spacecraft wrench F̂_b, moment")
    plot6(axes[3], t, wb, 0, label_prefix="J_bᵀF_e ")
    axes[3].set_ylabel("force (N)")
    axes[3].set_title("contact wrench at {B}, J_bᵀF_e (F/T measured), force")
    plot6(axes[4], t, wb, 1, label_prefix="J_bᵀF_e ")
    axes[4].set_ylabel("moment (N m)")
    axes[4].set_title("contact wrench at {B}, moment")
    plot6(axes[5], t, J, 0, label_prefix="𝒥 ")
    plot6(axes[5], t, Jf, 0, style=":", lw=1.0, label_prefix="𝒥̃ ")
    axes[5].set_ylabel("𝒥 linear (N s)")
    axes[5].set_title(
        "momentum map 𝒥 (HLS, solid) and 𝒥̃ (measured on the facility, dotted), linear"
    )
    plot6(axes[6], t, J, 1, label_prefix="𝒥 ")
    plot6(axes[6], t, Jf, 1, style=":", lw=1.0, label_prefix="𝒥̃ ")
    axes[6].set_ylabel("𝒥 angular (N m s)")
    axes[6].set_title("momentum map, angular")
    axes[6].set_xlabel("time (s)")
    for a, part in ((axes[5], "linear"), (axes[6], "angular")):
        if ts_m3[part]["settled"]:
            a.axvline(
                ts_m3[part]["ts"],
                color="k",
                ls="--",
                lw=1.0,
                label=f"t_s = {ts_m3[part]['ts']:.2f} s ({FRACTION:.0%} of peak)",
            )
    for a in axes:
        shade(a, win)
    for a in axes[1:]:
        a.legend(loc="upper right", ncol=4)
    fig.suptitle(
        "Scenario 2 (paper Fig. 12): M3 with a fully-actuated OBSW and repeated contacts",
        fontsize=13,
    )
    f12 = ctx.figures.save(
        fig,
        "s2_fully_actuated.png",
        "Scenario 2, M3: OBSW actuation τ̂ and F̂_b, contact wrench at {B}, momentum map (grey: contact).",
    )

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
            ts = (
                f"{x['ts']:.3f}"
                if x["settled"]
                else f"not settled (> {float(r.config['duration']):g})"
            )
            rows.append(
                f"| {tag[-2:].upper()} | {part} | {fmt(x['peak'])} {unit} | {fmt(x['thr'])} {unit} | {ts} | {fmt(x['final'])} {unit} | {c['count']} (first {fmt(c['first_s'])} s) |"
            )
    # Force balance over the last second.
    last = t >= t[-1] - 1.0
    fb, we = f_b[last], wb[last]
    bal = np.mean(norm3(fb[:, :3] + we[:, :3]))
    mag = np.mean(norm3(fb[:, :3]))
    bal_a = np.mean(norm3(fb[:, 3:] + we[:, 3:]))
    mag_a = np.mean(norm3(fb[:, 3:]))
    in_contact_end = bool(s["contact"][-1])
    nl = "\n"
    text = f"""
## 3. Scenario 2: fully-actuated OBSW with repeated contacts (paper Sec. VI-B2, Fig. 12)

`assets/scenarios/scenario2_vehicle.toml`, {float(m3.config["duration"]):g} s: the fully-actuated OBSW holds the 600 kg
spacecraft at its initial pose and drives the end-effector into a client box fixed in the lab.

{f12}

Settling time of 𝒥 → 0: for each part (linear, angular), **t_s is the last time at which
|𝒥(t)| exceeds {FRACTION:.0%} of its peak over the run** (HLS state, 1 kHz samples); "not settled"
when it still exceeds it at the end.

| method | part | peak \\|𝒥\\| | threshold | t_s (s) | \\|𝒥\\| at the end | contact onsets |
|---|---|---|---|---|---|---|
{nl.join(rows)}

Force balance over the last second (M3): mean |F̂_b,lin + (J_bᵀF_e)_lin| = {fmt(bal)} N against
mean |F̂_b,lin| = {fmt(mag)} N; moments {fmt(bal_a)} N m against {fmt(mag_a)} N m; in contact at the
end: {"yes" if in_contact_end else "no"}.
"""
    measured = {}
    x = st.get("s2_m3")
    if x:
        measured["scenario2"] = dict(
            count=m3.summary["contact"]["count"],
            settled={p: x[p]["settled"] for p in ("linear", "angular")},
            t_s={p: x[p]["ts"] for p in ("linear", "angular")},
            fraction=FRACTION,
            balance=bal,
            magnitude=mag,
        )
    return Section(text, measured)
