"""Dmp.rollout_batch into a caller's arrays (out=): the same numbers as new arrays, the
caller's objects filled and returned, the phase grid that the binding reuses between
calls following every change of the DMP or the grid, and one-line errors for bad out."""
import numpy as np
import pytest

import pi2kcca
from out_helpers import check_bad_out_dicts

DT = 0.002
KEYS = ("position", "velocity", "acceleration")


@pytest.fixture()
def dmp():
    demo = pi2kcca.minimum_jerk([0.0, 0.1, -0.2], [1.0, -0.5, 0.3], 0.4, DT)
    return pi2kcca.Dmp.fit(demo, DT)


def weights(dmp, rollouts=4, seed=0):
    noise = np.random.default_rng(seed).normal(0, 30, size=(rollouts, dmp.n_dofs, dmp.n_basis))
    return dmp.weights + noise


def test_results_are_c_ordered_rollouts_by_steps_by_dofs(dmp):
    w = weights(dmp)
    batch = dmp.rollout_batch(w, DT)
    for key in KEYS:
        assert batch[key].shape == (4, batch["time"].size, 3)
        assert batch[key].flags.c_contiguous
    # Rollout r is the DMP with weight set r, rolled out alone (paper eq. 1).
    for r in range(4):
        dmp_r = pi2kcca.Dmp.fit(pi2kcca.minimum_jerk([0.0, 0.1, -0.2], [1.0, -0.5, 0.3], 0.4, DT), DT)
        dmp_r.weights = w[r]
        alone = dmp_r.rollout(DT)
        for key in KEYS:
            np.testing.assert_allclose(batch[key][r], alone[key], rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("dofs", [1, 6, 9])
def test_every_dof_count_lands_at_its_rollout_step_and_dof(dofs):
    # The copy into [r, n, d] is compiled for DOF counts up to 8 and runs with the count
    # beyond: rollout r's DOF d at step n is the channel rolled out alone (to rounding: the
    # batch's basis product sums in another order).
    start, goal = np.linspace(-0.3, 0.2, dofs), np.linspace(0.5, -0.4, dofs)
    demo = pi2kcca.minimum_jerk(start, goal, 0.3, DT)
    dmp = pi2kcca.Dmp.fit(demo, DT)
    w = weights(dmp, rollouts=3, seed=dofs)
    batch = dmp.rollout_batch(w, DT, out=dmp.rollout_batch(np.zeros_like(w), DT))
    for r in range(3):
        alone = pi2kcca.Dmp.fit(demo, DT)
        alone.weights = w[r]
        rolled = alone.rollout(DT)
        for key in KEYS:
            np.testing.assert_allclose(batch[key][r], rolled[key], rtol=1e-12, atol=1e-12)


def test_out_is_filled_in_place_and_returned(dmp):
    w = weights(dmp)
    fresh = dmp.rollout_batch(w, DT)
    steps = fresh["time"].size
    out = {key: np.full((4, steps, 3), np.nan) for key in KEYS}
    arrays = dict(out)
    result = dmp.rollout_batch(w, DT, out=out)
    assert result is out
    for key in KEYS:
        assert result[key] is arrays[key]
        np.testing.assert_array_equal(result[key], fresh[key])
    np.testing.assert_array_equal(result["time"], fresh["time"])
    # An earlier result serves as out for the next batch.
    again = dmp.rollout_batch(weights(dmp, seed=1), DT, out=fresh)
    assert again is fresh
    np.testing.assert_array_equal(again["position"], dmp.rollout_batch(weights(dmp, seed=1), DT)["position"])


def test_reused_grid_follows_the_dmp_and_the_call(dmp):
    w = dmp.weights[None]
    other = pi2kcca.Dmp([0.0, 0.0, 0.0], [1.0, 1.0, 1.0], 0.4, pi2kcca.DmpOptions(n_basis=10, phase_end=0.05))
    for tau, dt, steps in ((0.4, DT, None), (0.4, DT, 150), (0.4, 0.001, None), (0.6, DT, None), (0.4, DT, None)):
        dmp.tau = tau
        expected = dmp.rollout(dt, n_steps=steps)
        batch = dmp.rollout_batch(w, dt, n_steps=steps)
        np.testing.assert_array_equal(batch["time"], expected["time"])
        np.testing.assert_allclose(batch["position"][0], expected["position"], rtol=1e-12, atol=1e-12)
        # Another DMP with another basis between two calls of the same grid.
        other_batch = other.rollout_batch(other.weights[None], dt, n_steps=steps)
        np.testing.assert_allclose(other_batch["position"][0], other.rollout(dt, n_steps=steps)["position"],
                                   rtol=1e-12, atol=1e-12)


def test_bad_out_is_a_one_line_invalid_argument(dmp):
    w = weights(dmp)
    steps = dmp.rollout_batch(w, DT)["time"].size
    check_bad_out_dicts(lambda out: dmp.rollout_batch(w, DT, out=out), {key: (4, steps, 3) for key in KEYS},
                        "rollout_batch")
