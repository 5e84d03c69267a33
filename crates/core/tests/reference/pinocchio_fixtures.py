"""Reference fixtures for the rigid-body dynamics of the KUKA LWR-4 models, from Pinocchio.

Writes ``crates/core/tests/fixtures/pinocchio_lwr4.json`` with random states and the quantities an
independent rigid-body library computes for them, for the Rust tests to compare against.

Run from the repository root (the paths are resolved relative to this file, so any working
directory works):

    python crates/core/tests/reference/pinocchio_fixtures.py

Needs the pip packages ``pin`` (Pinocchio, written against 4.1) and ``numpy``.

Models and conventions
----------------------
* ``fixed``: ``assets/lwr4.urdf``, fixed base (link_0 is the world frame), nq = nv = 7.
* ``floating``: ``assets/orbital_lwr4.urdf`` with a free-flyer root joint. Pinocchio's
  configuration is ``[x, y, z, qx, qy, qz, qw, q_arm(7)]`` and its velocity
  ``[v_lin, w, qdot(7)]`` with the base twist in the base (body) frame, linear first: this is
  the project's convention ``V = [V_b; qdot]``. The first six entries of ``tau`` are the base
  wrench ``[f; n]`` in the base frame. The fixture stores the base pose as a 4x4 homogeneous
  matrix ``base_pose`` and only the arm angles as ``q``.
* Gravity is (0, 0, -9.81) m/s^2 in the world frame for both models.
* Twists and Jacobian rows are linear first, in the frame named ``tool`` (LOCAL = body frame).
* ``potential`` is Pinocchio's ``computePotentialEnergy`` (zero at z = 0 of the world). In the
  ``fixed`` case Pinocchio attaches the root link's (link_0's) inertia to its "universe" body
  and leaves it out of the sum, so the value lacks the constant m_0 g z_c0 = 0.57264 J of
  link_0. In the ``floating`` case link_0 is merged with the spacecraft into the base body and
  the value is the whole robot's: m_total g z_com.
* Matrices are written as lists of rows; floats with full double precision.

Random states come from ``numpy.random.default_rng(20261213)``, drawn first for all the
``fixed`` states and then for all the ``floating`` states, in the order the code draws them.
The script asserts a set of identities (symmetry and positive definiteness of M, the
round trip aba(rnea(a)) = a, M a + nle = rnea, the momentum at the base against two other
Pinocchio routes, ...) and fails loudly if any of them does not hold.
"""

import json
import os
import sys

import numpy as np
import pinocchio as pin

SEED = 20261213
N_STATES = 10
GRAVITY = np.array([0.0, 0.0, -9.81])
LIMIT_SCALE = 0.9
TOOL_FRAME = "tool"

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", "..", ".."))
FIXED_URDF = os.path.join(ROOT, "assets", "lwr4.urdf")
FLOATING_URDF = os.path.join(ROOT, "assets", "orbital_lwr4.urdf")
OUTPUT = os.path.join(ROOT, "crates", "core", "tests", "fixtures", "pinocchio_lwr4.json")
SCRIPT_REL = "crates/core/tests/reference/pinocchio_fixtures.py"


def check(cond, what):
    if not cond:
        raise AssertionError(what)


def close(a, b, tol, what):
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    err = float(np.max(np.abs(a - b))) if a.size else 0.0
    check(err <= tol, f"{what}: max abs error {err:.3e} > {tol:.1e}")


def rows(m):
    return np.asarray(m, dtype=float).tolist()


def set_gravity(model):
    model.gravity = pin.Motion(np.concatenate([GRAVITY, np.zeros(3)]))


def arm_joint_names(model):
    # Joint 0 is Pinocchio's "universe" placeholder; skip it.
    return [model.names[i] for i in range(1, model.njoints) if model.joints[i].nv == 1]


def symmetric_crba(model, data, q):
    m = pin.crba(model, data, q)
    return np.triu(m) + np.triu(m, 1).T


def check_spd(m, what):
    close(m, m.T, 0.0, f"{what} symmetric")
    np.linalg.cholesky(m)  # raises LinAlgError if not positive definite
    check(np.min(np.linalg.eigvalsh(m)) > 0.0, f"{what} positive definite")


