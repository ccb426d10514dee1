"""Learning in task space (docs/design.md §2): the learner's costs of a pose DMP followed by
IK equal the costs computed independently from the IK'd joint trajectory (numpy, SciPy's
rotations); a rollout that leaves the UR5's reach stops the arm at its first unreachable
step, as documented; the fourth experiment (configs/ur5_via_pose.yaml) learns the via pose."""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import pi2kcca
from pi2kcca.config import load_config
from pi2kcca.experiment import build, run_experiment

DT = 0.004
CONFIGS = Path(__file__).resolve().parent.parent / "configs"
WEIGHTS = dict(acceleration_weight=1.0, goal_weight=1e6, control_weight=1e-8)
VIA = dict(time=0.2, position=[0.25, -0.45, 0.35], orientation=[0.0, 1.0, 0.0, 0.0], weight=1e6,
           orientation_weight=3e5)


@pytest.fixture(scope="module")
def ur5():
    return pi2kcca.Robot.from_urdf(pi2kcca.robot_path("ur5"))


@pytest.fixture(scope="module")
def small_case(ur5):
    """A pose DMP fitted to a 0.4 s UR5 tool path, and its movement with one via pose."""
    joints = pi2kcca.minimum_jerk([0.3, -1.2, 1.4, -1.5, -1.4, 0.2], [1.1, -0.8, 0.9, -1.9, -1.7, 0.9], 0.4, DT)
    frames = np.asarray(ur5.fk_frame_batch(joints))
    options = pi2kcca.DmpOptions(n_basis=6, forcing_scaling="none")
    dmp = pi2kcca.PoseDmp.fit(frames[:, :3, 3], Rotation.from_matrix(frames[:, :3, :3]).as_quat(), DT, options)
    task = pi2kcca.Task(via_points=[], robot=ur5, **WEIGHTS)
    movement = pi2kcca.TaskSpaceMovement(dmp, ur5, task, [pi2kcca.ViaPose(**VIA)], joints[0], joints[-1])
    return joints, dmp, movement


def independent_costs(ur5, dmp, weights, seed_joints, goal_joints):
    """Per rollout: (acceleration, via, goal) from its poses → IK per step → numpy/SciPy."""
    poses = dmp.rollout_batch(weights, DT)
    out = []
    for r in range(weights.shape[0]):
        q = pi2kcca.joints_along_poses(ur5, poses["position"][r], poses["quaternion"][r], DT, seed_joints,
                                       pi2kcca.IkOptions(random_restarts=0))
        out.append(costs_of_joints(ur5, q["position"], q["acceleration"], goal_joints))
    return np.array(out)


def costs_of_joints(ur5, position, acceleration, goal_joints):
    step = int(np.floor(VIA["time"] / DT + 0.5))
    frame = ur5.fk_frame(position[step])
    angle = (Rotation.from_matrix(frame[:3, :3]) * Rotation.from_quat(VIA["orientation"]).inv()).magnitude()
    via = VIA["weight"] * np.sum((frame[:3, 3] - VIA["position"]) ** 2) + VIA["orientation_weight"] * angle ** 2
    return (WEIGHTS["acceleration_weight"] * DT * np.sum(acceleration ** 2), via,
            WEIGHTS["goal_weight"] * np.sum((position[-1] - goal_joints) ** 2))


def test_batch_costs_equal_the_costs_of_the_ik_joints(ur5, small_case):
    joints, dmp, movement = small_case
    rng = np.random.default_rng(3)
    weights = dmp.weights[None] + rng.normal(0.0, 2.0, (4, 6, dmp.n_basis))
    got = movement.costs(weights, DT)
    expected = independent_costs(ur5, dmp, weights, joints[0], joints[-1])
    names = list(pi2kcca.Task.term_names)
    terms = got["terms"][:, [names.index("acceleration"), names.index("via"), names.index("goal")]]
    np.testing.assert_allclose(terms, expected, rtol=1e-9)
    np.testing.assert_allclose(got["per_step"].sum(axis=0), expected.sum(axis=1), rtol=1e-9)
    assert got["notes"] == []


