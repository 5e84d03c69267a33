"""The HLS modalities M1, M2, M3 and the baselines P0, P1."""

import numpy as np
import orbhls
import pytest
from conftest import TOOL, exp_se3, random_pose, wrench_to_inertial
from test_model import close

DT = 1e-3
Q0 = np.array([0.0, 0.5, 0.0, -1.2, 0.0, 0.8, 0.0])
Q_REF = np.array([0.6, 0.9, -0.4, -0.7, 0.5, 1.2, -0.3])
# About the diagonal of the arm's reduced inertia (kg m^2): a ~1.5 Hz, well-damped PD.
INERTIA = np.array([1.0, 1.5, 0.35, 0.4, 8e-3, 4e-3, 1e-4])
KP = 100.0 * INERTIA
KD = 20.0 * INERTIA
V0 = np.array([0.01, -0.02, 0.005, 0.002, -0.004, 0.003])


def obsw(q, qd):
    """The user's on-board software: a joint-space PD towards Q_REF (no spacecraft wrench)."""
    return KP * (Q_REF - q) - KD * qd


@pytest.fixture
def m1(floating, fixed):
    return orbhls.M1(floating, fixed, TOOL)


@pytest.fixture(params=["m1", "m2", "m2-paper", "m3", "p0", "p1", "p1-vehicle"])
def any_hls(request, floating, fixed, vehicle):
    kind = request.param
    if kind == "m1":
        return orbhls.M1(floating, fixed, TOOL)
    if kind == "m2":
        return orbhls.M2(floating, vehicle, TOOL)
    if kind == "m2-paper":
        return orbhls.M2(floating, vehicle, TOOL, vehicle_map="paper")
    if kind == "m3":
        return orbhls.M3(floating, vehicle, TOOL)
    if kind == "p0":
        return orbhls.P0(floating, fixed, TOOL)
    if kind == "p1-vehicle":
        return orbhls.P1(floating, vehicle, TOOL)
    return orbhls.P1(floating, fixed, TOOL, cutoff_hz=5.0, limit_tolerance=0.05)


def vehicle_kwargs(hls, g=None, v=None):
    """The vehicle measurement of a vehicle modality (default: at rest at the origin)."""
    if not hls.vehicle:
        return {}
    return {
        "vehicle_pose": np.eye(4) if g is None else g,
        "vehicle_twist": np.zeros(6) if v is None else v,
    }


# --- construction ----------------------------------------------------------------------------


def test_classes_and_methods(any_hls):
    assert isinstance(any_hls, orbhls.Hls)
    assert any_hls.method in ("m1", "m2", "m3", "p0", "p1")
    assert type(any_hls).__name__ == any_hls.method.upper()
    assert any_hls.nq == 7
    assert repr(any_hls) == f"{any_hls.method.upper()}(nq=7)"


def test_hls_base_is_not_constructible():
    with pytest.raises(TypeError):
        orbhls.Hls()


