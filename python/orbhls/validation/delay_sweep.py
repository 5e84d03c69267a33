"""Sweep of the facility's delays (the paper's future work): the loop delay on the fixed base
and on the admittance vehicle, and the vehicle's set-point delay."""

from __future__ import annotations

import math

import numpy as np

from . import scenario1_fixed
from .context import Context
from .plotting import plt
from .report import Section, fmt, summary_value, sweep_row
from .runs import Result, Run, Settings, loop_delay

FIXED = "scenario1_lwr4"
VEHICLE = "scenario1_vehicle"
STIFF = "stiff_client_vehicle"
IMPACT = "impact_fixed"
IMPACT_DELAYS = (1, 2, 5, 10)


def runs(st: Settings) -> list[Run]:
    out = []
    for d in st.delays:
        for m in ("m1", "p1"):
            out.append(
                Run(
                    f"sw_fixed_cmd{d}_{m}",
                    FIXED,
                    m,
                    {"duration": st.d_sweep_fixed, "sensors": loop_delay(d)},
                )
            )
        for m in ("m3", "p1"):
            out.append(
                Run(
                    f"sw_veh_cmd{d}_{m}",
                    VEHICLE,
                    m,
                    {"duration": st.d_sweep_vehicle, "sensors": loop_delay(d)},
                )
            )
    none = {"hls": {"compensation": "none"}}
    for d in st.delays:
        out.append(
            Run(
                f"sw_fixed_cmd{d}_m1_none",
                FIXED,
                "m1",
                {"duration": st.d_sweep_fixed, "sensors": loop_delay(d), **none},
            )
        )
        out.append(
            Run(
                f"sw_veh_cmd{d}_m3_none",
                VEHICLE,
                "m3",
                {"duration": st.d_sweep_vehicle, "sensors": loop_delay(d), **none},
            )
        )
    for d in st.setpoint_delays:
        out.append(
            Run(
                f"sw_veh_sp{d}_m3_none",
                VEHICLE,
                "m3",
                {
                    "duration": st.d_sweep_vehicle,
                    "facility": {"vehicle": {"delay_cycles": d // 4}},
                    **none,
                },
            )
        )
    for d in st.setpoint_delays:
        for comp in ("none", "both"):
            out.append(
                Run(
                    f"stiff_sp{d}_{comp}",
                    STIFF,
                    "m3",
                    {
                        "facility": {"vehicle": {"delay_cycles": d // 4}},
                        "hls": {"compensation": comp},
                    },
                )
            )
    for d in IMPACT_DELAYS:
        for comp in ("none", "both"):
            out.append(
                Run(
                    f"impact_d{d}_{comp}",
                    IMPACT,
                    "m1",
                    {"sensors": loop_delay(d), "hls": {"compensation": comp}},
                )
            )
    for d in st.setpoint_delays:
        for m in ("m3", "p1"):
            out.append(
                Run(
                    f"sw_veh_sp{d}_{m}",
                    VEHICLE,
                    m,
                    {
                        "duration": st.d_sweep_vehicle,
                        "facility": {"vehicle": {"delay_cycles": d // 4}},
                    },
                )
            )
    # The facility's joint velocities at the default delay, for the oscillation at rest.
    out.append(scenario1_fixed.main_run(st, "m1", frozenset({"plant_qd"})))
    return out


def position_error(s: dict) -> float:
    return s["tracking_error_total"]["base_position_max"]


def joint_error(s: dict) -> float:
    return s["tracking_error_total"]["q_max"]


def facility_drift(s: dict) -> float:
    return (s["facility_momentum_drift_free"] or {}).get("linear", math.nan)


def gain_error(s: dict) -> float:
    """Signed relative error of the linear momentum gained in contact against the reference."""
    g, gr = (
        s["contact"]["momentum_gain"]["linear"],
        s["reference"]["contact"]["momentum_gain"]["linear"],
    )
    return (g - gr) / gr if gr > 0 else math.nan


def oscillation(r: Result) -> dict:
    """The spectral peak above 20 Hz of the facility's joint velocities at rest (after the arm
    motion, before the first push) in scenario 1."""
    cfg = r.config
    t_end = cfg["obsw"]["t_start"] + cfg["obsw"]["duration"]
    t_c = min(p["start"] for p in cfg["push"])
    tt = r.series["t"]
    window = (t_end + 0.5, t_c)
    sel = (tt >= window[0]) & (tt < window[1])
    qd = r.series["plant_qd"][sel] - r.series["plant_qd"][sel].mean(axis=0)
    f = np.fft.rfftfreq(qd.shape[0], float(cfg.get("dt", 1e-3)))
    A = np.abs(np.fft.rfft(qd, axis=0))
    hf = f > 20.0
    rms_hf = np.sqrt(2 * np.sum(A[hf] ** 2, axis=0)) / qd.shape[0]
    j = int(np.argmax(rms_hf))
    return dict(
        window=window, joint=j, freq=float(f[hf][np.argmax(A[hf, j])]), rms=float(rms_hf[j])
    )


def analyse(ctx: Context, res: dict[str, Result]) -> Section:
    st = ctx.settings
    D, SP = st.delays, st.setpoint_delays

    def get(tag, f):
        return summary_value(res.get(tag), f)

    osc_txt = ""
    if res["s1_m1"].series:
        osc = oscillation(res["s1_m1"])
        osc_txt = (
            f"At the default settings (d = 1) the facility's joint velocities already carry a lightly damped "
            f"oscillation: in scenario 1 under M1, at rest ({osc['window'][0]:g}–{osc['window'][1]:g} s), the spectral peak of "
            f"q̇ above 20 Hz is at {osc['freq']:.0f} Hz on joint {osc['joint'] + 1} (RMS {fmt(osc['rms'])} rad/s above 20 Hz). "
            "Each added period of delay removes phase from that loop."
        )
    lines = [
        ("fixed base, loop delay: M1", "sw_fixed_cmd{}_m1", D, "tab:blue", "o-"),
        ("fixed base, loop delay: M1 uncompensated", "sw_fixed_cmd{}_m1_none", D, "tab:cyan", "o:"),
        ("fixed base, loop delay: P1", "sw_fixed_cmd{}_p1", D, "tab:blue", "s--"),
        ("vehicle, loop delay: M3", "sw_veh_cmd{}_m3", D, "tab:red", "o-"),
        ("vehicle, loop delay: M3 uncompensated", "sw_veh_cmd{}_m3_none", D, "tab:pink", "o:"),
        ("vehicle, loop delay: P1", "sw_veh_cmd{}_p1", D, "tab:red", "s--"),
        ("vehicle, set-point delay: M3", "sw_veh_sp{}_m3", SP, "tab:green", "o-"),
        (
            "vehicle, set-point delay: M3 uncompensated",
            "sw_veh_sp{}_m3_none",
            SP,
            "tab:olive",
            "o:",
        ),
        ("vehicle, set-point delay: P1", "sw_veh_sp{}_p1", SP, "tab:green", "s--"),
    ]

    def draw(ax, f, skip=(), log=True):
        for lab, pat, xs, c, style in lines:
            if lab in skip:
                continue
            tags = [pat.format(d) for d in xs]
            (ax.semilogy if log else ax.plot)(
                xs, [get(t, f) for t in tags], style, color=c, label=lab
            )
            bad = [x for x, t in zip(xs, tags, strict=True) if not res[t].ok]
            marker = "x" if style.startswith("o") else "+"
            if bad:
                ax.plot(
                    bad,
                    [0.95] * len(bad),
                    marker,
                    color=c,
                    ms=11,
                    mew=2,
                    transform=ax.get_xaxis_transform(),
                    label=f"{lab.split(': ')[-1]}: run stopped (safety supervisor)",
                )

    fixed = tuple(x[0] for x in lines if x[0].startswith("fixed"))
    vehicle = tuple(x[0] for x in lines if x[0] not in fixed)
    fig, axes = plt.subplots(2, 3, figsize=(17, 9.5))
    draw(axes[0, 0], position_error, skip=vehicle)
    axes[0, 0].set_title("fixed base: max |p_b − p_b,ref| (whole run)")
    axes[0, 0].set_ylabel("m")
    draw(axes[0, 1], joint_error, skip=vehicle, log=False)
    axes[0, 1].set_title("fixed base: max joint error (whole run)")
    axes[0, 1].set_ylabel("rad")
    draw(axes[0, 2], gain_error, skip=vehicle, log=False)
    axes[0, 2].axhline(0, color="0.3", lw=0.8)
    axes[0, 2].set_title("fixed base: (|Δ𝒥| − |Δ𝒥_ref|) / |Δ𝒥_ref| in contact (linear)")
    axes[0, 2].set_ylabel("relative error")
    draw(axes[1, 0], position_error, skip=fixed)
    axes[1, 0].set_title("vehicle: max |p_b − p_b,ref| (whole run)")
    axes[1, 0].set_ylabel("m")
    draw(axes[1, 1], gain_error, skip=fixed, log=False)
    axes[1, 1].axhline(0, color="0.3", lw=0.8)
    axes[1, 1].set_title("vehicle: (|Δ𝒥| − |Δ𝒥_ref|) / |Δ𝒥_ref| in contact (linear)")
    axes[1, 1].set_ylabel("relative error")
    draw(axes[1, 2], facility_drift, skip=fixed)
    axes[1, 2].set_title("vehicle: drift of the measured 𝒥̃ before contact (linear)")
    axes[1, 2].set_ylabel("N s")
    for a in axes.ravel():
        a.set_xlabel("delay (ms)")
        a.legend(loc="best", fontsize=8)
    fig.suptitle(
        "HLS fidelity against the facility's delay, scenario 1 (loop delay = sensors.measurement_delay + command_delay; vehicle also its set-point delay, delay_cycles × 4 ms)",
        fontsize=12,
    )
    fdl = ctx.figures.save(
        fig,
        "sweep_delay.png",
        "HLS fidelity against the command delay (fixed base and vehicle) and the vehicle's set-point delay.",
    )

    fns = (position_error, joint_error, gain_error)
    tags = [pattern.format(d) for _, pattern, xs, _, _ in lines for d in xs]
    failed = [t for t in tags if not res[t].ok]
    fail_txt = ""
    if failed:
        fail_txt = (
            f"\n\n{len(failed)} of these runs stopped before their end (marked × and + in the "
            "figure; listed at the end)."
        )
    nl = "\n"
    tab_d = nl.join(
        [
            "| run | " + " | ".join(f"{d} ms" for d in D) + " |\n|---|" + "---|" * len(D),
            sweep_row("fixed base M1, loop delay", [res[f"sw_fixed_cmd{d}_m1"] for d in D], fns),
            sweep_row(
                "fixed base M1 uncompensated",
                [res[f"sw_fixed_cmd{d}_m1_none"] for d in D],
                fns,
            ),
            sweep_row("fixed base P1, loop delay", [res[f"sw_fixed_cmd{d}_p1"] for d in D], fns),
            sweep_row("vehicle M3, loop delay", [res[f"sw_veh_cmd{d}_m3"] for d in D], fns),
            sweep_row("vehicle M3 uncompensated", [res[f"sw_veh_cmd{d}_m3_none"] for d in D], fns),
            sweep_row("vehicle P1, loop delay", [res[f"sw_veh_cmd{d}_p1"] for d in D], fns),
        ]
    )
    tab_sp = nl.join(
        [
            "| run | " + " | ".join(f"{d} ms" for d in SP) + " |\n|---|" + "---|" * len(SP),
            sweep_row("vehicle M3, set-point delay", [res[f"sw_veh_sp{d}_m3"] for d in SP], fns),
            sweep_row(
                "vehicle M3 uncompensated",
                [res[f"sw_veh_sp{d}_m3_none"] for d in SP],
                fns,
            ),
            sweep_row("vehicle P1, set-point delay", [res[f"sw_veh_sp{d}_p1"] for d in SP], fns),
        ]
    )
    text = f"""
## 5. Sweeps: fidelity against the facility's delay and P1's filter (the paper's future work)

Scenario 1 on the fixed base ({st.d_sweep_fixed:g} s) and on the admittance vehicle
({st.d_sweep_vehicle:g} s). The loop delay d (control periods of 1 ms) is set as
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

{tab_sp}{fail_txt}
"""
    # The paper's method as it is: the uncompensated runs.
    tag = {"m1": "sw_fixed_cmd{}_m1_none", "p1": "sw_fixed_cmd{}_p1"}
    ok_m1 = [d for d in D if res[tag["m1"].format(d)].ok]
    stopped = {m: [d for d in D if not res[tag[m].format(d)].ok] for m in ("m1", "p1")}
    faults = [
        r.summary["faults"][0] for d in stopped["m1"] if (r := res[tag["m1"].format(d)]).stopped
    ]
    # The stop times as the table gives them (ms).
    stop_times = [float(f"{f['t']:.3f}") for f in faults]
    comp_text, compensated = compensation(st, res)
    text += comp_text
    measured = {
        "delays": dict(
            delays=list(D),
            setpoint_delays=list(SP),
            m1_position={d: get(tag["m1"].format(d), position_error) for d in ok_m1},
            stopped=stopped,
            stop_time_max=max(stop_times, default=math.nan),
            stop_quantities=sorted({f["quantity"] for f in faults}),
            m3_gain_loop=[get(f"sw_veh_cmd{d}_m3_none", gain_error) for d in D],
            m3_gain_setpoint=[get(f"sw_veh_sp{d}_m3_none", gain_error) for d in SP],
        ),
        "open_problem": compensated,
    }
    return Section(text, measured)


def first_contact(r: Result) -> dict | None:
    cs = (r.summary or {}).get("contacts") or []
    return cs[0] if cs else None


def compensation(st: Settings, res: dict[str, Result]) -> tuple[str, dict]:
    """The delay compensation on and off: scenario 1's sweeps, the stiff client with the
    vehicle's set-point delays and the impact-like push with loop delays."""
    D, SP = st.delays, st.setpoint_delays
    # The facility's range: 1 to 10 ms of loop delay (FRI, F/T filtering, a few more periods).
    fixed = {d: res[f"sw_fixed_cmd{d}_m1"] for d in D if 1 <= d <= 10}
    beyond = {d: res[f"sw_fixed_cmd{d}_m1"] for d in D if d > 10}
    joint = {d: joint_error(r.summary) for d, r in fixed.items() if r.ok}
    gain = {d: gain_error(r.summary) for d, r in fixed.items() if r.ok}
    rows, stiff = [], {}
    for d in SP:
        cells = []
        for comp in ("none", "both"):
            r = res[f"stiff_sp{d}_{comp}"]
            c = first_contact(r) if r.ok else None
            if c is None or c["reference"] is None:
                cells.append("stopped" if not r.ok else "no contact")
                continue
            e, e_ref = c["restitution"], c["reference"]["restitution"]
            energy = abs(c["reference"]["energy_exchanged"])
            created = max(0.0, -r.summary["passivity"]["port_observed_min"])
            stiff[(d, comp)] = dict(
                restitution=e, reference=e_ref, created=created / energy, ok=r.ok
            )
            cells.append(f"{e:.3f} / {e_ref:.3f} / {fmt(created / energy)}")
        rows.append(f"| {d} ms | " + " | ".join(cells) + " |")
    impact_rows, impact = [], {}
    for d in IMPACT_DELAYS:
        cells = []
        for comp in ("none", "both"):
            r = res[f"impact_d{d}_{comp}"]
            c = first_contact(r) if r.ok else None
            if c is None or c["reference"] is None:
                cells.append("stopped")
                impact[(d, comp)] = math.nan
                continue
            rel = (c["impulse_norm"] - c["reference"]["impulse_norm"]) / c["reference"][
                "impulse_norm"
            ]
            g = gain_error(r.summary)
            impact[(d, comp)] = g
            cells.append(f"{fmt(rel)} / {fmt(g)}")
        impact_rows.append(f"| {d} ms | " + " | ".join(cells) + " |")
    nl = "\n"
    text = f"""
### Delay compensation on and off

Every run above uses the scenarios' default compensation, `[hls] compensation = "both"`: the
predictor over the known loop delay (`sensors.measurement_delay + command_delay`) with M3's
set-points sent ahead by the vehicle's set-point delay, and the passivity observer and
controller (`docs/method.md` § Delay compensation); the rows "uncompensated" are the same runs with
`compensation = "none"`, the paper's method as it is. With compensation, the fixed base under
M1 completes at {len([r for r in fixed.values() if r.ok])} of the {len(fixed)} loop delays from 1 to 10 ms
({", ".join(f"{d} ms {'completed' if r.ok else 'stopped'}" for d, r in beyond.items()) or "none beyond"});
its joint error against the reference
is {fmt(joint.get(1, math.nan))} rad at 1 ms, {fmt(joint.get(5, math.nan))} rad at 5 ms and
{fmt(joint.get(10, math.nan))} rad at 10 ms, and the momentum gained in contact is within
{fmt(max((abs(gain[d]) for d in gain if d <= 5), default=math.nan))} of the reference's up to
5 ms.

The stiff client (`stiff_client_vehicle.toml`: 10⁵ N/m, 20 N s/m, hit at about 0.1 m/s under
M3) with the vehicle's set-point delay; cells: restitution of the first bounce, HLS / reference
/ the energy the port between the simulated spacecraft and the vehicle created and left
undissipated at its worst, as a fraction of the energy the reference's first bounce exchanged
(`passivity.port_observed_min` of the summary):

| set-point delay | uncompensated | compensated |
|---|---|---|
{nl.join(rows)}

The impact-like push on the fixed base (`impact_fixed.toml`: a 30 ms half-sine of 40 N at the
flange) under M1 with loop delays; cells: signed relative error of the push's impulse on the
facility against the reference / of the momentum gained (linear):

| loop delay | uncompensated | compensated |
|---|---|---|
{nl.join(impact_rows)}
"""
    measured = dict(
        delays=list(fixed),
        completed=[d for d, r in fixed.items() if r.ok],
        joint=joint,
        gain=gain,
        stiff={f"{d}/{c}": v for (d, c), v in stiff.items()},
        setpoint_delays=list(SP),
    )
    return text, measured