def test_learning_curve_cost_is_the_cost_of_the_ik_joints(ur5, small_case):
    joints, dmp, movement = small_case
    history = pi2kcca.Learner(movement, None, method="pi2-cma", updates=3, dt=DT, sigma=2.0).run(seed=5)
    steps = history.final["time"].size
    for u in (0, 3):
        theta = history.weights[u]
        acceleration, via, goal = independent_costs(ur5, dmp, theta[None], joints[0], joints[-1])[0]
        # Eq. 4's control cost of the noise-free rollout: ½ r Σ_d θ_dᵀθ_d at every step.
        control = 0.5 * WEIGHTS["control_weight"] * np.sum(theta ** 2) * steps
        assert history.cost[u] == pytest.approx(acceleration + via + goal + control, rel=1e-9)
    final = costs_of_joints(ur5, history.final["position"], history.final["acceleration"], joints[-1])
    assert history.cost_terms[-1][:3].sum() == pytest.approx(sum(final), rel=1e-9)


def test_an_unreachable_rollout_stops_the_arm_and_is_costed_as_such(ur5, small_case):
    joints, dmp, movement = small_case
    weights = np.repeat(dmp.weights[None], 2, axis=0)
    weights[1, 0] += 4000.0  # pushes x far beyond the UR5's reach (about 0.95 m)
    got = movement.costs(weights, DT)
    assert len(got["notes"]) == 1 and got["notes"][0].startswith("rollout 1: ")
    assert "steps held (the arm stops at the first unreachable one): pose step" in got["notes"][0]
    first = int(got["notes"][0].split("pose step ")[1].split()[0])
    held = int(got["notes"][0].split(": ")[1].split()[0])
    poses = dmp.rollout_batch(weights[1:], DT)
    steps = poses["position"].shape[1]
    assert held == steps - first and 0 < first < steps
    # The documented behaviour, built independently: IK up to the first unreachable step,
    # then the last reachable joints held to the end; costs of that joint trajectory.
    reached = pi2kcca.joints_along_poses(ur5, poses["position"][0, :first], poses["quaternion"][0, :first], DT,
                                         joints[0], pi2kcca.IkOptions(random_restarts=0))["position"]
    with pytest.raises(pi2kcca.IkError, match=f"pose step {first} of {steps}"):
        pi2kcca.joints_along_poses(ur5, poses["position"][0], poses["quaternion"][0], DT, joints[0],
                                   pi2kcca.IkOptions(random_restarts=0))
    position = np.vstack([reached, np.repeat(reached[-1:], steps - first, axis=0)])
    velocity = np.gradient(position, DT, axis=0, edge_order=1)
    acceleration = np.gradient(velocity, DT, axis=0, edge_order=1)
    names = list(pi2kcca.Task.term_names)
    terms = got["terms"][1, [names.index("acceleration"), names.index("via"), names.index("goal")]]
    np.testing.assert_allclose(terms, costs_of_joints(ur5, position, acceleration, joints[-1]), rtol=1e-9)
    # The reachable rollout's costs do not depend on its neighbour.
    np.testing.assert_allclose(got["terms"][0], movement.costs(weights[:1], DT)["terms"][0], rtol=0, atol=0)


def test_learning_with_unreachable_rollouts_runs_and_logs_them(small_case):
    _, _, movement = small_case
    history = pi2kcca.Learner(movement, None, method="pi2", updates=2, dt=DT, sigma=3000.0).run(seed=1)
    assert np.all(np.isfinite(history.cost))
    held = [line for line in history.log if "steps held" in line]
    assert held and all(line.startswith("update ") for line in held)


def test_learner_rejects_a_task_beside_a_movement(ur5, small_case):
    _, _, movement = small_case
    with pytest.raises(pi2kcca.InvalidArgument, match="task must be None"):
        pi2kcca.Learner(movement, pi2kcca.Task(via_points=[]), dt=DT)


