"""DMP through Python: each property against an independent numpy computation."""
import numpy as np
import pytest

import pi2kcca

DT = 0.001


def test_phase_is_exponential_and_basis_normalised():
    dmp = pi2kcca.Dmp([0.0], [1.0], tau=0.7)
    phase = dmp.phase(DT)
    t = np.arange(phase.size) * DT
    np.testing.assert_allclose(phase, np.exp(np.log(0.01) * t / 0.7), rtol=1e-12)
    basis = dmp.basis(DT)
    assert basis.shape == (phase.size, 10)
    np.testing.assert_allclose(basis.sum(axis=1), 1.0, atol=1e-12)


def test_zero_weights_follow_critically_damped_solution():
    y0, g, tau = np.array([0.2, -0.5]), np.array([1.0, 0.5]), 0.5
    dmp = pi2kcca.Dmp(y0, g, tau)
    out = dmp.rollout(dt=1e-4, n_steps=15001)
    a = 25.0 / (2 * tau)
    t = out["time"][:, None]
    exact = g + (y0 - g) * (1 + a * t) * np.exp(-a * t)
    np.testing.assert_allclose(out["position"], exact, atol=2e-3)
    np.testing.assert_allclose(out["position"][-1], g, atol=1e-6)


def test_fit_reproduces_minimum_jerk_and_keeps_still_dof():
    goal = np.array([0.7068, 1.1796, 0.0, 0.03])
    demo = pi2kcca.minimum_jerk(np.zeros(4), goal, duration=0.5, dt=DT)
    # independent minimum-jerk formula
    u = np.linspace(0, 1, demo.shape[0])[:, None]
    np.testing.assert_allclose(demo, goal * (10 * u**3 - 15 * u**4 + 6 * u**5), atol=1e-12)
    dmp = pi2kcca.Dmp.fit(demo, DT)
    pos = dmp.rollout(DT)["position"]
    assert pos.shape == demo.shape
    rmse = np.sqrt(np.mean((pos - demo) ** 2))
    assert rmse < 0.015 * np.abs(goal).max()
    np.testing.assert_allclose(pos[-1], goal, atol=0.005 * np.abs(goal).max())
    assert np.all(pos[:, 2] == 0.0)


def test_batch_rollout_is_linear_in_weights_and_matches_single():
    demo = pi2kcca.minimum_jerk([0.0, 0.0], [1.0, -0.5], 0.5, DT)
    dmp = pi2kcca.Dmp.fit(demo, DT)
    rng = np.random.default_rng(0)
    eps = rng.normal(0, 20, size=(dmp.n_dofs, dmp.n_basis))
    w = np.stack([dmp.weights, dmp.weights + eps, dmp.weights + 2 * eps])
    out = dmp.rollout_batch(w, DT)
    assert out["acceleration"].shape == (3, demo.shape[0], 2)
    np.testing.assert_allclose(out["position"][0], dmp.rollout(DT)["position"], atol=1e-12)
    d1 = out["acceleration"][1] - out["acceleration"][0]
    d2 = out["acceleration"][2] - out["acceleration"][0]
    assert np.abs(d1).max() > 1.0
    np.testing.assert_allclose(d2, 2 * d1, rtol=1e-9, atol=1e-9)


def test_new_goal_and_tau():
    demo = pi2kcca.minimum_jerk([0.0], [1.0], 0.5, DT)
    dmp = pi2kcca.Dmp.fit(demo, DT)
    fast = dmp.rollout(DT)["position"][:, 0]
    dmp.tau = 1.0
    slow = dmp.rollout(DT)["position"][:, 0]
    assert slow.size == 2 * fast.size - 1
    np.testing.assert_allclose(slow[::2], fast, atol=5e-3)
    dmp.goal = [2.0]
    assert abs(dmp.rollout(DT, n_steps=2001)["position"][-1, 0] - 2.0) < 1e-3


@pytest.mark.parametrize(
    "call",
    [
        lambda: pi2kcca.Dmp.fit(np.zeros((0, 2)), DT),
        lambda: pi2kcca.Dmp.fit(np.array([[0.0], [np.nan], [1.0]] * 5), DT),
        lambda: pi2kcca.Dmp.fit(np.array([[0.0], [np.inf], [1.0]] * 5), DT),
        lambda: pi2kcca.Dmp.fit(np.zeros((50, 2)), 0.0),
        lambda: pi2kcca.Dmp.fit(np.zeros((50, 2)), -1.0),
        lambda: pi2kcca.Dmp.fit(np.zeros((5, 2)), DT),
        lambda: pi2kcca.Dmp.fit(np.zeros((50, 2)), DT, velocities=np.zeros((50, 3))),
        lambda: pi2kcca.Dmp.fit(np.zeros((50, 2, 1)), DT),
        lambda: pi2kcca.Dmp.fit(np.array([["a"]] * 20), DT),
        lambda: pi2kcca.DmpOptions(n_basis=0),
        lambda: pi2kcca.DmpOptions(forcing_scaling="sideways"),
        lambda: pi2kcca.Dmp([0.0, 1.0], [1.0], 0.5),
        lambda: pi2kcca.Dmp([0.0], [1.0], 0.5).rollout_batch(np.zeros((2, 2, 10)), DT),
        lambda: setattr(pi2kcca.Dmp([0.0], [1.0], 0.5), "weights", np.zeros((1, 3))),
        lambda: setattr(pi2kcca.Dmp([0.0], [1.0], 0.5), "tau", 0.0),
    ],
)
def test_bad_input_raises_invalid_argument(call):
    with pytest.raises(pi2kcca.InvalidArgument):
        call()


def test_invalid_argument_is_a_value_error():
    assert issubclass(pi2kcca.InvalidArgument, ValueError)
    assert issubclass(pi2kcca.UrdfError, pi2kcca.InvalidArgument)