def test_construction_errors(floating, fixed, vehicle):
    with pytest.raises(orbhls.OrbhlsError, match="needs a floating-base model"):
        orbhls.M1(fixed, fixed, TOOL)
    with pytest.raises(orbhls.OrbhlsError, match="needs a fixed-base model"):
        orbhls.M1(floating, vehicle, TOOL)
    with pytest.raises(orbhls.OrbhlsError, match="needs a fixed-base model"):
        orbhls.P0(floating, vehicle, TOOL)
    with pytest.raises(orbhls.OrbhlsError, match="needs a floating-base model"):
        orbhls.M2(floating, fixed, TOOL)
    with pytest.raises(orbhls.OrbhlsError, match="needs a floating-base model"):
        orbhls.M3(floating, fixed, TOOL)
    with pytest.raises(orbhls.OrbhlsError, match="unknown frame 'hand'"):
        orbhls.M1(floating, fixed, "hand")
    with pytest.raises(orbhls.OrbhlsError, match="unknown frame 'spacecraft'"):
        orbhls.M1(floating, fixed, "spacecraft")  # not a frame of the facility arm
    with pytest.raises(TypeError, match="orbital: expected an orbhls.Model, got str"):
        orbhls.M1("orbital", fixed, TOOL)
    with pytest.raises(TypeError, match="ogfm: expected an orbhls.Model"):
        orbhls.P1(floating, None, TOOL)
    with pytest.raises(TypeError, match="vm: expected an orbhls.Model"):
        orbhls.M3(floating, 1, TOOL)
    with pytest.raises(TypeError, match="ee_frame: expected a str"):
        orbhls.M1(floating, fixed, 7)
    with pytest.raises(ValueError, match="vehicle_map: expected 'general' or 'paper'"):
        orbhls.M2(floating, vehicle, TOOL, vehicle_map="theorem2")
    with pytest.raises(TypeError, match="vehicle_map: expected a str"):
        orbhls.M2(floating, vehicle, TOOL, vehicle_map=2)
    with pytest.raises(orbhls.OrbhlsError, match="p1_cutoff_hz"):
        orbhls.P1(floating, fixed, TOOL, cutoff_hz=0.0)
    with pytest.raises(TypeError, match="cutoff_hz: expected a real number"):
        orbhls.P1(floating, fixed, TOOL, cutoff_hz="10")
    with pytest.raises(ValueError, match="limit_tolerance"):
        orbhls.M1(floating, fixed, TOOL, limit_tolerance=-1.0)
    with pytest.raises(ValueError, match="limit_tolerance"):
        orbhls.M3(floating, vehicle, TOOL, limit_tolerance=np.nan)
    with pytest.raises(TypeError):
        orbhls.M1(floating, fixed, TOOL, 0.02)  # limit_tolerance is keyword-only


# --- reset, observe, step -------------------------------------------------------------------


def test_reset_and_observe(any_hls, floating, vehicle, rng, request):
    g0, qd0 = random_pose(rng), rng.uniform(-0.3, 0.3, 7)
    any_hls.reset(Q0, qd0, base_pose=g0, base_twist=V0)
    close(any_hls.base_pose, g0, 0.0)
    close(any_hls.base_twist, V0, 1e-15)
    s = any_hls.observe(Q0, qd0, **vehicle_kwargs(any_hls, g0, V0))
    assert set(s) == {"base_pose", "base_twist", "locked_velocity", "momentum", "q", "qd"}
    assert s["base_pose"].shape == (4, 4)
    for key in ("base_twist", "locked_velocity", "momentum"):
        assert s[key].shape == (6,)
    close(s["q"], Q0, 0.0)
    close(s["qd"], qd0, 0.0)
    close(s["base_pose"], g0, 1e-12)
    if request.node.callspec.params["any_hls"] == "m2-paper":
        # The paper's map (Theorem 2) matches the locked velocity of the vehicle-manipulator,
        # mu = V_v + A_l(vehicle) qdot, not its twist: on this vehicle the two differ.
        assert not np.allclose(s["base_twist"], V0, atol=1e-6)
        close(s["locked_velocity"], V0 + vehicle.mechanical_connection(Q0) @ qd0, 1e-12)
        v_b = s["locked_velocity"] - floating.mechanical_connection(Q0) @ qd0
        close(s["base_twist"], v_b, 1e-12)
    else:
        close(s["base_twist"], V0, 1e-12)
    # The properties are those of the latest observation.
    close(any_hls.base_pose, s["base_pose"], 0.0)
    close(any_hls.base_twist, s["base_twist"], 0.0)
    close(any_hls.locked_velocity, s["locked_velocity"], 0.0)
    close(any_hls.momentum, s["momentum"], 0.0)
    # mu = V_b + A_l qdot and momentum map = Ad_{g_b}^{-T} p, p the momentum at {B}.
    close(s["locked_velocity"], s["base_twist"] + floating.mechanical_connection(Q0) @ qd0, 1e-12)
    p = floating.momentum(Q0, np.concatenate([s["base_twist"], qd0]))
    close(s["momentum"], wrench_to_inertial(g0, p), 1e-10)


