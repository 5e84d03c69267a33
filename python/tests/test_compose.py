"""``Model.orbital``: an arm mounted on a spacecraft body, against Pinocchio.

The reference is built in Pinocchio by hand: a free-flyer joint carrying the spacecraft's
inertia, the arm appended at the mount by ``pin.appendModel`` (which merges the arm's root
link, Pinocchio's universe body of the fixed-base arm, into the spacecraft body, as ours
does). Configurations as in ``test_pinocchio.py``: Pinocchio's ``q = [xyz, quat xyzw, q_arm]``
and ``v = [v, w, qdot]`` in the base frame, ours ``q_arm`` and ``base_pose`` (4x4).
"""

import json
import tomllib

import numpy as np
import orbhls
import pytest
from conftest import ASSETS, LWR4, ORBITAL_LWR4, TOOL, rel_close, symmetrized

pin = pytest.importorskip(
    "pinocchio",
    reason="the cross-check needs Pinocchio (pip install pin)",
)

N_STATES = 10
GRAVITY = np.array([0.0, 0.0, -9.81])

# The spacecraft of assets/orbital_lwr4.urdf (its link ``spacecraft``).
MASS = 105.0
COM = np.array([0.0, 0.0, -0.6])
INERTIA = np.diag([47.5, 34.9, 46.2])


def rot(axis_angle):
    return pin.exp3(np.asarray(axis_angle, float))


def a_mount():
    """A mount with a rotation and an offset."""
    m = np.eye(4)
    m[:3, :3] = rot([0.4, -0.7, 1.1])
    m[:3, 3] = [0.2, -0.15, 0.35]
    return m


def a_spacecraft():
    """A spacecraft with a general centre of mass and inertia tensor (non-diagonal)."""
    r = rot([0.3, 0.2, -0.5])
    return 80.0, np.array([0.1, -0.05, -0.4]), r @ np.diag([30.0, 25.0, 35.0]) @ r.T


def pin_composed(mass, com, inertia, mount):
    """Pinocchio's free flyer with the spacecraft body and the LWR-4 appended at ``mount``."""
    sc = pin.Model()
    root = sc.addJoint(0, pin.JointModelFreeFlyer(), pin.SE3.Identity(), "root")
    sc.appendBodyToJoint(root, pin.Inertia(mass, com, inertia), pin.SE3.Identity())
    fid = sc.addBodyFrame("spacecraft", root, pin.SE3.Identity(), 0)
    arm = pin.buildModelFromUrdf(str(LWR4))
    model = pin.appendModel(sc, arm, fid, pin.SE3(mount[:3, :3], mount[:3, 3]))
    model.gravity = pin.Motion(np.concatenate([GRAVITY, np.zeros(3)]))
    return model


def full_crba(model, data, q):
    return symmetrized(pin.crba(model, data, q))


