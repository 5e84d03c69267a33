"""orbhls.loop_analysis: the linearized fixed-base M1 loop of scenario 1 against the loop
delay, with the full and the per-joint (diagonal) gains of the joint PD."""

import tomllib

import numpy as np
import orbhls
import pytest
from conftest import ASSETS

LWR4 = ASSETS / "scenarios" / "scenario1_lwr4.toml"


def scenario(gains: str) -> orbhls.Scenario:
    config = tomllib.loads(LWR4.read_text())
    config["obsw"]["gains"] = gains
    return orbhls.Scenario.from_dict(config, base_dir=LWR4.parent)


def test_full_gains_are_stable_past_10_ms_at_the_stated_bandwidth():
    a = orbhls.loop_analysis(orbhls.Scenario.from_toml(LWR4), delays=(0, 12))
    assert a["first_unstable_delay"] is None
    np.testing.assert_allclose(a["orbital_hz"], 4.0, rtol=1e-9)
    np.testing.assert_array_equal(a["delays"], np.arange(13))
    assert a["spectral_radius"].shape == (13,)
    assert np.all(a["spectral_radius"] < 1.0)
    for d, z in zip(a["delays"], a["eigenvalues"], strict=True):
        assert z.dtype == np.complex128
        assert z.shape == (28 + 7 * min(d, 1) * 2 + 7 * (d - min(d, 1)),)
        assert np.abs(z[0]) == pytest.approx(a["spectral_radius"][d])


def test_diagonal_gains_go_unstable_at_2_ms_near_67_hz():
    a = orbhls.loop_analysis(scenario("diagonal"), delays=(0, 4), friction="tangent")
    assert a["first_unstable_delay"] == 2
    v = orbhls.loop_analysis(scenario("diagonal"), delays=(2, 2))
    assert v["dominant_hz"][0] == pytest.approx(66.8, abs=0.1)
    assert a["orbital_hz"].max() > 10.0


def test_bad_arguments_raise():
    s = orbhls.Scenario.from_toml(LWR4)
    with pytest.raises(ValueError, match="friction"):
        orbhls.loop_analysis(s, friction="dry")
    with pytest.raises(ValueError, match="at"):
        orbhls.loop_analysis(s, at="middle")
    with pytest.raises(ValueError, match="empty"):
        orbhls.loop_analysis(s, delays=(3, 1))