def test_step_return_types(any_hls):
    any_hls.reset(Q0, np.zeros(7))
    out = any_hls.step(
        Q0, np.zeros(7), obsw(Q0, np.zeros(7)), f_e=np.ones(6), dt=DT, **vehicle_kwargs(any_hls)
    )
    assert any_hls.vehicle == (any_hls.method in ("m2", "m3") or isinstance(out, tuple))
    if not any_hls.vehicle:
        assert isinstance(out, np.ndarray) and out.shape == (7,)
    elif any_hls.method == "m2":
        tau, wrench = out
        assert tau.shape == (7,) and wrench.shape == (6,)
        assert np.all(np.isfinite(wrench))
    else:
        tau, pose, twist = out
        assert tau.shape == (7,) and pose.shape == (4, 4) and twist.shape == (6,)
        close(pose[:3, :3].T @ pose[:3, :3], np.eye(3), 1e-12)
    tau = out if isinstance(out, np.ndarray) else out[0]
    assert np.all(np.isfinite(tau))


def test_step_defaults(m1):
    m1.reset(Q0, np.zeros(7))
    a = m1.step(Q0, np.zeros(7), np.ones(7))
    m1.reset(Q0, np.zeros(7))
    b = m1.step(Q0, np.zeros(7), np.ones(7), f_b_hat=np.zeros(6), f_e=np.zeros(6), dt=1e-3)
    close(a, b, 0.0)


def test_m1_at_rest_compensates_gravity(m1, fixed):
    m1.reset(Q0, np.zeros(7))
    tau = m1.step(Q0, np.zeros(7), np.zeros(7))
    close(tau, fixed.gravity_torques(Q0), 1e-10)


def test_m1_and_p0_command_the_same_torques(floating, fixed, rng):
    qd = rng.uniform(-0.5, 0.5, 7)
    out = []
    for cls in (orbhls.M1, orbhls.P0):
        h = cls(floating, fixed, TOOL)
        h.reset(Q0, qd, base_twist=V0)
        out.append(h.step(Q0, qd, obsw(Q0, qd), f_e=[1, 2, 3, 0.1, 0.2, 0.3]))
    close(out[0], out[1], 1e-10)


def test_m3_commands_the_advanced_spacecraft(floating, free, fixed, vehicle, rng):
    g0, qd = random_pose(rng), rng.uniform(-0.5, 0.5, 7)
    m1, m3 = orbhls.M1(floating, fixed, TOOL), orbhls.M3(floating, vehicle, TOOL)
    for h in (m1, m3):
        h.reset(Q0, qd, base_pose=g0, base_twist=V0)
    tau_hat = obsw(Q0, qd)
    m1.step(Q0, qd, tau_hat)
    _, pose, twist = m3.step(Q0, qd, tau_hat, vehicle_pose=g0, vehicle_twist=V0)
    # M1's next observation holds the spacecraft advanced by dt: the pose M3 commands.
    close(pose, m1.observe(Q0, qd)["base_pose"], 1e-12)
    # The twist set-point is V_b + dt dV_b/dt, with the orbital robot's base acceleration.
    acc = free.aba(Q0, np.concatenate([V0, qd]), np.concatenate([np.zeros(6), tau_hat]))
    close(twist, V0 + DT * acc[:6], 1e-10)


def test_p1_on_a_vehicle_sends_the_spacecraft_of_p1(floating, fixed, vehicle, rng):
    """P1 simulates the same spacecraft whatever its facility: on a vehicle the set-point it
    returns is the base that P1 on the fixed-base arm observes next."""
    g0, qd = random_pose(rng), rng.uniform(-0.3, 0.3, 7)
    on_arm, on_vehicle = orbhls.P1(floating, fixed, TOOL), orbhls.P1(floating, vehicle, TOOL)
    assert (on_arm.vehicle, on_vehicle.vehicle) == (False, True)
    for h in (on_arm, on_vehicle):
        h.reset(Q0, qd, base_pose=g0, base_twist=V0)
    for k in range(5):
        q = Q0 + 0.01 * k * qd
        tau_hat = obsw(q, qd)
        on_arm.step(q, qd, tau_hat)
        _, pose, twist = on_vehicle.step(q, qd, tau_hat, vehicle_pose=g0, vehicle_twist=V0)
        s = on_arm.observe(q, qd)
        close(pose, s["base_pose"], 1e-12)
        close(twist, s["base_twist"], 1e-12)
    with pytest.raises(orbhls.OrbhlsError, match="dt = -0.001: the time step must be positive"):
        on_vehicle.step(Q0, qd, obsw(Q0, qd), dt=-DT, vehicle_pose=g0, vehicle_twist=V0)