def random_arm_q(rng, model, idx):
    lo = model.lowerPositionLimit[idx:idx + 7]
    hi = model.upperPositionLimit[idx:idx + 7]
    check(np.all(np.isfinite(lo)) and np.all(np.isfinite(hi)), "finite arm limits")
    return rng.uniform(LIMIT_SCALE * lo, LIMIT_SCALE * hi)


def common_quantities(model, data, q, v, a, tau, fid):
    """Quantities shared by both cases; also asserts the generic identities."""
    m = symmetric_crba(model, data, q)
    check_spd(m, "M")
    rnea = pin.rnea(model, data, q, v, a).copy()
    nle = pin.nonLinearEffects(model, data, q, v).copy()
    grav = pin.computeGeneralizedGravity(model, data, q).copy()
    aba = pin.aba(model, data, q, v, tau).copy()

    close(m @ a + nle, rnea, 1e-9, "M a + nle = rnea")
    close(pin.rnea(model, data, q, np.zeros(model.nv), np.zeros(model.nv)), grav, 1e-12,
          "rnea(q, 0, 0) = gravity")
    close(pin.aba(model, data, q, v, rnea), a, 1e-9, "aba(rnea(a)) = a")
    close(m @ aba + nle, tau, 1e-9, "M aba + nle = tau")

    pin.framesForwardKinematics(model, data, q)
    tool_pose = data.oMf[fid].homogeneous.copy()
    jac = pin.computeFrameJacobian(model, data, q, fid, pin.LOCAL).copy()
    check(jac.shape == (6, model.nv), "tool Jacobian shape")

    pin.forwardKinematics(model, data, q, v)
    pin.updateFramePlacements(model, data)
    twist = pin.getFrameVelocity(model, data, fid, pin.LOCAL).vector.copy()
    close(jac @ v, twist, 1e-12, "tool twist = J v")

    kinetic = float(pin.computeKineticEnergy(model, data, q, v))
    close(kinetic, 0.5 * v @ m @ v, 1e-10, "kinetic = v'Mv/2")
    potential = float(pin.computePotentialEnergy(model, data, q))

    return {
        "M": rows(m),
        "rnea": rnea.tolist(),
        "nle": nle.tolist(),
        "gravity": grav.tolist(),
        "aba": aba.tolist(),
        "tool_pose": rows(tool_pose),
        "tool_jacobian": rows(jac),
        "tool_twist": twist.tolist(),
        "kinetic": kinetic,
        "potential": potential,
    }, m


def fixed_case(rng, model):
    data = model.createData()
    fid = model.getFrameId(TOOL_FRAME)
    states = []
    for _ in range(N_STATES):
        q = random_arm_q(rng, model, 0)
        v = rng.uniform(-1.0, 1.0, model.nv)
        a = rng.uniform(-2.0, 2.0, model.nv)
        tau = rng.uniform(-10.0, 10.0, model.nv)
        out, _ = common_quantities(model, data, q, v, a, tau, fid)
        states.append({"q": q.tolist(), "v": v.tolist(), "a": a.tolist(), "tau": tau.tolist(),
                       **out})
    return states


def momentum_by_bodies(model, data, q, v):
    """Spatial momentum at the base, in the base frame, summed body by body."""
    pin.forwardKinematics(model, data, q, v)
    b_m_o = data.oMi[1].inverse()
    total = np.zeros(6)
    for i in range(1, model.njoints):
        h_i = model.inertias[i] * data.v[i]  # momentum of body i in its own frame
        total += (b_m_o * data.oMi[i]).act(h_i).vector
    return total


def momentum_from_centroidal(model, data, q, v, base_pose):
    """Pinocchio's centroidal momentum (world axes, at the CoM) moved to {B}, in {B}."""
    hg = pin.computeCentroidalMomentum(model, data, q, v)
    com = data.com[0].copy()
    o_m_g = pin.SE3(np.eye(3), com)  # frame at the CoM with world axes
    return (base_pose.inverse() * o_m_g).act(hg).vector