def compare(ours, model, rng):
    data = model.createData()
    fid = model.getFrameId(TOOL)
    assert (model.nq, model.nv) == (7 + ours.nq, ours.nv)
    assert [model.names[i] for i in range(2, model.njoints)] == ours.joint_names
    for k in range(N_STATES):
        quat = rng.standard_normal(4)
        quat /= np.linalg.norm(quat)
        q_arm = rng.uniform(0.9 * ours.lower, 0.9 * ours.upper)
        q_pin = np.concatenate([rng.uniform(-1, 1, 3), quat, q_arm])
        base = pin.XYZQUATToSE3(q_pin[:7]).homogeneous
        v = np.concatenate([rng.uniform(-0.5, 0.5, 6), rng.uniform(-1, 1, ours.nq)])
        a, tau = rng.uniform(-2, 2, ours.nv), rng.uniform(-10, 10, ours.nv)
        m = full_crba(model, data, q_pin)
        rel_close(ours.crba(q_arm), m, f"crba #{k}")
        rel_close(
            ours.rnea(q_arm, v, a, base_pose=base), pin.rnea(model, data, q_pin, v, a), f"rnea #{k}"
        )
        rel_close(
            ours.aba(q_arm, v, tau, base_pose=base),
            pin.aba(model, data, q_pin, v, tau),
            f"aba #{k}",
        )
        j = pin.computeFrameJacobian(model, data, q_pin, fid, pin.LOCAL)
        rel_close(ours.frame_jacobian(q_arm, TOOL), j, f"frame_jacobian #{k}")
        pin.framesForwardKinematics(model, data, q_pin)
        rel_close(
            ours.frame_pose(q_arm, TOOL, base_pose=base), data.oMf[fid].homogeneous, f"pose #{k}"
        )
        rel_close(ours.momentum(q_arm, v), (m @ v)[:6], f"momentum #{k}")
        pin.computeCentroidalMomentum(model, data, q_pin, v)
        # Pinocchio's centroidal momentum is in world axes at the centre of mass: ours, the
        # momentum at {B} in {B}, moved there.
        h = ours.momentum(q_arm, v)
        rb, pb = base[:3, :3], base[:3, 3]
        lin_w, ang_w = rb @ h[:3], rb @ h[3:]
        c = data.com[0]
        ang_c = ang_w + np.cross(pb - c, lin_w)
        rel_close(np.concatenate([lin_w, ang_c]), data.hg.vector, f"centroidal momentum #{k}")


def test_identity_mount_is_orbital_lwr4_in_pinocchio(rng):
    ours = orbhls.Model.orbital(LWR4, MASS, COM, INERTIA, gravity=GRAVITY)
    assert ours.is_floating and (ours.nq, ours.nv) == (7, 13)
    ref = pin.buildModelFromUrdf(str(ORBITAL_LWR4), pin.JointModelFreeFlyer())
    ref.gravity = pin.Motion(np.concatenate([GRAVITY, np.zeros(3)]))
    compare(ours, ref, rng)
    compare(ours, pin_composed(MASS, COM, INERTIA, np.eye(4)), rng)
    urdf = orbhls.Model.from_urdf(ORBITAL_LWR4, floating_base=True)
    assert ours.frame_names == urdf.frame_names
    q = rng.uniform(-1, 1, 7)
    np.testing.assert_allclose(ours.crba(q), urdf.crba(q), rtol=0, atol=1e-12 * 105)


def test_rotated_mount_and_general_spacecraft_against_pinocchio(rng):
    mass, com, inertia = a_spacecraft()
    mount = a_mount()
    ours = orbhls.Model.orbital(LWR4, mass, com, inertia, mount=mount, gravity=GRAVITY)
    compare(ours, pin_composed(mass, com, inertia, mount), rng)
    arm = orbhls.Model.from_urdf(LWR4)
    assert abs(ours.total_mass - (mass + arm.total_mass)) <= 1e-12 * ours.total_mass
    # Gravity is zero unless given; the arm's root link sits at the mount.
    free = orbhls.Model.orbital(LWR4, mass, com, inertia, mount=mount)
    np.testing.assert_array_equal(free.gravity, np.zeros(3))
    rel_close(free.frame_pose(np.zeros(7), "link_0"), mount, "root link at the mount")
    named = orbhls.Model.orbital(LWR4, mass, com, inertia, spacecraft_link="bus")
    assert named.frame_names[0] == "bus"


GOOD = {"mass": MASS, "com": COM, "inertia": INERTIA}


