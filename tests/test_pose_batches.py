"""The task-space batch calls into a caller's arrays (out=): PoseDmp.rollout_batch and
TaskSpaceMovement.costs write the same numbers, bit for bit, as into new arrays, fill and
return the caller's dict, reuse the phase grid only while it is the same, and refuse a bad
out with a one-line error before writing anything (docs/design.md §3)."""
from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import pi2kcca
from out_helpers import check_bad_out_dicts, one_line_error

DT = 0.004
POSE_KEYS = ("position", "velocity", "acceleration", "quaternion", "angular_velocity", "angular_acceleration")
WIDTHS = dict(position=3, velocity=3, acceleration=3, quaternion=4, angular_velocity=3, angular_acceleration=3)


@pytest.fixture(scope="module")
def ur5():
    return pi2kcca.Robot.from_urdf(pi2kcca.robot_path("ur5"))


@pytest.fixture(scope="module")
def joints():
    return pi2kcca.minimum_jerk([0.3, -1.2, 1.4, -1.5, -1.4, 0.2], [1.1, -0.8, 0.9, -1.9, -1.7, 0.9], 0.4, DT)


@pytest.fixture()
def dmp(ur5, joints):
    frames = ur5.fk_frame_batch(joints)
    options = pi2kcca.DmpOptions(n_basis=6)
    return pi2kcca.PoseDmp.fit(frames[:, :3, 3], Rotation.from_matrix(frames[:, :3, :3]).as_quat(), DT, options)


def weights(dmp, rollouts=3, seed=0):
    return dmp.weights[None] + np.random.default_rng(seed).normal(0.0, 2.0, (rollouts, 6, dmp.n_basis))


def empty_pose_out(rollouts, steps):
    return {key: np.full((rollouts, steps, WIDTHS[key]), np.nan) for key in POSE_KEYS}


def test_pose_batch_results_are_c_ordered_and_each_rollout_alone(dmp):
    w = weights(dmp)
    batch = dmp.rollout_batch(w, DT)
    steps = batch["time"].size
    for key in POSE_KEYS:
        assert batch[key].shape == (3, steps, WIDTHS[key]) and batch[key].flags.c_contiguous
    for r in range(3):
        dmp.weights = w[r]
        alone = dmp.rollout(DT)
        for key in POSE_KEYS:  # the same integration; vectorised over 3 rollouts, rounded apart
            np.testing.assert_allclose(batch[key][r], alone[key], rtol=1e-12, atol=1e-14)


def test_pose_out_is_filled_in_place_and_returned(dmp):
    w = weights(dmp)
    fresh = dmp.rollout_batch(w, DT)
    out = empty_pose_out(3, fresh["time"].size)
    arrays = dict(out)
    result = dmp.rollout_batch(w, DT, out=out)
    assert result is out
    for key in POSE_KEYS:
        assert result[key] is arrays[key]
        np.testing.assert_array_equal(result[key], fresh[key])
    np.testing.assert_array_equal(result["time"], fresh["time"])
    # An earlier result serves as out for the next batch, with the next batch's numbers.
    other = weights(dmp, seed=1)
    again = dmp.rollout_batch(other, DT, out=fresh)
    assert again is fresh
    expected = dmp.rollout_batch(other, DT)
    for key in POSE_KEYS:
        np.testing.assert_array_equal(again[key], expected[key])


def test_pose_batch_grid_follows_the_dmp_and_the_call(dmp):
    # The binding keeps the last grid; each change of tau, dt or steps must make a new one.
    w = dmp.weights[None]
    for tau, dt, steps in ((0.4, DT, None), (0.4, DT, 60), (0.4, 0.002, None), (0.6, DT, None), (0.4, DT, None)):
        dmp.tau = tau
        expected = dmp.rollout(dt, n_steps=steps)
        batch = dmp.rollout_batch(w, dt, n_steps=steps)
        np.testing.assert_array_equal(batch["time"], expected["time"])
        for key in POSE_KEYS:
            np.testing.assert_allclose(batch[key][0], expected[key], rtol=1e-12, atol=1e-14)


def test_bad_pose_out_is_a_one_line_invalid_argument(dmp):
    w = weights(dmp)
    steps = dmp.rollout_batch(w, DT)["time"].size
    check_bad_out_dicts(lambda out: dmp.rollout_batch(w, DT, out=out),
                        {key: (3, steps, WIDTHS[key]) for key in POSE_KEYS}, "rollout_batch")
    # Weights inside an out array's memory: read while written.
    good = empty_pose_out(3, steps)
    buffer = np.zeros((3, steps, 3))
    aliased = buffer.reshape(-1)[:w.size].reshape(w.shape)
    aliased[...] = w
    one_line_error(lambda: dmp.rollout_batch(aliased, DT, out={**good, "velocity": buffer}),
                   r"out\['velocity'\] shares memory with weights")
    np.testing.assert_array_equal(aliased, w)


def test_out_is_keyword_only(dmp):
    with pytest.raises(TypeError):
        dmp.rollout_batch(weights(dmp), DT, None, {})


@pytest.fixture()
def movement(ur5, joints, dmp):
    task = pi2kcca.Task(via_points=[], robot=ur5, acceleration_weight=1.0, goal_weight=1e6)
    via = pi2kcca.ViaPose(time=0.2, position=[0.25, -0.45, 0.35], orientation=[0.0, 1.0, 0.0, 0.0], weight=1e6)
    return pi2kcca.TaskSpaceMovement(dmp, ur5, task, [via], joints[0], joints[-1])


def test_costs_out_is_filled_in_place_and_returned(movement, dmp):
    w = weights(dmp)
    fresh = movement.costs(w, DT)
    out = {"per_step": np.full(fresh["per_step"].shape, np.nan), "terms": np.full(fresh["terms"].shape, np.nan)}
    arrays = dict(out)
    result = movement.costs(w, DT, out=out)
    assert result is out
    for key in ("per_step", "terms"):
        assert result[key] is arrays[key]
        np.testing.assert_array_equal(result[key], fresh[key])
    assert result["notes"] == fresh["notes"]
    # Independent of the binding's copy: per_step sums to the terms' totals per rollout.
    np.testing.assert_allclose(result["per_step"].sum(axis=0), result["terms"].sum(axis=1), rtol=1e-12)


def test_bad_costs_out_is_a_one_line_invalid_argument(movement, dmp):
    w = weights(dmp)
    fresh = movement.costs(w, DT)
    check_bad_out_dicts(lambda out: movement.costs(w, DT, out=out),
                        {"per_step": fresh["per_step"].shape, "terms": fresh["terms"].shape}, "costs")
