"""The task-space DMP from Python: a pose DMP fitted to a UR5 tool path (poses from the
robot's FK, orientations compared with SciPy's rotations), batch rollouts, goal change,
and the joint trajectory through IK per step with the unreachable step named."""
from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation, Slerp

import pi2kcca

DT = 0.002


@pytest.fixture(scope="module")
def ur5():
    return pi2kcca.Robot.from_urdf(pi2kcca.robot_path("ur5"))


@pytest.fixture(scope="module")
def tool_path(ur5):
    """(joints, positions, quaternions xyzw) of a minimum-jerk UR5 joint movement."""
    joints = pi2kcca.minimum_jerk([0.3, -1.2, 1.4, -1.5, -1.4, 0.2], [1.1, -0.8, 0.9, -1.9, -1.7, 0.9], 0.5, DT)
    frames = np.array([ur5.fk_frame(q) for q in joints])
    return joints, frames[:, :3, 3], Rotation.from_matrix(frames[:, :3, :3]).as_quat()


def angles_between(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return (Rotation.from_quat(a) * Rotation.from_quat(b).inv()).magnitude()


def test_pose_dmp_reproduces_the_tool_path_and_stays_unit(tool_path):
    _, positions, quaternions = tool_path
    flipped = quaternions.copy()
    flipped[::3] *= -1  # antipodal samples: the same orientations
    options = pi2kcca.DmpOptions(n_basis=20, fit_method="least_squares")
    dmp = pi2kcca.PoseDmp.fit(positions, flipped, DT, options=options)
    out = dmp.rollout(DT)
    assert out["quaternion"].shape == (positions.shape[0], 4)
    np.testing.assert_allclose(np.linalg.norm(out["quaternion"], axis=1), 1.0, atol=1e-12)
    assert np.abs(out["position"] - positions).max() < 2e-3
    assert angles_between(out["quaternion"], quaternions).max() < 1e-2


def test_a_slerp_with_a_nontrivial_profile_is_reproduced():
    # SciPy's slerp between two orientations along a non-trivial profile: minimum jerk,
    # re-timed through a cosine (slow start, fast middle, slow end twice over).
    ends = Rotation.from_euler("xyz", [[0.1, 0.2, 0.3], [1.2, -0.7, 0.4]])
    u = np.linspace(0, 1, 301)
    profile = 0.5 * (1 - np.cos(np.pi * u**3 * (10 - 15 * u + 6 * u**2)))
    quaternions = Slerp([0, 1], ends)(profile).as_quat()
    positions = np.zeros((301, 3))
    dmp = pi2kcca.PoseDmp.fit(positions, quaternions, DT,
                              options=pi2kcca.DmpOptions(n_basis=20, fit_method="least_squares"))
    out = dmp.rollout(DT)
    assert angles_between(out["quaternion"], quaternions).max() < 1e-2
    # A new goal orientation is reached once the movement has settled.
    goal = (Rotation.from_euler("z", 0.5) * ends[1]).as_quat()
    dmp.set_goal([0, 0, 0], goal)
    settled = dmp.rollout(DT, n_steps=601)
    assert angles_between(settled["quaternion"][-1:], goal[None])[0] < 1e-3


def test_batch_rollouts_are_the_single_rollouts(tool_path):
    _, positions, quaternions = tool_path
    dmp = pi2kcca.PoseDmp.fit(positions, quaternions, DT)
    weights = np.stack([dmp.weights, 0.5 * dmp.weights])
    batch = dmp.rollout_batch(weights, DT)
    assert batch["quaternion"].shape == (2, positions.shape[0], 4)
    np.testing.assert_array_equal(batch["quaternion"][0], dmp.rollout(DT)["quaternion"])
    dmp.weights = 0.5 * weights[0]
    np.testing.assert_array_equal(batch["position"][1], dmp.rollout(DT)["position"])
    with pytest.raises(pi2kcca.InvalidArgument, match=r"shape \(rollouts, 6, 10\)"):
        dmp.rollout_batch(np.zeros((2, 5, 10)), DT)


def test_joints_along_poses_reproduces_the_poses(ur5, tool_path):
    joints, positions, quaternions = tool_path
    out = pi2kcca.joints_along_poses(ur5, positions, quaternions, DT, seed=joints[0])
    frames = np.array([ur5.fk_frame(q) for q in out["position"]])
    assert np.abs(frames[:, :3, 3] - positions).max() < 1e-8
    assert angles_between(Rotation.from_matrix(frames[:, :3, :3]).as_quat(), quaternions).max() < 1e-8
    np.testing.assert_allclose(out["velocity"], np.gradient(out["position"], DT, axis=0), atol=1e-9)


def test_an_unreachable_pose_names_its_step(ur5, tool_path):
    joints, positions, quaternions = tool_path
    positions = positions.copy()
    positions[200:] = [2.0, 0.0, 0.3]
    with pytest.raises(pi2kcca.IkError, match=r"pose step 200 of 251 \(t = 0\.4 s"):
        pi2kcca.joints_along_poses(ur5, positions, quaternions, DT, seed=joints[0],
                                   ik_options=pi2kcca.IkOptions(random_restarts=2))
