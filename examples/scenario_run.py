"""Scenario 1 on the simulated fixed-base LWR-4 from Python: M1 against the P1 baseline, then
M1 with your own OBSW as a Python function, and an MCAP log to open in Foxglove.

The scenario (assets/scenarios/scenario1_lwr4.toml) moves the arm of the 105 kg orbital robot
between two configurations, then pushes its end-effector twice. M1 keeps the momentum map
constant until the first push; P1, built on differentiated joint velocities, lets it drift.

    python examples/scenario_run.py [out.png] [run.mcap]   (default scenario_momentum.png;
                                                            the log only when named)
"""

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import orbhls  # noqa: E402

ASSETS = Path(__file__).resolve().parents[1] / "assets"
Q_GOAL = np.array([-0.4, 0.9, 0.3, -0.6, -0.5, 0.3, 0.6])


def make_obsw(model, bandwidth_hz=2.0, damping=1.0):
    """Your on-board software: a joint PD to Q_GOAL shaped by the orbital robot's reduced
    inertia, the spacecraft free-floating. Stateless, so one function serves both the HLS run
    and the reference run (``state["run"]`` tells them apart)."""
    w = 2.0 * np.pi * bandwidth_hz

    def obsw(t, state):
        q, qd = state["q"], state["qd"]
        tau_hat = model.reduced_inertia(q) @ (w * w * (Q_GOAL - q) - 2.0 * damping * w * qd)
        return np.zeros(6), tau_hat

    return obsw


def drift_before_contact(result):
    first = result["summary"]["contact"]["first_s"]
    free = result["t"] < (first if first is not None else np.inf)
    return np.abs(result["momentum"][free] - result["momentum"][0]).max()


def main(out, log):
    scenario = orbhls.Scenario.from_toml(ASSETS / "scenarios" / "scenario1_lwr4.toml")
    print(f"{scenario.name}: {scenario.steps} steps of {scenario.dt} s, methods {scenario.methods}")
    runs = {m: scenario.run(m) for m in ("m1", "p1")}
    orbital = orbhls.Model.from_urdf(ASSETS / "orbital_lwr4.urdf", floating_base=True)
    runs["m1, Python OBSW"] = scenario.run("m1", obsw=make_obsw(orbital), log=log)
    for name, r in runs.items():
        s = r["summary"]
        print(f"{name:16s} momentum drift before contact {drift_before_contact(r):.1e}, "
              f"q error vs reference {s['tracking_error']['q_max']:.1e} rad, "
              f"HLS step median {s['timing']['step_median_us']:.1f} us")
    if log is not None:
        print(f"wrote {log} (about 9 kB per control period)")

    fig, axes = plt.subplots(len(runs), 1, sharex=True, figsize=(7, 7))
    for ax, (name, r) in zip(axes, runs.items()):
        for i, label in enumerate(["p_x", "p_y", "p_z", "L_x", "L_y", "L_z"]):
            ax.plot(r["t"], r["momentum"][:, i], label=label)
        ax.plot(r["t"], r["ref_momentum"][:, 0], "k:", lw=0.8, label="reference p_x")
        ax.set_ylabel("N s, N m s")
        ax.set_title(name, fontsize="medium")
    axes[0].legend(ncol=7, fontsize="x-small")
    axes[-1].set_xlabel("t (s)")
    fig.suptitle("Momentum map of the orbital robot on the simulated facility")
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    print(f"wrote {out}")
    m1_drifts = [drift_before_contact(runs[k]) for k in ("m1", "m1, Python OBSW")]
    return 0 if max(m1_drifts) < 1e-9 else 1


if __name__ == "__main__":
    out = sys.argv[1] if len(sys.argv) > 1 else "scenario_momentum.png"
    log = sys.argv[2] if len(sys.argv) > 2 else None
    sys.exit(main(out, log))