def via_pose_errors(robot, joints, via):
    """(mm, deg) of the tool at the via time from the via pose."""
    frame = robot.fk_frame(joints[int(np.floor(via.time / 0.002 + 0.5))])
    angle = (Rotation.from_matrix(frame[:3, :3]) * Rotation.from_quat(via.orientation).inv()).magnitude()
    return 1000 * np.linalg.norm(frame[:3, 3] - via.target), np.degrees(angle)


def test_the_fourth_experiment_learns_the_via_pose(tmp_path):
    """PI² over 5 seeds with the config's own settings: every seed's final via pose error,
    in position and in orientation, is at least 10× below the demonstration's. (PI²-CMA
    does not learn it on every seed within the config's 100 updates: README, task space.)"""
    config = load_config(CONFIGS / "ur5_via_pose.yaml").with_overrides(methods=["pi2"], seeds=5)
    experiment = build(config, CONFIGS / "ur5_via_pose.yaml")
    via = config.task.via_points[0]
    before = via_pose_errors(experiment.robot, experiment.fitted_joints(), via)
    out = run_experiment(config, out=tmp_path / "out", workers=2, progress=False)
    summary = json.loads((out / "summary.json").read_text())
    assert [m["space"] for m in summary["via_points"]] == ["cartesian", "orientation"]
    for run in summary["runs"]:
        millimetres, degrees = run["via_errors"]
        assert millimetres < before[0] / 10 and degrees < before[1] / 10, (run["seed"], before, run["via_errors"])
    assert (out / "plots" / "tool_path.png").is_file() and (out / "report.html").is_file()


def pose_config_variant(tmp_path: Path, change) -> Path:
    """configs/ur5_via_pose.yaml with `change(data)` applied (URDF path made absolute)."""
    import yaml

    data = yaml.safe_load((CONFIGS / "ur5_via_pose.yaml").read_text())
    data["robot"]["urdf"] = str(CONFIGS.parent / "robots" / "ur5.urdf")
    data.pop("output")
    change(data)
    path = tmp_path / "variant.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def _via(key, value):
    def change(data):
        data["task"]["via_points"][0][key] = value
    return change


def _joint_space(data):
    data["dmp"]["space"] = "joint"


def _no_robot(data):
    del data["robot"]


def _two_demonstrations(data):
    data["demonstration"] = [data["demonstration"], data["demonstration"]]


def _drop_orientation_weight(data):
    del data["task"]["via_points"][0]["orientation_weight"]


@pytest.mark.parametrize("change, expected", [
    (lambda d: d["dmp"].update(space="cartesian"), "dmp.space: input should be 'joint' or 'task'"),
    (_joint_space, "task.via_points[0].orientation: needs dmp.space: task"),
    (_no_robot, "dmp.space: task needs a robot"),
    (_two_demonstrations, "demonstration: dmp.space task takes one demonstration"),
    (_drop_orientation_weight, "task.via_points[0].orientation_weight: required with orientation"),
    (_via("orientation", [0.0, 0.0, 0.0, 0.0]), "task.via_points[0].orientation: must not be the zero quaternion"),
    (_via("orientation", [0.0, 1.0, 0.0]), "task.via_points[0].orientation: list should have at least 4 items"),
    (_via("space", "joint"), "task.via_points[0].orientation: needs space: cartesian"),
    (lambda d: d["learner"].update(sigma=[1.0, 2.0]), "learner.sigma: needs one value or one per DOF (6)"),
    (lambda d: d["report"].update(via_tolerance_deg=0), "report.via_tolerance_deg: input should be greater than 0"),
])
def test_task_space_keys_are_validated(change, expected, tmp_path):
    from pi2kcca.config import ConfigError

    path = pose_config_variant(tmp_path, change)
    with pytest.raises(ConfigError, match=expected.replace("[", r"\[").replace("]", r"\]").replace("(", r"\(")
                       .replace(")", r"\)")):
        build(load_config(path), path)


def test_orientation_weight_alone_is_refused(tmp_path):
    from pi2kcca.config import ConfigError

    path = pose_config_variant(tmp_path, lambda d: d["task"]["via_points"][0].pop("orientation"))
    with pytest.raises(ConfigError, match=r"task.via_points\[0\].orientation_weight: only allowed with orientation"):
        load_config(path)
