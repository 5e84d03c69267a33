"""orbhls.Model: loading, properties, the rigid-body algorithms and their identities."""

import os

import numpy as np
import orbhls
import pytest
from conftest import LWR4, ORBITAL_LWR4, TOOL, exp_se3, random_pose, random_q

JOINTS = [f"joint_{i}" for i in range(7)]


def close(a, b, rtol=1e-10):
    a, b = np.asarray(a, float), np.asarray(b, float)
    assert a.shape == b.shape, (a.shape, b.shape)
    scale = max(1.0, float(np.max(np.abs(b))) if b.size else 1.0)
    err = float(np.max(np.abs(a - b))) if a.size else 0.0
    assert err <= rtol * scale, f"max abs error {err:.3e} > {rtol:.1e} x {scale:.3e}"


# --- loading and properties ------------------------------------------------------------------


def test_package_exports():
    for name in ("Model", "Hls", "M1", "M2", "M3", "P0", "P1", "OrbhlsError"):
        assert name in orbhls.__all__
        assert hasattr(orbhls, name)
    assert isinstance(orbhls.__version__, str) and orbhls.__version__
    assert issubclass(orbhls.OrbhlsError, ValueError)


def test_fixed_model_properties(fixed):
    assert fixed.name == "kuka_lwr4"
    assert not fixed.is_floating
    assert fixed.nq == 7 and fixed.nv == 7
    assert fixed.joint_names == JOINTS
    assert fixed.frame_names == [f"link_{i}" for i in range(8)] + ["tool"]
    close(fixed.gravity, [0.0, 0.0, -9.81])
    deg = np.pi / 180.0
    close(fixed.upper, 170 * deg * np.array([1, 120 / 170, 1, 120 / 170, 1, 120 / 170, 1]))
    close(fixed.lower, -fixed.upper)
    close(fixed.effort_limit, [200, 200, 100, 100, 100, 30, 30])
    assert fixed.velocity_limit.shape == (7,) and np.all(fixed.velocity_limit > 0)
    assert fixed.total_mass > 10.0
    assert "kuka_lwr4" in repr(fixed) and "fixed" in repr(fixed)


def test_floating_model_properties(floating):
    assert floating.name == "orbital_lwr4"
    assert floating.is_floating
    assert floating.nq == 7 and floating.nv == 13
    assert floating.joint_names == JOINTS
    assert floating.frame_names[0] == "spacecraft"
    assert set(floating.frame_names) >= {"spacecraft", "link_0", "link_7", "tool"}
    assert "floating" in repr(floating)


def test_from_urdf_accepts_pathlike_and_gravity():
    m = orbhls.Model.from_urdf(os.fspath(LWR4), False, gravity=[0, 0, 0])
    close(m.gravity, [0, 0, 0])
    close(m.gravity_torques(np.zeros(7)), np.zeros(7))
    m = orbhls.Model.from_urdf(ORBITAL_LWR4, floating_base=True, gravity=np.array([1.0, 2.0, 3.0]))
    close(m.gravity, [1, 2, 3])


def test_bad_urdf_path_raises_orbhls_error(tmp_path):
    with pytest.raises(orbhls.OrbhlsError, match="cannot read URDF"):
        orbhls.Model.from_urdf(tmp_path / "missing.urdf")
    bad = tmp_path / "bad.urdf"
    bad.write_text("<robot name='r'><link name='a'/>")
    with pytest.raises(orbhls.OrbhlsError, match="cannot read URDF"):
        orbhls.Model.from_urdf(bad)
    planar = tmp_path / "planar.urdf"
    planar.write_text(
        "<robot name='r'><link name='a'/><link name='b'><inertial><mass value='1'/>"
        "<inertia ixx='1' iyy='1' izz='1' ixy='0' ixz='0' iyz='0'/></inertial></link>"
        "<joint name='j' type='planar'><parent link='a'/><child link='b'/></joint></robot>"
    )
    with pytest.raises(orbhls.OrbhlsError, match="unsupported joint type 'planar'"):
        orbhls.Model.from_urdf(planar)