@pytest.mark.parametrize(
    ("arg", "value", "error", "match"),
    [
        ("mass", -1.0, orbhls.OrbhlsError, r"spacecraft mass: must be finite and positive"),
        ("mass", 0.0, orbhls.OrbhlsError, r"spacecraft mass: must be finite and positive"),
        ("mass", float("nan"), orbhls.OrbhlsError, r"spacecraft mass: .*got NaN"),
        ("mass", "heavy", TypeError, r"^mass: expected a real number"),
        ("com", [0.0, np.nan, 0.0], ValueError, r"^com: non-finite value nan at index 1"),
        ("com", np.zeros(4), ValueError, r"^com: expected shape \(3,\), got \(4,\)"),
        ("inertia", np.diag([47.5, -34.9, 46.2]), orbhls.OrbhlsError, r"inertia.*positive def"),
        ("inertia", INERTIA + np.triu(np.ones((3, 3)), 1), orbhls.OrbhlsError, r"inertia.*symm"),
        ("inertia", np.diag([1.0, 1.0, 3.0]), orbhls.OrbhlsError, r"inertia.*triangle"),
        (
            "inertia",
            np.diag([1.0, np.nan, 1.0]),
            ValueError,
            r"^inertia: non-finite value nan at index \(1, 1\)",
        ),
        ("inertia", np.ones(3), ValueError, r"^inertia: expected shape \(3, 3\), got \(3,\)"),
        ("inertia", "diag", TypeError, r"^inertia: expected an array of real numbers"),
        ("mount", np.eye(3), ValueError, r"^mount: expected shape \(4, 4\), got \(3, 3\)"),
        ("mount", np.diag([1.0, 1.0, -1.0, 1.0]), ValueError, r"^mount: expected a 4x4 homog"),
        ("mount", np.full((4, 4), np.nan), ValueError, r"^mount: non-finite value"),
        ("gravity", [0.0, 0.0], ValueError, r"^gravity: expected shape \(3,\)"),
        ("spacecraft_link", "link_3", orbhls.OrbhlsError, r"duplicate name 'link_3'"),
        ("arm_urdf", "/nonexistent/arm.urdf", orbhls.OrbhlsError, r"cannot read URDF"),
    ],
)
def test_bad_arguments_are_named(arg, value, error, match):
    kwargs = {**GOOD, arg: value}
    path = kwargs.pop("arm_urdf", LWR4)
    with pytest.raises(error, match=match):
        orbhls.Model.orbital(path, **kwargs)


def test_mount_rotation_checked_to_1e_9():
    # A rotation off by 1e-7 passes the 1e-6 check of every pose argument, not the mount's.
    mount = np.eye(4)
    mount[0, 0] += 1e-7
    with pytest.raises(orbhls.OrbhlsError, match=r"spacecraft mount: rotation is not"):
        orbhls.Model.orbital(LWR4, MASS, COM, INERTIA, mount=mount)


def test_scenario_dict_composes_the_orbital_robot():

    with open(ASSETS / "scenarios" / "scenario1_lwr4.toml", "rb") as f:
        cfg = tomllib.load(f)
    cfg["duration"] = 1.0
    cfg["orbital"]["urdf"] = str(ORBITAL_LWR4)
    cfg["facility"]["arm_urdf"] = str(LWR4)
    want = orbhls.Scenario.from_dict(cfg).run("m1")["summary"]
    parts = {k: v for k, v in cfg["orbital"].items() if k != "urdf"}
    parts.update(arm_urdf=str(LWR4), mass=MASS, com=COM, inertia=INERTIA)
    got = orbhls.Scenario.from_dict({**cfg, "orbital": parts}).run("m1")["summary"]
    for s in (want, got):
        s.pop("timing")
        s.pop("wall_time_s")
    # As JSON text: equal NaN entries compare equal.
    assert json.dumps(got, sort_keys=True) == json.dumps(want, sort_keys=True)
    bad = {**parts, "mass": -1.0}
    with pytest.raises(orbhls.OrbhlsError, match=r"^scenario dict: `orbital.mass` is invalid"):
        orbhls.Scenario.from_dict({**cfg, "orbital": bad})
    both = {**parts, "urdf": str(ORBITAL_LWR4)}
    with pytest.raises(orbhls.OrbhlsError, match=r"`orbital.urdf` and `orbital.arm_urdf`"):
        orbhls.Scenario.from_dict({**cfg, "orbital": both})
