"""orbhls.Supervisor: passes the modality's command through while nominal; on a NaN, a
joint beyond its limits, a torque spike, a stale timestamp or a vehicle set-point turning too
fast it latches a fault (a dict), returns the safe command (for the arm the gravity hold
g(q) - D qd) in the same step, stays latched, and clears only once the condition has gone."""

import math

import numpy as np
import orbhls
import pytest
from conftest import TOOL

Q0 = np.array([0.2, 0.5, -0.3, -1.2, 0.4, 0.8, -0.1])
D = np.array([3.0, 3.0, 2.0, 2.0, 0.5, 0.1, 0.01])


@pytest.fixture()
def sup(floating, fixed):
    m1 = orbhls.M1(floating, fixed, TOOL)
    # The limits these tests are written for: the URDF joint limits and effort limits as they are.
    s = orbhls.Supervisor(
        m1, floating, fixed, TOOL, damping=D, position_margin=0.0, torque_scale=1.0
    )
    s.reset(Q0, np.zeros(7))
    return s


def hold(fixed, q, qd):
    return fixed.gravity_torques(q) - D * qd


def test_nominal_step_is_the_modality_command(sup, floating, fixed):
    ref = orbhls.M1(floating, fixed, TOOL)
    ref.reset(Q0, np.zeros(7))
    qd = np.full(7, 0.01)
    tau_hat = np.full(7, 0.5)
    sup.observe(Q0, qd)
    got = sup.step(Q0, qd, tau_hat, t=0.0)
    assert sup.fault is None
    np.testing.assert_array_equal(got, ref.step(Q0, qd, tau_hat))
    assert sup.method == "m1" and sup.nq == 7
    np.testing.assert_array_equal(sup.damping, D)


def test_nan_in_q_brakes_then_holds_and_clears(sup, fixed):
    qd = np.full(7, 0.02)
    sup.step(Q0, qd, np.zeros(7), t=0.0)
    bad = Q0.copy()
    bad[3] = np.nan
    with pytest.raises(orbhls.OrbhlsError, match="latched"):
        sup.observe(bad, qd)
    tau = sup.step(bad, qd, np.zeros(7), t=0.001)
    np.testing.assert_array_equal(tau, np.zeros(7))
    f = sup.fault
    assert f["quantity"] == "q" and f["index"] == 3 and math.isnan(f["value"])
    assert "not finite" in f["message"]
    # Latched: the gravity hold at the (now finite) measurement.
    tau = sup.step(Q0, qd, np.zeros(7), t=0.002)
    np.testing.assert_allclose(tau, hold(fixed, Q0, qd), rtol=0, atol=1e-12)
    with pytest.raises(orbhls.OrbhlsError, match="still beyond"):
        sup.clear_fault(bad, qd)
    assert sup.fault is not None
    sup.clear_fault(Q0, qd)
    assert sup.fault is None


def test_joint_beyond_its_limit_and_torque_spike(sup, fixed):
    qd = np.zeros(7)
    q = Q0.copy()
    q[1] = fixed.upper[1] + 0.5
    tau = sup.step(q, qd, np.zeros(7), t=0.0)
    assert sup.fault["quantity"] == "q" and sup.fault["index"] == 1
    assert sup.fault["limit"] == pytest.approx(fixed.upper[1])
    np.testing.assert_allclose(
        tau, np.clip(hold(fixed, q, qd), -fixed.effort_limit, fixed.effort_limit), atol=1e-12
    )
    with pytest.raises(orbhls.OrbhlsError):
        sup.reset(q, qd)
    sup.reset(Q0, qd)
    assert sup.fault is None
    tau = sup.step(Q0, qd, np.full(7, 5000.0), t=0.0)
    assert sup.fault["quantity"] == "tau"
    assert abs(sup.fault["value"]) > abs(sup.fault["limit"])
    np.testing.assert_allclose(tau, hold(fixed, Q0, qd), atol=1e-12)
    assert np.all(np.abs(tau) <= fixed.effort_limit)


def test_stale_timestamp_and_watchdog(sup):
    qd = np.zeros(7)
    sup.step(Q0, qd, np.zeros(7), t=0.0)
    sup.step(Q0, qd, np.zeros(7), t=0.0)
    assert sup.fault["quantity"] == "timestamp" and "stale" in sup.fault["message"]
    with pytest.raises(orbhls.OrbhlsError):
        sup.clear_fault(Q0, qd, t=0.0)
    sup.clear_fault(Q0, qd, t=0.001)
    sup.step(Q0, qd, np.zeros(7), dt=0.5)
    assert sup.fault["quantity"] == "period" and sup.fault["value"] == 0.5


def test_vehicle_supervisor_holds_the_last_pose(floating):
    m3 = orbhls.M3(floating, floating, TOOL)
    s = orbhls.Supervisor(
        m3, floating, floating, TOOL, workspace_min=[-1, -1, -1], workspace_max=[1, 1, 1]
    )
    s.reset(Q0, np.zeros(7))
    pose = np.eye(4)
    pose[0, 3] = 0.5
    s.step(Q0, np.zeros(7), np.zeros(7), vehicle_pose=pose, vehicle_twist=np.zeros(6), t=0.0)
    out = pose.copy()
    out[0, 3] = 1.5
    tau, setpoint, twist = s.step(
        Q0, np.zeros(7), np.zeros(7), vehicle_pose=out, vehicle_twist=np.zeros(6), t=0.001
    )
    assert s.fault["quantity"] == "vehicle_position" and s.fault["index"] == 0
    np.testing.assert_array_equal(setpoint, pose)
    np.testing.assert_array_equal(twist, np.zeros(6))
    assert np.all(np.isfinite(tau))


def test_vehicle_setpoint_angular_rate(floating):
    # A spacecraft moment spins the simulated spacecraft: M3's pose set-point turns faster each
    # period until its rotation per period exceeds the angular rate limit (the angular speed
    # limit of the set-point twist, 1 rad/s, is not reached first).
    m3 = orbhls.M3(floating, floating, TOOL)
    s = orbhls.Supervisor(m3, floating, floating, TOOL, vehicle_setpoint_angular_rate_limit=0.3)
    s.reset(Q0, np.zeros(7))
    pose = np.eye(4)
    f_b_hat = np.array([0.0, 0.0, 0.0, 0.0, 0.0, 400.0])
    for k in range(2000):
        tau, setpoint, twist = s.step(
            Q0,
            np.zeros(7),
            np.zeros(7),
            f_b_hat=f_b_hat,
            vehicle_pose=pose,
            vehicle_twist=np.zeros(6),
            t=k * 1e-3,
        )
        if s.fault is not None:
            break
    f = s.fault
    assert k > 1 and f is not None
    assert f["quantity"] == "vehicle_setpoint_angular_rate" and f["index"] == 0
    assert f["limit"] == 0.3 and f["value"] > 0.3
    assert "rad/s" in f["message"]
    np.testing.assert_array_equal(setpoint, pose)
    np.testing.assert_array_equal(twist, np.zeros(6))
    with pytest.raises(orbhls.OrbhlsError):
        orbhls.Supervisor(m3, floating, floating, TOOL, vehicle_setpoint_angular_rate_limit=0.0)


def test_bad_arguments(floating, fixed):
    m1 = orbhls.M1(floating, fixed, TOOL)
    with pytest.raises(TypeError):
        orbhls.Supervisor("m1", floating, fixed, TOOL)
    with pytest.raises(orbhls.OrbhlsError):
        orbhls.Supervisor(m1, floating, fixed, TOOL, max_period=-1.0)
    assert "Supervisor" in orbhls.__all__
