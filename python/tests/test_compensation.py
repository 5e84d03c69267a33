"""The delay compensation of M1 and M3 from Python: its keywords, their errors, the passivity
observer's report, and the momentum map kept exactly in free motion with compensation on."""

import numpy as np
import orbhls
import pytest
from conftest import TOOL
from test_hls import DT, Q0, V0, obsw


def test_compensation_keywords_are_checked(floating, fixed, vehicle):
    with pytest.raises(ValueError, match="compensation: expected 'none', 'prediction'"):
        orbhls.M1(floating, fixed, TOOL, compensation="smith")
    with pytest.raises(TypeError, match="compensation: expected a str"):
        orbhls.M1(floating, fixed, TOOL, compensation=1)
    with pytest.raises(
        ValueError, match=r"loop_delay: expected an integer >= 0 \(control periods\), got -1"
    ):
        orbhls.M1(floating, fixed, TOOL, loop_delay=-1)
    with pytest.raises(ValueError, match="loop_delay: expected an integer >= 0"):
        orbhls.M3(floating, vehicle, TOOL, loop_delay=1.5)
    with pytest.raises(orbhls.OrbhlsError, match="loop_delay"):
        orbhls.M1(floating, fixed, TOOL, loop_delay=5000)
    with pytest.raises(orbhls.OrbhlsError, match="max_damping"):
        orbhls.M1(floating, fixed, TOOL, max_damping=np.inf)
    with pytest.raises(orbhls.OrbhlsError, match="max_damping"):
        orbhls.M3(floating, vehicle, TOOL, max_damping=-1.0)
    with pytest.raises(orbhls.OrbhlsError, match="vehicle_delay"):
        orbhls.M3(floating, vehicle, TOOL, vehicle_delay=np.nan)
    with pytest.raises(TypeError):
        orbhls.M1(floating, fixed, TOOL, vehicle_delay=0.01)  # M3 only


def test_passivity_report_is_a_dict_for_m1_and_m3_only(floating, fixed, vehicle):
    assert orbhls.P0(floating, fixed, TOOL).passivity is None
    for hls in (
        orbhls.M1(floating, fixed, TOOL, compensation="both"),
        orbhls.M3(floating, vehicle, TOOL, compensation="passivity", vehicle_delay=0.008),
    ):
        p = hls.passivity
        keys = {"observed", "kinetic_energy", "port_work", "damping", "dissipation", "dissipated"}
        assert keys | {"port_observed", "port_damping", "port_dissipated"} == set(p)
        assert all(isinstance(v, float) for v in p.values())


@pytest.mark.parametrize("compensation", ["none", "prediction", "passivity", "both"])
def test_m1_keeps_the_momentum_map_with_any_compensation(floating, fixed, compensation):
    """With a measurement delay of two periods and the compensation told so, the momentum
    map of free motion stays exactly the initial one; the observer balances the energy."""
    m1 = orbhls.M1(floating, fixed, TOOL, compensation=compensation, loop_delay=2)
    q, qd = Q0.copy(), np.zeros(7)
    m1.reset(q, qd, base_twist=V0)
    j0 = m1.momentum
    seen = [(q.copy(), qd.copy())] * 3
    for _ in range(300):
        qm, qdm = seen[-3]
        tau = m1.step(qm, qdm, obsw(qm, qdm), dt=DT)
        assert np.array_equal(m1.momentum, j0)
        qd = qd + DT * fixed.aba(q, qd, tau)
        q = q + DT * qd
        seen.append((q.copy(), qd.copy()))
    assert np.max(np.abs(q - Q0)) > 0.05  # the arm moved
    p = m1.passivity
    assert p["kinetic_energy"] > 0.0
    if compensation in ("none", "prediction"):
        assert p["dissipated"] == 0.0
