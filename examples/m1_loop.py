"""An HLS loop in Python: your own OBSW, M1 on a (simulated) fixed-base LWR-4.

The facility arm is simulated here with Model.aba at 1 kHz (semi-implicit Euler); on real
hardware, measure (q, qd) and send the torques of M1.step instead. The OBSW is a joint-space
PD of the free-floating orbital robot (105 kg spacecraft carrying the arm). The momentum map
stays constant while the arm moves and the spacecraft reacts; it is plotted to a PNG.

    python examples/m1_loop.py [out.png]     (default m1_momentum.png)
"""

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import orbhls  # noqa: E402

ASSETS = Path(__file__).resolve().parents[1] / "assets"
DT, STEPS = 1e-3, 2000
Q_REF = np.array([0.6, 0.9, -0.4, -0.7, 0.5, 1.2, -0.3])
INERTIA = np.array([1.0, 1.5, 0.35, 0.4, 8e-3, 4e-3, 1e-4])  # ~ diagonal of the arm inertia


def obsw(state):
    """The user's on-board software: joints to Q_REF, spacecraft free-floating."""
    tau_hat = INERTIA * (60.0 * (Q_REF - state["q"]) - 15.0 * state["qd"])
    return tau_hat, np.zeros(6)


def main(out):
    orbital = orbhls.Model.from_urdf(ASSETS / "orbital_lwr4.urdf", floating_base=True)
    facility = orbhls.Model.from_urdf(ASSETS / "lwr4.urdf")
    hls = orbhls.M1(orbital, facility, "tool")

    q, qd = np.array([0.0, 0.5, 0.0, -1.2, 0.0, 0.8, 0.0]), np.zeros(7)
    hls.reset(q, qd, base_twist=[0.01, 0.0, 0.0, 0.0, 0.0, 0.02])  # a slowly drifting bus
    t, momentum, position = [], [], []
    for k in range(STEPS):
        state = hls.observe(q, qd)  # F/T reading would go in f_e=...
        tau_hat, f_b_hat = obsw(state)
        tau = hls.step(q, qd, tau_hat, f_b_hat=f_b_hat, dt=DT)
        t.append(k * DT)
        momentum.append(state["momentum"])
        position.append(state["base_pose"][:3, 3])
        qdd = facility.aba(q, qd, tau)  # the facility arm under the commanded torques
        qd = qd + DT * qdd
        q = q + DT * qd

    momentum, position = np.array(momentum), np.array(position)
    drift = np.max(np.abs(momentum - momentum[0]))
    print(f"joint error {np.max(np.abs(q - Q_REF)):.3f} rad, "
          f"spacecraft moved {np.linalg.norm(position[-1] - position[0]):.4f} m, "
          f"momentum map drift {drift:.1e}")

    fig, (ax1, ax2) = plt.subplots(2, 1, sharex=True, figsize=(7, 5))
    for i, name in enumerate(["p_x", "p_y", "p_z", "L_x", "L_y", "L_z"]):
        ax1.plot(t, momentum[:, i], label=name)
    ax1.set_ylabel("momentum map (N s, N m s)")
    ax1.legend(ncol=6, fontsize="small")
    for i, name in enumerate("xyz"):
        ax2.plot(t, position[:, i] - position[0, i], label=name)
    ax2.set_ylabel("spacecraft position (m)")
    ax2.set_xlabel("t (s)")
    ax2.legend(ncol=3, fontsize="small")
    fig.suptitle("M1 on the LWR-4: momentum map during arm motion")
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    print(f"wrote {out}")
    return 0 if drift < 1e-9 else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "m1_momentum.png"))