def test_from_urdf_bad_arguments():
    with pytest.raises(TypeError, match="path"):
        orbhls.Model.from_urdf(3)
    with pytest.raises(TypeError, match="floating_base"):
        orbhls.Model.from_urdf(LWR4, floating_base="yes")
    with pytest.raises(ValueError, match=r"gravity: expected shape \(3,\), got \(2,\)"):
        orbhls.Model.from_urdf(LWR4, gravity=(0.0, 1.0))
    with pytest.raises(ValueError, match="gravity: non-finite"):
        orbhls.Model.from_urdf(LWR4, gravity=(0.0, np.nan, 1.0))


# --- algorithms: shapes and identities -------------------------------------------------------


@pytest.fixture(params=["fixed", "floating"])
def model(request):
    return request.getfixturevalue(request.param)


def state(rng, model):
    q = random_q(rng, model)
    v = rng.uniform(-1, 1, model.nv)
    a = rng.uniform(-2, 2, model.nv)
    tau = rng.uniform(-10, 10, model.nv)
    g = random_pose(rng) if model.is_floating else np.eye(4)
    return q, v, a, tau, g


def test_crba_symmetric_positive_definite(model, rng):
    q, *_ = state(rng, model)
    m = model.crba(q)
    assert m.shape == (model.nv, model.nv) and m.dtype == np.float64
    close(m, m.T, 0.0)
    assert np.min(np.linalg.eigvalsh(m)) > 0.0


def test_rnea_aba_bias_gravity_agree(model, rng):
    for _ in range(3):
        q, v, a, tau, g = state(rng, model)
        m = model.crba(q)
        c = model.bias_forces(q, v)
        grav = model.gravity_torques(q, base_pose=g)
        rnea = model.rnea(q, v, a, base_pose=g)
        assert rnea.shape == (model.nv,)
        close(rnea, m @ a + c + grav, 1e-10)
        close(model.rnea(q, np.zeros(model.nv), np.zeros(model.nv), g), grav, 1e-12)
        close(model.rnea(q, v, np.zeros(model.nv), g) - grav, c, 1e-10)
        acc = model.aba(q, v, tau, base_pose=g)
        assert acc.shape == (model.nv,)
        close(m @ acc + c + grav, tau, 1e-9)
        close(model.aba(q, v, rnea, g), a, 1e-9)


def test_base_pose_defaults_to_identity(model, rng):
    q, v, a, tau, _ = state(rng, model)
    close(model.rnea(q, v, a), model.rnea(q, v, a, np.eye(4)), 0.0)
    close(model.aba(q, v, tau), model.aba(q, v, tau, None), 0.0)
    close(model.gravity_torques(q), model.gravity_torques(q, np.eye(4)), 0.0)
    assert model.potential_energy(q) == model.potential_energy(q, np.eye(4))


def test_floating_gravity_depends_on_base_pose(floating, rng):
    q = random_q(rng, floating)
    g = random_pose(rng)
    g_id = floating.gravity_torques(q)
    g_rot = floating.gravity_torques(q, base_pose=g)
    assert np.max(np.abs(g_id - g_rot)) > 1e-3
    # The base wrench that holds the robot against gravity: total weight along -g, in {B}.
    weight = floating.total_mass * floating.gravity
    close(g_rot[:3], -g[:3, :3].T @ weight, 1e-10)


def test_frame_pose_and_jacobian(model, rng):
    q, v, _, _, g = state(rng, model)
    pose = model.frame_pose(q, TOOL, base_pose=g)
    assert pose.shape == (4, 4)
    close(pose[3], [0, 0, 0, 1], 0.0)
    close(pose[:3, :3].T @ pose[:3, :3], np.eye(3), 1e-12)
    close(model.frame_pose(q, model.frame_names[0], g), g, 1e-12)
    j = model.frame_jacobian(q, TOOL)
    assert j.shape == (6, model.nv)
    # Body twist of the tool by finite differences of its pose along v: g(t)^-1 dg/dt = J v^.
    h = 1e-6
    qv = v[-model.nq :]
    gb_plus = g @ exp_se3(h * v[:6]) if model.is_floating else g
    gb_minus = g @ exp_se3(-h * v[:6]) if model.is_floating else g
    plus = model.frame_pose(q + h * qv, TOOL, gb_plus)
    minus = model.frame_pose(q - h * qv, TOOL, gb_minus)
    dg = np.linalg.inv(pose) @ (plus - minus) / (2 * h)
    twist = np.concatenate([dg[:3, 3], [dg[2, 1], dg[0, 2], dg[1, 0]]])
    close(twist, j @ v, 1e-6)