def test_vehicle_measurements_are_required(floating, vehicle):
    for h in (
        orbhls.M2(floating, vehicle, TOOL),
        orbhls.M3(floating, vehicle, TOOL),
        orbhls.P1(floating, vehicle, TOOL),
    ):
        h.reset(Q0, np.zeros(7))
        with pytest.raises(ValueError, match="vehicle_pose .* and vehicle_twist .* are required"):
            h.observe(Q0, np.zeros(7))
        with pytest.raises(ValueError, match="vehicle_pose .* and vehicle_twist .* are required"):
            h.step(Q0, np.zeros(7), np.zeros(7))
        with pytest.raises(ValueError, match="must be given together"):
            h.step(Q0, np.zeros(7), np.zeros(7), vehicle_pose=np.eye(4))
        with pytest.raises(ValueError, match=r"vehicle_twist: expected shape \(6,\)"):
            h.step(Q0, np.zeros(7), np.zeros(7), vehicle_pose=np.eye(4), vehicle_twist=[0] * 3)
        with pytest.raises(ValueError, match="vehicle_pose: expected a 4x4 homogeneous"):
            h.observe(Q0, np.zeros(7), vehicle_pose=np.zeros((4, 4)), vehicle_twist=np.zeros(6))


@pytest.mark.parametrize(
    "kwargs, exc, pattern",
    [
        ({"q": np.zeros(6)}, ValueError, r"q: expected shape \(7,\), got \(6,\)"),
        ({"qd": np.zeros((7, 2))}, ValueError, r"qd: expected shape \(7,\), got \(7, 2\)"),
        ({"tau_hat": np.zeros(8)}, ValueError, r"tau_hat: expected shape \(7,\), got \(8,\)"),
        ({"f_e": np.zeros(3)}, ValueError, r"f_e: expected shape \(6,\), got \(3,\)"),
        (
            {"f_b_hat": [0, 0, 0, 0, 0, np.nan]},
            ValueError,
            "f_b_hat: non-finite value nan at index 5",
        ),
        ({"qd": [np.inf] + [0] * 6}, ValueError, "qd: non-finite value inf at index 0"),
        ({"tau_hat": "torques"}, TypeError, "tau_hat: expected an array of real numbers"),
        ({"q": None}, TypeError, "q: expected an array of shape"),
        ({"dt": 0.0}, orbhls.OrbhlsError, "dt = 0: the time step must be positive"),
        ({"dt": np.nan}, orbhls.OrbhlsError, "dt = NaN"),
        ({"dt": "1ms"}, TypeError, "dt: expected a real number, got str"),
        (
            {"q": Q0 + np.array([3.5, 0, 0, 0, 0, 0, 0])},
            orbhls.OrbhlsError,
            r"q\[0\] = .*outside the joint limits",
        ),
    ],
)
def test_step_bad_input_leaves_the_state_unchanged(any_hls, kwargs, exc, pattern):
    any_hls.reset(Q0, np.zeros(7), base_twist=V0)
    before = any_hls.observe(Q0, np.zeros(7), **vehicle_kwargs(any_hls, v=V0))
    args = {"q": Q0, "qd": np.zeros(7), "tau_hat": np.zeros(7), **vehicle_kwargs(any_hls, v=V0)}
    args.update(kwargs)
    with pytest.raises(exc, match=pattern):
        any_hls.step(**args)
    after = any_hls.observe(Q0, np.zeros(7), **vehicle_kwargs(any_hls, v=V0))
    for key in before:
        close(after[key], before[key], 0.0)


