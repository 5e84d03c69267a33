"""The claims of the paper as a table: for each, what the paper says, how the measured values
read, the rule that gives the verdict (reproduced, partly, not reproduced), and why.

The experiments measure; each returns the values of its claims under the claim's ``key``
(see the ``analyse`` functions). ``measured`` and ``verdict`` read those values."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

from .report import fmt

REPRODUCED, PARTLY, NOT_REPRODUCED = "reproduced", "partly", "not reproduced"


@dataclass(frozen=True)
class Claim:
    key: str
    claim: str
    """The claim in words."""
    ref: str
    """Where the paper makes it."""
    paper: str
    """What the paper shows."""
    measured: Callable[[dict], str]
    """The measured values in words."""
    verdict: Callable[[dict], str]
    """The rule: ``reproduced``, ``partly`` or ``not reproduced`` from the measured values."""
    why: str


# --- scenario 1, fixed base --------------------------------------------------------------------


def _drift(m):
    d = m["drift"]
    return f"max |𝒥 − 𝒥(0)| = {fmt(d['linear'])} N s, {fmt(d['angular'])} N m s"


def _m1_momentum(m):
    return REPRODUCED if max(m["drift"].values()) < 1e-9 else NOT_REPRODUCED


def _p1_momentum(m):
    return (
        REPRODUCED if m["drift"]["linear"] > 1e3 * max(m["m1"]["linear"], 1e-15) else NOT_REPRODUCED
    )


def _p1_twist_measured(m):
    return "slope k of P1 on M1: " + ", ".join(
        f"e{i + 1} {k:.4f}" for i, k in enumerate(m["slopes"])
    )


def _p1_twist(m):
    ks = m["slopes"]
    lowest = set(sorted(range(6), key=lambda i: ks[i])[:2])
    under45 = ks[3] < 1 and ks[4] < 1
    visible = min(ks[3], ks[4]) < 0.99
    if under45 and visible and lowest == {3, 4}:
        return REPRODUCED
    return PARTLY if under45 or lowest & {3, 4} else NOT_REPRODUCED


def _spikes_measured(m):
    sh, im = m["shipped"], m["impact"]
    d = m["shipped_durations"]
    span = f"{min(d):g}–{max(d):g}" if min(d) != max(d) else f"{d[0]:g}"
    return (
        f"largest deviation from the reference's increment, relative: shipped {span} s pushes "
        f"P1 {fmt(sh['p1'])}, M1 {fmt(sh['m1'])}; {m['impact_duration'] * 1e3:g} ms impact "
        f"P1 {fmt(im['p1'])}, M1 {fmt(im['m1'])}"
    )


def _spikes(m):
    im = m["impact"]
    if im["p1"] > 0.1 and im["p1"] > 2 * im["m1"]:
        return REPRODUCED
    return PARTLY if im["p1"] > im["m1"] else NOT_REPRODUCED


def _p0_measured(m):
    d0, dng, dex = m["default"], m["no_gravity_error"], m["exact"]
    return (
        f"τ̂ at rest / drift rate at rest: default {fmt(d0['tau_rest'])} N m / {fmt(d0['rate'])} N; "
        f"no gravity-scale error {fmt(dng['tau_rest'])} N m / {fmt(dng['rate'])} N; "
        f"exact facility {fmt(dex['tau_rest'])} N m / {fmt(dex['rate'])} N. "
        f"Base position error before contact {fmt(d0['track']['base_position_max'])} m (M1: {fmt(m['m1_position'])} m)"
    )


def _p0(m):
    d0, dex = m["default"], m["exact"]
    if not d0["track"]["base_position_max"] > 10 * m["m1_position"]:
        return NOT_REPRODUCED
    order = [m["default"], m["no_gravity_error"], m["exact"]]
    monotone = sorted(order, key=lambda d: d["tau_rest"]) == sorted(order, key=lambda d: d["rate"])
    return REPRODUCED if monotone and dex["rate"] < 0.1 * d0["rate"] else PARTLY


# --- scenario 1, vehicle -----------------------------------------------------------------------


def _m3_measured(m):
    return (
        f"HLS 𝒥 drift: M3 {fmt(m['hls_m3'])} N s, P1 {fmt(m['hls_p1'])} N s; "
        f"measured 𝒥̃: M3 {fmt(m['facility_m3'])}, P1 {fmt(m['facility_p1'])} N s"
    )


def _m3(m):
    hls = m["hls_m3"] < 1e-9 and m["hls_p1"] > 1e3 * max(m["hls_m3"], 1e-15)
    if hls and m["facility_m3"] < 0.5 * m["facility_p1"]:
        return REPRODUCED
    return PARTLY if hls else NOT_REPRODUCED


def _p1_contact_measured(m):
    return (
        f"duration P1 / M3 = {m['duration']:.4f}; momentum gained P1 / M3 = {m['gain_linear']:.4f} (lin), "
        f"{m['gain_angular']:.4f} (ang); with 50× encoder noise {m['noisy_gain']:.4f}"
    )


def _p1_contact(m):
    g = m["gain_linear"]
    if 1.5 < g < 3:
        return REPRODUCED
    return PARTLY if g > 1.1 else NOT_REPRODUCED


# --- scenario 2 --------------------------------------------------------------------------------


def _s2_measured(m):
    ts = m["t_s"]
    return (
        f"{m['count']} contact onsets; t_s = {fmt(ts['linear'])} s (lin), {fmt(ts['angular'])} s (ang) at "
        f"{m['fraction']:.0%} of peak; end residual |F̂_b + J_bᵀF_e| = {fmt(m['balance'])} N vs |F̂_b| = {fmt(m['magnitude'])} N"
    )


def _s2(m):
    settled = all(m["settled"].values())
    several = m["count"] > 1
    if settled and several and m["balance"] < 0.1 * m["magnitude"]:
        return REPRODUCED
    return PARTLY if settled or several else NOT_REPRODUCED


# --- theorems ----------------------------------------------------------------------------------


def _t1_measured(m):
    a, b = m["known"], m["same"]
    unknown = ", ".join(
        f"{e:.0%}: " + (f"{fmt(u[0])} rad" if u else "stopped by the supervisor")
        for e, u in m["unknown"].items()
    )
    return f"known ±40 % arm: joint error {fmt(a[0])} rad, position {fmt(a[1])} m (identical arm: {fmt(b[0])} rad, {fmt(b[1])} m); unknown errors: {unknown}"


def _t1(m):
    a, b = m["known"][0], m["same"][0]
    if a < 10 * max(b, 1e-9) and a < 1e-3:
        return REPRODUCED
    return PARTLY if a < 1e-2 else NOT_REPRODUCED


def _t2_measured(m):
    by_dt = ", ".join(fmt(s["base_rotation_max"]) if s else "n/a" for s in m["paper_by_dt"])
    dts = ", ".join(f"{dt * 1e3:g}" for dt in m["dts"])
    return (
        f"paper map, 20 kg vehicle: rotation error {fmt(m['paper']['base_rotation_max'])} rad, "
        f"max |μ − μ_ref| {fmt(m['mu_paper'])} (general map {fmt(m['general']['base_rotation_max'])} rad); "
        f"vehicle = spacecraft: {fmt(m['body105']['base_rotation_max'])} rad; "
        f"paper-map rotation error at dt = {dts} ms: {by_dt} rad"
    )


def _t2(m):
    rot = [s["base_rotation_max"] if s else math.nan for s in m["paper_by_dt"]]
    # A discretization error shrinks with the period (first order: as dt); a structural gap
    # does not. The theorem's special case (vehicle = spacecraft) closes the gap.
    converges = len(rot) > 1 and rot[-1] < 0.6 * rot[0]
    if converges:
        return REPRODUCED
    return (
        PARTLY
        if m["body105"]["base_rotation_max"] < 0.1 * m["paper"]["base_rotation_max"]
        else NOT_REPRODUCED
    )


def _m2_measured(m):
    f = m["fault"]
    how = (
        f" (safety stop at t = {f['t']:.3f} s: `{f['quantity']}` beyond its limit {fmt(f['limit'])})"
        if f
        else f" in {m['duration']:g} s"
    )
    return (
        f"general map, 20 kg vehicle: position error {fmt(m['errors']['base_position_max'])} m with the default facility errors "
        f"and friction{how}, {fmt(m['nominal']['base_position_max'])} m without"
    )


def _m2(m):
    e, n = m["errors"]["base_position_max"], m["nominal"]["base_position_max"]
    if e > 10 * n:
        return REPRODUCED
    return PARTLY if e > n else NOT_REPRODUCED


# --- sweeps ------------------------------------------------------------------------------------


def _delays_measured(m):
    D, SP = m["delays"], m["setpoint_delays"]
    pos = m["m1_position"]
    ok = list(pos)
    if ok:
        fixed = f"fixed base M1 position error {fmt(pos[ok[0]])} m at {ok[0]} ms, {fmt(pos[ok[-1]])} m at {ok[-1]} ms loop delay"
    else:
        fixed = "every fixed-base M1 run stopped"
    bad_m1, bad_p1 = m["stopped"]["m1"], m["stopped"]["p1"]
    if bad_m1:
        fixed += (
            f"; from {min(bad_m1)} ms (M1) and {min(bad_p1) if bad_p1 else 'none'} ms (P1) the supervisor stops the "
            f"fixed-base runs within {m['stop_time_max']:.2f} s ("
            + ", ".join(f"`{q}`" for q in m["stop_quantities"])
            + " beyond its limit)"
        )
    g, gs = m["m3_gain_loop"], m["m3_gain_setpoint"]
    return (
        f"{fixed}; vehicle M3 signed contact-momentum error {fmt(g[0])} → {fmt(g[-1])} ({D[0]} → {D[-1]} ms loop delay), "
        f"{fmt(gs[0])} → {fmt(gs[-1])} ({SP[0]} → {SP[-1]} ms set-point delay)"
    )


def _delays(m):
    pos = list(m["m1_position"].values())
    if m["stopped"]["m1"] or (pos and pos[-1] > 2 * pos[0]):
        return REPRODUCED
    return PARTLY if pos and pos[-1] > pos[0] else NOT_REPRODUCED


def _open_measured(m):
    D, done, j, g = m["delays"], m["completed"], m["joint"], m["gain"]
    ratio = j.get(5, math.nan) / j.get(1, math.nan) if 1 in j else math.nan
    gmax = max((abs(v) for d, v in g.items() if d <= 5), default=math.nan)
    both = [v for k, v in m["stiff"].items() if k.endswith("/both")]
    none = [v for k, v in m["stiff"].items() if k.endswith("/none")]
    e_both = max((abs(v["restitution"] / v["reference"] - 1) for v in both), default=math.nan)
    c_both = max((v["created"] for v in both), default=math.nan)
    c_none = max((v["created"] for v in none), default=math.nan)
    sp = m["setpoint_delays"]
    return (
        f"compensated M1 completes at {len(done)} of the {len(D)} loop delays from {D[0]} to {D[-1]} ms; joint error at 5 ms "
        f"{ratio:.2f} × the 1 ms value; contact momentum within {fmt(gmax)} of the reference up to 5 ms; stiff client "
        f"({sp[0]}–{sp[-1]} ms set-point delay): restitution within {fmt(e_both)} of the reference, port energy "
        f"created ≤ {fmt(c_both)} of the contact energy (uncompensated: up to {fmt(c_none)})"
    )


def _open(m):
    D, done, j, g = m["delays"], m["completed"], m["joint"], m["gain"]
    both = [v for k, v in m["stiff"].items() if k.endswith("/both")]
    checks = [
        len(done) == len(D),
        1 in j and 5 in j and j[5] <= 2 * j[1],
        all(abs(v) <= 0.02 for d, v in g.items() if d <= 5),
        bool(both) and all(abs(v["restitution"] / v["reference"] - 1) <= 0.1 for v in both),
        bool(both) and all(v["created"] <= 0.01 for v in both),
    ]
    if all(checks):
        return REPRODUCED
    return PARTLY if checks[0] else NOT_REPRODUCED


def _filter_measured(m):
    d, c = m["drift"], m["cutoffs"]
    return f"P1 drift before contact on the fixed base from {fmt(d[0])} N s at {c[0]:g} Hz to {fmt(d[-1])} N s at {c[-1]:g} Hz"


def _filter(m):
    fp = [x for x in m["drift"] if not math.isnan(x)]
    if len(fp) > 1 and fp[0] > 1.5 * fp[-1]:
        return REPRODUCED
    return PARTLY if len(fp) > 1 and fp[0] > fp[-1] else NOT_REPRODUCED


CLAIMS: tuple[Claim, ...] = (
    Claim(
        "m1_momentum",
        "M1 keeps 𝒥 = 𝒥(0) during arm motion",
        "Sec. VI-A, Fig. 8 (right)",
        "𝒥 constant until the first contact",
        _drift,
        _m1_momentum,
        "𝒥 is the integrated state: with no wrench it is constant to the last bit, whatever the noise on q, q̇",
    ),
    Claim(
        "p1_momentum",
        "P1 violates 𝒥(0) during arm motion",
        "Sec. VI-A, Fig. 8 (left)",
        "visible drift of 𝒥 before contact",
        _drift,
        _p1_momentum,
        "the filtered, differentiated q̇ lags the true q̈; the size depends on the sensor noise and the filter (see the cut-off sweep)",
    ),
    Claim(
        "p1_twist",
        "P1 underestimates V_b, most in e4, e5",
        "Sec. VI-A, Fig. 9",
        "P1's |V_b| below M1's, mostly in e4, e5",
        _p1_twist_measured,
        _p1_twist,
        "k < 1 means underestimation; with the simulated encoders (2 µrad noise) P1's error is a filter lag of a few per mille, far below the paper's visibly lower curves",
    ),
    Claim(
        "contact_spikes",
        "P1 shows spikes in 𝒥 at contacts, M1 consistent increments",
        "Sec. VI-A, Fig. 8",
        "spikes (P1) against steps (M1)",
        _spikes_measured,
        _spikes,
        "P1's 𝒥 follows M_bq q̈̃ through the 10 Hz filter: a sharp contact accelerates the arm faster than the filter, so 𝒥 overshoots and comes back; smooth pushes are slower than the filter and show no spike. M1's residual deviation is the F/T sensor's one-period delay",
    ),
    Claim(
        "p0_drift",
        "P0 drifts from residual torques in τ̂ (~0.1 N m at rest from gravity-compensation error)",
        "Sec. VI, baseline P0",
        "non-physical spacecraft motion at rest",
        _p0_measured,
        _p0,
        "the drift rate follows the residual τ̂ the OBSW applies to hold the real arm. Removing only the 0.3 % gravity-scale error does not remove the residual: the mass and centre-of-mass errors also miscompensate gravity (here the two partly cancel, so the residual grows); only an exact facility removes it",
    ),
    Claim(
        "m3_momentum",
        "M3: 𝒥 → 0 before contact, violated by P1",
        "Sec. VI-B1, Fig. 11 (insets)",
        "M3 keeps 𝒥̃ ≈ 0, P1 does not",
        _m3_measured,
        _m3,
        "the simulated spacecraft's 𝒥 is exactly constant under M3 and not under P1, but the 𝒥̃ measured on the facility is dominated by the vehicle's servo lag and its 10 Hz twist filter, which are the same for both methods",
    ),
    Claim(
        "p1_contact",
        "P1 keeps contact longer and gains ~2× the momentum of M3",
        "Sec. VI-B1, Fig. 11",
        "duration P1 > M3; momentum P1 / M3 ≈ 2",
        _p1_contact_measured,
        _p1_contact,
        "P1's state error before contact is negligible next to the contact impulse with the simulated sensors, so the contacts coincide (see Sec. 2 and the cut-off sweep)",
    ),
    Claim(
        "scenario2",
        "Scenario 2: fully-actuated OBSW, multiple contacts, 𝒥 → 0 by force balance of F̂_b and J_bᵀF_e",
        "Sec. VI-B2, Fig. 12",
        "several contacts; 𝒥 → 0 after t > 50 s",
        _s2_measured,
        _s2,
        "the spacecraft controller and the contact reach a static balance; the time scale differs from the paper's (different gains, client and first contact time)",
    ),
    Claim(
        "theorem1",
        "Theorem 1: a fixed-base OGFM with a different arm reproduces (q, q̇) of the orbital robot",
        "Sec. V-A, Theorem 1, eq. (13)",
        "identical joint trajectories for any OGFM arm",
        _t1_measured,
        _t1,
        "with the OGFM's model known the different arm adds no error beyond the 1 kHz discretization; unknown model errors are not covered by the theorem and show up as joint errors",
    ),
    Claim(
        "theorem2",
        "Theorem 2: the vehicle-manipulator reproduces (g_b, μ) of the orbital robot",
        "Sec. V-A, Theorem 2, eq. (14)",
        "g_b and μ identical for any vehicle",
        _t2_measured,
        _t2,
        "μ is matched, but g_b only when Ā_l = Â_l (docs/method.md, § Why the pose matches only for equal connections); the general inverse-dynamics map closes the gap up to a first-order discretization error",
    ),
    Claim(
        "m2_limit",
        "Stated limit: M2 rejects errors (e.g. gravity compensation) poorly",
        "Sec. VI (introduction)",
        "low disturbance rejection",
        _m2_measured,
        _m2,
        "M2 has no feedback on the vehicle pose: every residual torque accelerates the simulated spacecraft",
    ),
    Claim(
        "delays",
        "Future work: delays in the force loop degrade HLS fidelity",
        "Sec. VI-C",
        "stated, not measured",
        _delays_measured,
        _delays,
        "the fixed-base facility closes the OBSW's joint loop through the real arm, and its fastest mode (the oscillation reported in Sec. 5) loses its margin with one more period of delay; on the admittance vehicle the delays only shift the momentum exchanged in the contact by about a per cent",
    ),
    Claim(
        "open_problem",
        "Open problem: an HLS that stays stable and faithful with the facility's delays in the force loop and in contact (orbhls's delay compensation)",
        "Sec. VI-C",
        "named as future work",
        _open_measured,
        _open,
        "the predictor replays the accelerations the HLS commanded over the known loop delay, and M3 sends its set-points ahead by the vehicle's; the passivity observer at the port to the vehicle dissipates what the lag still creates (the rule: every loop delay completes, the joint error at 5 ms at most twice that at 1 ms, the contact momentum within 2 % up to 5 ms, the stiff client's restitution within 10 % and its created energy within 1 %)",
    ),
    Claim(
        "p1_filter",
        "P1's non-physical momentum comes from differentiating and filtering q̇ (10 Hz)",
        "Sec. VI (baseline P1), VI-C",
        "filter dynamics inject momentum",
        _filter_measured,
        _filter,
        "a lower cut-off lags q̈̃ more and injects more momentum; M1/M3 are independent of it",
    ),
)
