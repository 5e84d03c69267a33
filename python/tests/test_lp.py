"""The Lagrange-Poincare quantities of a floating model, against their definitions."""

import numpy as np
import orbhls
import pytest
from conftest import TOOL, random_q
from test_model import close


def test_lp_quantities_match_their_definitions(floating, rng):
    for _ in range(5):
        q = random_q(rng, floating)
        m = floating.crba(q)
        m_b, m_bq, m_q = m[:6, :6], m[:6, 6:], m[6:, 6:]
        lock = floating.locked_inertia(q)
        assert lock.shape == (6, 6)
        close(lock, m_b, 1e-12)
        a_l = floating.mechanical_connection(q)
        assert a_l.shape == (6, 7)
        close(a_l, np.linalg.solve(m_b, m_bq), 1e-10)
        lam = floating.reduced_inertia(q)
        assert lam.shape == (7, 7)
        close(lam, m_q - m_bq.T @ np.linalg.solve(m_b, m_bq), 1e-10)
        close(lam, lam.T, 0.0)
        assert np.min(np.linalg.eigvalsh(lam)) > 0.0
        j = floating.frame_jacobian(q, TOOL)
        j_g = floating.generalized_jacobian(q, TOOL)
        assert j_g.shape == (6, 7)
        close(j_g, j[:, 6:] - j[:, :6] @ a_l, 1e-10)


def test_locked_velocity_decouples_the_kinetic_energy(floating, rng):
    # With mu = V_b + A_l qdot: T = mu^T M_b mu / 2 + qdot^T Lambda_q qdot / 2 (eq. 4).
    q = random_q(rng, floating)
    v = rng.uniform(-1, 1, 13)
    mu = v[:6] + floating.mechanical_connection(q) @ v[6:]
    t = (
        0.5 * mu @ floating.locked_inertia(q) @ mu
        + 0.5 * v[6:] @ floating.reduced_inertia(q) @ v[6:]
    )
    close(t, floating.kinetic_energy(q, v), 1e-10)
    # The momentum at {B} is M_b mu.
    close(floating.momentum(q, v), floating.locked_inertia(q) @ mu, 1e-10)


@pytest.mark.parametrize(
    "call",
    [
        lambda m: m.locked_inertia(np.zeros(7)),
        lambda m: m.mechanical_connection(np.zeros(7)),
        lambda m: m.reduced_inertia(np.zeros(7)),
        lambda m: m.generalized_jacobian(np.zeros(7), TOOL),
    ],
)
def test_lp_needs_a_floating_base(fixed, call):
    with pytest.raises(ValueError, match="needs a floating-base model"):
        call(fixed)
    with pytest.raises(orbhls.OrbhlsError, match="floating_base=True"):
        call(fixed)


def test_lp_bad_input(floating):
    with pytest.raises(ValueError, match=r"q: expected shape \(7,\), got \(13,\)"):
        floating.locked_inertia(np.zeros(13))
    with pytest.raises(ValueError, match="q: non-finite"):
        floating.mechanical_connection([np.nan] * 7)
    with pytest.raises(TypeError, match="q:"):
        floating.reduced_inertia("q")
    with pytest.raises(orbhls.OrbhlsError, match="unknown frame 'hand'"):
        floating.generalized_jacobian(np.zeros(7), "hand")
