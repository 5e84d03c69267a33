"""The validation report's claim check (orbhls.validation.expected): a claim whose status
changes, or a headline figure that leaves its band, is reported by name."""

from orbhls.validation.claims import CLAIMS
from orbhls.validation.expected import BANDS, EXPECTED_STATUS, check


def test_every_claim_has_an_expected_status_and_every_band_a_claim():
    keys = {c.key for c in CLAIMS}
    assert set(EXPECTED_STATUS) == keys
    assert {b.key for b in BANDS} <= keys
    assert all(b.low <= b.high for b in BANDS)


def test_an_unmeasured_claim_is_a_departure():
    problems = check(CLAIMS, {})
    assert len(problems) == len(EXPECTED_STATUS)
    assert all(p.endswith("not measured") for p in problems)


def test_a_changed_status_and_a_figure_out_of_its_band_are_named():
    kept = {"drift": {"linear": 0.0, "angular": 0.0}}
    lost = {"drift": {"linear": 1e-3, "angular": 0.0}}
    ok = [p for p in check(CLAIMS, {"m1_momentum": kept}) if p.startswith("m1_momentum")]
    assert ok == []
    bad = [p for p in check(CLAIMS, {"m1_momentum": lost}) if p.startswith("m1_momentum")]
    assert "m1_momentum: not reproduced, expected reproduced" in bad
    assert any("drift.linear = 0.001, outside [0, 1e-12]" in p for p in bad), bad
