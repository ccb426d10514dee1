"""The PI2 building blocks against an independent numpy computation on a hand-made case
(Theodorou et al. 2010, Table 2; paper eqs. 5-6)."""
import numpy as np
import pytest

import pi2kcca
from pi2kcca import pi2


def reference_update(activations, basis, probabilities, eps):
    """delta theta from the textbook formulas, with the K x K projection matrices formed."""
    steps, k = basis.shape
    per_step = np.zeros((steps, k))
    for i in range(steps):
        g = basis[i][:, None]
        m = g @ g.T / (g.T @ g).item()  # M_t = R^-1 g g^T / (g^T R^-1 g), R = r I
        per_step[i] = sum(probabilities[i, r] * (m @ eps[r]) for r in range(eps.shape[0]))
    weights = (steps - np.arange(steps))[:, None] * activations  # (N - i) psi_j(t_i)
    return (weights * per_step).sum(axis=0) / weights.sum(axis=0)


@pytest.fixture
def hand_made():
    rng = np.random.default_rng(3)
    dmp = pi2kcca.Dmp([0.0], [1.0], tau=0.05, options=pi2kcca.DmpOptions(n_basis=4))
    basis = dmp.basis(0.005)  # 11 steps x 4
    centers, widths = dmp.centers, dmp.widths
    phase = dmp.phase(0.005)
    activations = np.exp(-widths * (phase[:, None] - centers) ** 2)
    per_step = rng.uniform(0, 3, size=(basis.shape[0], 5))
    eps = rng.normal(size=(5, 4))
    return activations, basis, per_step, eps


def test_cost_to_go_is_reverse_cumulative_sum(hand_made):
    _, _, per_step, _ = hand_made
    expected = np.flip(np.cumsum(np.flip(per_step, 0), 0), 0)
    np.testing.assert_allclose(pi2.cost_to_go(per_step), expected, rtol=1e-14)


def test_probabilities_follow_eq5_with_range_normalisation(hand_made):
    _, _, per_step, _ = hand_made
    s = np.flip(np.cumsum(np.flip(per_step, 0), 0), 0)
    lo, hi = s.min(1, keepdims=True), s.max(1, keepdims=True)
    e = np.exp(-10.0 * (s - lo) / (hi - lo))
    np.testing.assert_allclose(pi2.path_probabilities(s, 10.0), e / e.sum(1, keepdims=True), rtol=1e-13)
    # all costs equal: equal probabilities, never 0/0
    np.testing.assert_allclose(pi2.path_probabilities(np.ones((3, 4)), 10.0), 0.25)
    np.testing.assert_allclose(pi2.episode_probabilities(np.full(5, 2.0), 10.0), 0.2)


def test_parameter_update_matches_projection_and_time_averaging(hand_made):
    activations, basis, per_step, eps = hand_made
    p = pi2.path_probabilities(pi2.cost_to_go(per_step), 10.0)
    ours = pi2.parameter_update(activations, basis, p, eps)
    np.testing.assert_allclose(ours, reference_update(activations, basis, p, eps), rtol=1e-12)


def test_weighted_covariance_and_clamping():
    rng = np.random.default_rng(0)
    eps, w = rng.normal(size=(6, 3)), rng.dirichlet(np.ones(6))
    np.testing.assert_allclose(pi2.weighted_covariance(eps, w), (eps.T * w) @ eps, rtol=1e-13)
    rank_one = np.outer([1.0, 2.0, 3.0], [1.0, 2.0, 3.0])
    clamped = pi2.clamp_eigenvalues(rank_one, min_relative_eigenvalue=0.01, min_eigenvalue=1e-9)
    lam = np.linalg.eigvalsh(clamped)
    assert lam.min() == pytest.approx(0.01 * 14.0, rel=1e-9)
    assert lam.max() == pytest.approx(14.0, rel=1e-9)


@pytest.mark.parametrize(
    "call",
    [
        lambda: pi2.path_probabilities(np.zeros((3, 0))),
        lambda: pi2.path_probabilities(np.zeros((0, 3))),
        lambda: pi2.path_probabilities(np.ones((3, 2)), h=float("nan")),
        lambda: pi2.episode_probabilities(np.zeros(0)),
        lambda: pi2.clamp_eigenvalues(np.ones((2, 3))),
        lambda: pi2.clamp_eigenvalues(np.zeros((0, 0))),
    ],
)
def test_empty_or_malformed_input_is_an_error_not_a_crash(call):
    with pytest.raises(pi2kcca.InvalidArgument):
        call()