def test_reset_and_observe_bad_input(m1):
    with pytest.raises(ValueError, match=r"base_twist: expected shape \(6,\), got \(3,\)"):
        m1.reset(Q0, np.zeros(7), base_twist=np.zeros(3))
    with pytest.raises(ValueError, match="base_pose: expected a 4x4 homogeneous"):
        m1.reset(Q0, np.zeros(7), base_pose=np.zeros((4, 4)))
    with pytest.raises(ValueError, match=r"qd: expected shape \(7,\)"):
        m1.reset(Q0, np.zeros(13))
    with pytest.raises(ValueError, match="f_e: non-finite"):
        m1.observe(Q0, np.zeros(7), f_e=[np.nan] * 6)


def test_limit_tolerance(floating, fixed):
    q = Q0.copy()
    q[1] = fixed.upper[1] + 0.05
    strict = orbhls.M1(floating, fixed, TOOL)
    strict.reset(Q0, np.zeros(7))
    with pytest.raises(orbhls.OrbhlsError, match="outside the joint limits"):
        strict.observe(q, np.zeros(7))
    loose = orbhls.M1(floating, fixed, TOOL, limit_tolerance=0.1)
    loose.reset(Q0, np.zeros(7))
    loose.observe(q, np.zeros(7))


# --- closed loops ----------------------------------------------------------------------------


def run_m1_loop(m1, plant, steps, g0=None, dt=DT):
    """A fixed-base LWR-4 plant (semi-implicit Euler on Model.aba) driven by M1.step."""
    q, qd = Q0.copy(), np.zeros(7)
    m1.reset(q, qd, base_pose=np.eye(4) if g0 is None else g0, base_twist=V0)
    log = []
    for _ in range(steps):
        tau = m1.step(q, qd, obsw(q, qd), dt=dt)
        log.append((q.copy(), qd.copy(), m1.momentum, m1.base_pose, m1.base_twist))
        qdd = plant.aba(q, qd, tau)
        qd = qd + dt * qdd
        q = q + dt * qd
    return log


def test_m1_loop_keeps_the_momentum_map(m1, fixed, floating, rng):
    g0 = random_pose(rng)
    log = run_m1_loop(m1, fixed, 600, g0)
    j0 = log[0][2]
    assert np.linalg.norm(j0) > 1.0  # the spacecraft drifts: a non-trivial momentum
    scale = max(1.0, np.max(np.abs(j0)))
    for q, qd, j, g, v_b in log:
        assert np.max(np.abs(j - j0)) <= 1e-9 * scale
        # The reported state is consistent with the orbital robot's model at (q, qd).
        p = floating.momentum(q, np.concatenate([v_b, qd]))
        close(wrench_to_inertial(g, p), j0, 1e-9)
    q_end, g_end = log[-1][0], log[-1][3]
    assert np.max(np.abs(q_end - Q0)) > 0.2  # the arm moved
    assert np.max(np.abs(g_end - g0)) > 1e-3  # and so did the spacecraft


def m1_loop_errors(free, fixed, dt, duration=0.5):
    """The largest joint and spacecraft-pose errors of the M1 loop against the free-floating
    orbital robot integrated alone at period ``dt`` (semi-implicit Euler for the joints)."""
    steps = round(duration / dt)
    log = run_m1_loop(orbhls.M1(free, fixed, TOOL), fixed, steps, dt=dt)
    q, qd, g, v_b = Q0.copy(), np.zeros(7), np.eye(4), V0.copy()
    err_q = err_g = 0.0
    for k in range(steps):
        err_q = max(err_q, np.max(np.abs(q - log[k][0])))
        err_g = max(err_g, np.max(np.abs(g - log[k][3])))
        acc = free.aba(q, np.concatenate([v_b, qd]), np.concatenate([np.zeros(6), obsw(q, qd)]))
        g = g @ exp_se3(dt * v_b)
        v_b = v_b + dt * acc[:6]
        qd = qd + dt * acc[6:]
        q = q + dt * qd
    return err_q, err_g


def test_m1_loop_follows_the_orbital_robot(fixed, free):
    """The facility arm under M1 moves as the free-floating orbital robot would (Theorem 1):
    the two differ only by how each is integrated, a first-order difference in dt, so the
    errors halve with the period."""
    err_q, err_g = m1_loop_errors(free, fixed, DT)
    half_q, half_g = m1_loop_errors(free, fixed, DT / 2)
    print(f"dt: q {err_q:.3e}, pose {err_g:.3e}; dt/2: q {half_q:.3e}, pose {half_g:.3e}")
    assert err_q < 5e-6 and err_g < 1.2e-4, (err_q, err_g)
    assert 0.4 < half_q / err_q < 0.6 and 0.4 < half_g / err_g < 0.6