def test_frame_pose_of_fixed_tool_at_zero(fixed):
    pose = fixed.frame_pose(np.zeros(7), TOOL)
    close(pose[:3, :3], np.eye(3), 0.0)
    close(pose[:3, 3], [0.0, 0.0, 1.1785], 1e-12)


def test_momentum_and_energies(model, rng):
    q, v, _, _, g = state(rng, model)
    m = model.crba(q)
    t = model.kinetic_energy(q, v)
    assert isinstance(t, float)
    close(t, 0.5 * v @ m @ v, 1e-12)
    p = model.momentum(q, v)
    assert p.shape == (6,)
    if model.is_floating:
        close(p, (m @ v)[:6], 1e-12)
    u = model.potential_energy(q, base_pose=g)
    assert isinstance(u, float)
    # dU/dq = g(q) (joint part of the generalized gravity).
    h = 1e-6
    grad = [
        (model.potential_energy(q + h * e, g) - model.potential_energy(q - h * e, g)) / (2 * h)
        for e in np.eye(model.nq)
    ]
    close(grad, model.gravity_torques(q, g)[-model.nq :], 1e-6)


# --- input conversion ----------------------------------------------------------------------


def test_array_likes_are_converted(fixed, rng):
    q = random_q(rng, fixed)
    ref = fixed.rnea(q, np.ones(7), np.zeros(7))
    close(fixed.rnea(list(q), [1] * 7, (0,) * 7), ref, 0.0)
    close(fixed.rnea(q, np.ones(7, dtype=np.int64), np.zeros(7, dtype=np.float32)), ref, 0.0)
    strided = np.zeros((7, 2))
    strided[:, 0] = q
    close(fixed.rnea(strided[:, 0], np.ones(7), np.zeros(7)), ref, 0.0)
    close(fixed.rnea(q.astype(object), [True] * 7, np.zeros(7)), ref, 0.0)
    close(fixed.frame_pose(q, TOOL, base_pose=np.eye(4, dtype=np.int32)), fixed.frame_pose(q, TOOL))
    close(fixed.frame_pose(q, TOOL, base_pose=np.eye(4).tolist()), fixed.frame_pose(q, TOOL))


def test_memory_layouts_keep_the_logical_order(floating, rng):
    q = random_q(rng, floating)
    g = random_pose(rng)
    ref = floating.frame_pose(q, TOOL, base_pose=g)
    close(floating.frame_pose(q, TOOL, base_pose=np.asfortranarray(g)), ref, 0.0)
    close(floating.frame_pose(q, TOOL, base_pose=np.ascontiguousarray(g.T).T), ref, 0.0)
    big = np.zeros((8, 8))
    big[::2, ::2] = g
    close(floating.frame_pose(q, TOOL, base_pose=big[::2, ::2]), ref, 0.0)
    close(floating.frame_pose(q[::-1].copy()[::-1], TOOL, base_pose=g), ref, 0.0)
    v = rng.uniform(-1, 1, 13)
    close(
        floating.rnea(q, v[::-1][::-1], v, g.astype(np.float32).astype(np.float64)),
        floating.rnea(q, v, v, g),
        1e-6,
    )


def test_float32_input_is_cast(fixed, rng):
    q = random_q(rng, fixed).astype(np.float32)
    close(fixed.crba(q), fixed.crba(q.astype(np.float64)), 0.0)