def floating_case(rng, model, fixed_model):
    data = model.createData()
    fixed_data = fixed_model.createData()
    fid = model.getFrameId(TOOL_FRAME)
    check(model.joints[1].shortname() == "JointModelFreeFlyer", "root joint is a free flyer")
    check(model.nq == 14 and model.nv == 13, "floating nq = 14, nv = 13")
    idx_arm = model.joints[2].idx_q
    check(idx_arm == 7 and model.joints[2].idx_v == 6, "arm coordinates after the base")
    states = []
    for _ in range(N_STATES):
        pos = rng.uniform(-1.0, 1.0, 3)
        quat = rng.standard_normal(4)
        quat /= np.linalg.norm(quat)  # (x, y, z, w), uniform on the unit sphere
        q_arm = random_arm_q(rng, model, idx_arm)
        v = np.concatenate([rng.uniform(-0.5, 0.5, 6), rng.uniform(-1.0, 1.0, 7)])
        a = rng.uniform(-2.0, 2.0, model.nv)
        tau = rng.uniform(-10.0, 10.0, model.nv)
        q = np.concatenate([pos, quat, q_arm])

        out, m = common_quantities(model, data, q, v, a, tau, fid)

        pin.forwardKinematics(model, data, q)
        base = data.oMi[1].copy()
        base_pose = base.homogeneous.copy()
        close(base_pose[:3, 3], pos, 1e-15, "base position")
        close(base.rotation, pin.Quaternion(quat[3], *quat[:3]).toRotationMatrix(), 1e-15,
              "base rotation")

        momentum = (m @ v)[:6]
        close(momentum_by_bodies(model, data, q, v), momentum, 1e-10,
              "momentum at {B}: M v vs sum over bodies")
        close(momentum_from_centroidal(model, data, q, v, base), momentum, 1e-10,
              "momentum at {B}: M v vs centroidal momentum")

        m_b = m[:6, :6]
        m_bq = m[:6, 6:]
        m_q = m[6:, 6:]
        a_l = np.linalg.solve(m_b, m_bq)
        lambda_q = m_q - m_bq.T @ a_l
        check_spd(m_b, "M_b")
        lam_sym = 0.5 * (lambda_q + lambda_q.T)
        close(lambda_q, lam_sym, 1e-12, "Lambda_q symmetric")
        check_spd(lam_sym, "Lambda_q")
        close(m_q, symmetric_crba(fixed_model, fixed_data, q_arm), 1e-12,
              "M_q = fixed-base joint-space inertia")

        states.append({
            "base_pose": rows(base_pose),
            "q": q_arm.tolist(),
            "v": v.tolist(),
            "a": a.tolist(),
            "tau": tau.tolist(),
            **{k: out[k] for k in ("M", "rnea", "nle", "gravity", "aba", "tool_pose",
                                   "tool_jacobian", "tool_twist")},
            "momentum": momentum.tolist(),
            "kinetic": out["kinetic"],
            "potential": out["potential"],
            "M_b": rows(m_b),
            "A_l": rows(a_l),
            "Lambda_q": rows(lambda_q),
        })
    return states


def main():
    fixed_model = pin.buildModelFromUrdf(FIXED_URDF)
    floating_model = pin.buildModelFromUrdf(FLOATING_URDF, pin.JointModelFreeFlyer())
    for model in (fixed_model, floating_model):
        set_gravity(model)
        check(len(arm_joint_names(model)) == 7, "seven revolute joints")

    rng = np.random.default_rng(SEED)
    fixed = fixed_case(rng, fixed_model)
    floating = floating_case(rng, floating_model, fixed_model)

    doc = {
        "generator": f"pinocchio {pin.__version__}, {SCRIPT_REL}",
        "joint_names": {
            "fixed": arm_joint_names(fixed_model),
            "floating": arm_joint_names(floating_model),
        },
        "cases": {"fixed": fixed, "floating": floating},
    }
    os.makedirs(os.path.dirname(OUTPUT), exist_ok=True)
    with open(OUTPUT, "w") as f:
        json.dump(doc, f, indent=1)
        f.write("\n")

    print(f"wrote {os.path.relpath(OUTPUT, ROOT)}: {len(fixed)} fixed + {len(floating)} "
          f"floating states (pinocchio {pin.__version__})")
    for name, model in (("fixed", fixed_model), ("floating", floating_model)):
        print(f"  {name}: nq={model.nq} nv={model.nv} joints={list(model.names)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