def m2_loop(m2, vehicle, free, dt, duration=0.2):
    """M2 on a 600 kg vehicle plant and the free-floating orbital robot alone, each integrated
    with the same explicit scheme at ``dt``: the largest relative drift of the momentum map
    read from the measured vehicle, and the largest joint and vehicle-pose errors against the
    orbital robot."""
    q, qd, g, v = Q0.copy(), np.zeros(7), np.eye(4), V0.copy()
    fq, fqd, fg, fv = Q0.copy(), np.zeros(7), np.eye(4), V0.copy()
    m2.reset(q, qd, base_pose=g, base_twist=v)
    moms, err_q, err_g = [], 0.0, 0.0
    for _ in range(round(duration / dt)):
        err_q = max(err_q, np.max(np.abs(q - fq)))
        err_g = max(err_g, np.max(np.abs(g - fg)))
        tau, wrench = m2.step(q, qd, obsw(q, qd), dt=dt, vehicle_pose=g, vehicle_twist=v)
        moms.append(m2.momentum)
        acc = vehicle.aba(q, np.concatenate([v, qd]), np.concatenate([wrench, tau]), base_pose=g)
        facc = free.aba(fq, np.concatenate([fv, fqd]), np.concatenate([np.zeros(6), obsw(fq, fqd)]))
        g, fg = g @ exp_se3(dt * v), fg @ exp_se3(dt * fv)
        v, fv = v + dt * acc[:6], fv + dt * facc[:6]
        qd, fqd = qd + dt * acc[6:], fqd + dt * facc[6:]
        q, fq = q + dt * qd, fq + dt * fqd
    moms = np.array(moms)
    assert np.max(np.abs(q - Q0)) > 0.05  # the arm moved
    drift = np.max(np.abs(moms - moms[0])) / np.max(np.abs(moms[0]))
    return drift, err_q, err_g


def test_m2_general_map_moves_the_vehicle_as_the_spacecraft(floating, vehicle, free):
    """M2 on a 600 kg vehicle plant (the orbital robot's spacecraft is 105 kg): the general
    map gives the vehicle-manipulator the orbital robot's accelerations, so integrated by the
    same explicit scheme the vehicle and the arm move as the free-floating orbital robot to
    rounding (measured 7.5e-16 for q, 1.7e-17 for the pose). The momentum map read from the
    measured vehicle drifts with the scheme's own error, first order in dt: it halves with the
    period (measured 1.03e-2 and 5.1e-3)."""
    m2 = orbhls.M2(floating, vehicle, TOOL)
    coarse = m2_loop(m2, vehicle, free, 1e-3)
    fine = m2_loop(m2, vehicle, free, 5e-4)
    print(f"dt: drift, q, pose {coarse}; dt/2: {fine}")
    for _, err_q, err_g in (coarse, fine):
        assert err_q < 1e-14 and err_g < 1e-14, (err_q, err_g)
    assert coarse[0] < 2e-2, coarse
    assert 0.4 < fine[0] / coarse[0] < 0.6, (coarse, fine)


def test_hls_objects_are_usable_from_threads(floating, fixed):
    """Steps and property reads from several threads are serialized, never deadlock."""
    from concurrent.futures import ThreadPoolExecutor

    hs = [orbhls.M1(floating, fixed, TOOL) for _ in range(3)]
    for h in hs:
        h.reset(Q0, np.zeros(7), base_twist=V0)
    j0 = hs[0].momentum

    def work(i):
        h = hs[i % len(hs)]
        for _ in range(50):
            h.step(Q0, np.zeros(7), obsw(Q0, np.zeros(7)))
            _ = h.momentum, h.base_pose, h.base_twist, h.locked_velocity
        return h.momentum

    with ThreadPoolExecutor(4) as ex:
        for j in ex.map(work, range(12)):
            close(j, j0, 1e-12)