@pytest.mark.parametrize(
    "call, exc, pattern",
    [
        (lambda m, z: m.crba(np.zeros(6)), ValueError, r"q: expected shape \(7,\), got \(6,\)"),
        (
            lambda m, z: m.crba(np.zeros((7, 1))),
            ValueError,
            r"q: expected shape \(7,\), got \(7, 1\)",
        ),
        (lambda m, z: m.crba(1.0), ValueError, r"q: expected shape \(7,\), got \(\)"),
        (lambda m, z: m.crba([0.0] * 8), ValueError, r"q: expected shape \(7,\), got \(8,\)"),
        (lambda m, z: m.rnea(z, z[:3], z), ValueError, r"v: expected shape \(7,\), got \(3,\)"),
        (lambda m, z: m.rnea(z, z, z[:3]), ValueError, r"a: expected shape \(7,\), got \(3,\)"),
        (lambda m, z: m.aba(z, z, z[:3]), ValueError, r"tau: expected shape \(7,\), got \(3,\)"),
        (
            lambda m, z: m.rnea(z, z, z, np.eye(3)),
            ValueError,
            r"base_pose: expected shape \(4, 4\)",
        ),
        (
            lambda m, z: m.rnea(z, z, z, 2 * np.eye(4)),
            ValueError,
            "base_pose: expected a 4x4 homogeneous",
        ),
        (
            lambda m, z: m.rnea(z, z, z, np.ones((4, 4))),
            ValueError,
            "base_pose: expected a 4x4 homogeneous",
        ),
        (lambda m, z: m.rnea(z, z, z, np.diag([1.0, 1.0, -1.0, 1.0])), ValueError, "det R"),
        (
            lambda m, z: m.rnea([np.nan] + [0] * 6, z, z),
            ValueError,
            "q: non-finite value nan at index 0",
        ),
        (
            lambda m, z: m.rnea(z, z, [0] * 6 + [np.inf]),
            ValueError,
            "a: non-finite value inf at index 6",
        ),
        (lambda m, z: m.aba(z, z, np.full(7, np.nan)), ValueError, "tau: non-finite"),
        (
            lambda m, z: m.frame_pose(z, TOOL, np.full((4, 4), np.nan)),
            ValueError,
            r"base_pose: non-finite value nan at index \(0, 0\)",
        ),
        (lambda m, z: m.bias_forces(z, [np.nan] * 7), ValueError, "v: non-finite"),
        (
            lambda m, z: m.momentum(None, z),
            TypeError,
            r"q: expected an array of shape \(7,\), got None",
        ),
        (
            lambda m, z: m.kinetic_energy("abcdefg", z),
            TypeError,
            "q: expected an array of real numbers",
        ),
        (
            lambda m, z: m.kinetic_energy(z, ["a"] * 7),
            TypeError,
            "v: expected an array of real numbers",
        ),
        (lambda m, z: m.potential_energy(z.astype(complex)), TypeError, "q: .*complex128"),
        (lambda m, z: m.gravity_torques({"q": 1}), TypeError, "q:"),
        (lambda m, z: m.gravity_torques([1, 2, [3]]), ValueError, "q: expected an array"),
        (lambda m, z: m.gravity_torques([None] * 7), ValueError, "q: non-finite"),
        (lambda m, z: m.frame_pose(z, 3), TypeError, "frame: expected a str, got int"),
        (lambda m, z: m.frame_jacobian(z, None), TypeError, "frame: expected a str"),
    ],
)
def test_bad_input(fixed, call, exc, pattern):
    with pytest.raises(exc, match=pattern):
        call(fixed, np.zeros(7))


def test_floating_shapes_name_nv(floating):
    z = np.zeros(7)
    with pytest.raises(ValueError, match=r"v: expected shape \(13,\), got \(7,\)"):
        floating.rnea(z, z, np.zeros(13))
    with pytest.raises(ValueError, match=r"q: expected shape \(7,\), got \(13,\)"):
        floating.crba(np.zeros(13))


def test_unknown_frame(model):
    with pytest.raises(orbhls.OrbhlsError, match="unknown frame 'nope'.*tool"):
        model.frame_pose(np.zeros(7), "nope")
    with pytest.raises(orbhls.OrbhlsError, match="unknown frame 'nope'"):
        model.frame_jacobian(np.zeros(7), "nope")


def test_errors_do_not_corrupt_the_workspace(fixed, rng):
    q = random_q(rng, fixed)
    ref = fixed.crba(q)
    with pytest.raises(ValueError):
        fixed.crba(np.zeros(3))
    close(fixed.crba(q), ref, 0.0)


def test_model_is_usable_from_threads(fixed, rng):
    from concurrent.futures import ThreadPoolExecutor

    qs = [random_q(rng, fixed) for _ in range(32)]
    ref = [fixed.rnea(q, q, q) for q in qs]
    with ThreadPoolExecutor(4) as ex:
        out = list(ex.map(lambda q: fixed.rnea(q, q, q), qs * 8))
    for i, o in enumerate(out):
        close(o, ref[i % len(qs)], 0.0)
