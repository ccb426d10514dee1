"""`pi2kcca-cli export`: each format parses back to the exported trajectory, resampling is
exact where it must be, and limit violations are found at the right step and joint."""
from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest
import yaml

import pi2kcca
from conftest import CONFIGS
from pi2kcca.cli import main
from pi2kcca.export import (FORMATS, JointTrajectory, format_text, learned_trajectory, limit_violations,
                            read_trajectory, resample, sample_times)


@pytest.fixture(scope="module")
def results(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("export") / "results"
    assert main(["run", str(CONFIGS / "scara_via_one.yaml"), "--out", str(out), "--quiet", "--seeds", "1",
                 "--updates", "2", "--methods", "pi2-cma", "--workers", "1"]) == 0
    return out


def cubic_trajectory(time: np.ndarray) -> JointTrajectory:
    """Two joints moving along cubics, with exact derivatives."""
    c = np.array([[0.1, -0.3], [1.0, 0.5], [-2.0, 0.25], [3.0, -1.5]])  # rows: t^0 .. t^3
    powers = np.stack([np.ones_like(time), time, time**2, time**3], axis=1)
    d1 = np.stack([np.zeros_like(time), np.ones_like(time), 2 * time, 3 * time**2], axis=1)
    d2 = np.stack([np.zeros_like(time), np.zeros_like(time), 2 * np.ones_like(time), 6 * time], axis=1)
    return JointTrajectory(["a", "b"], time, powers @ c, d1 @ c, d2 @ c)


@pytest.mark.parametrize("fmt", FORMATS)
def test_cli_export_parses_back_to_the_learned_movement(results, tmp_path, fmt, capsys):
    out = tmp_path / f"movement.{fmt}"
    assert main(["export", str(results), "--method", "pi2-cma", "--seed", "0", "--format", fmt,
                 "--rate", "1000", "--out", str(out), "--ignore-limits"]) == 0
    back = read_trajectory(out, {"csv": "csv", "json": "json", "ros-yaml": "ros-yaml"}[fmt])
    final = np.load(results / "runs" / "pi2-cma" / "seed_0" / "final.npz")
    assert back.joint_names == list(pi2kcca.Robot.from_urdf(pi2kcca.robot_path("scara")).joint_names)
    # 1000 Hz is the DMP's own grid (dt = 1 ms): the file holds the very samples.
    np.testing.assert_allclose(back.time, final["time"], rtol=0, atol=1e-9 if fmt == "ros-yaml" else 0)
    for key, name in [("position", "positions"), ("velocity", "velocities"), ("acceleration", "accelerations")]:
        np.testing.assert_array_equal(getattr(back, name), final[key])


def test_ros_yaml_has_the_joint_trajectory_message_fields(results, tmp_path):
    out = tmp_path / "movement.yaml"
    assert main(["export", str(results), "--method", "pi2-cma", "--seed", "0", "--format", "ros-yaml",
                 "--rate", "50", "--out", str(out), "--ignore-limits"]) == 0
    message = yaml.safe_load(out.read_text())
    assert set(message) == {"header", "joint_names", "points"}
    assert set(message["points"][0]) == {"positions", "velocities", "accelerations", "time_from_start"}
    # 0.5 s at 50 Hz: 26 points, 20 ms apart.
    assert len(message["points"]) == 26
    assert message["points"][1]["time_from_start"] == {"sec": 0, "nanosec": 20_000_000}
    assert message["points"][-1]["time_from_start"] == {"sec": 0, "nanosec": 500_000_000}


def test_sample_times_end_at_the_movement_end():
    np.testing.assert_allclose(sample_times(0.5, 4.0), [0, 0.25, 0.5])
    np.testing.assert_allclose(sample_times(0.5, 3.0), [0, 1 / 3, 0.5])


def test_resampling_is_exact_for_cubic_positions():
    # Hermite interpolation of a cubic from its values and slopes is the cubic itself;
    # the velocity (a quadratic) likewise, and a linear acceleration too.
    coarse = cubic_trajectory(np.linspace(0.0, 1.0, 11))
    fine = resample(coarse, 37.0)
    exact = cubic_trajectory(fine.time)
    np.testing.assert_allclose(fine.time[-1], 1.0)
    for name in ("positions", "velocities", "accelerations"):
        np.testing.assert_allclose(getattr(fine, name), getattr(exact, name), rtol=0, atol=1e-12)


class Limits:
    def __init__(self, lower, upper, velocity):
        self.lower, self.upper, self.velocity = map(np.asarray, (lower, upper, velocity))


def test_limit_violations_name_the_step_and_joint():
    trajectory = cubic_trajectory(np.linspace(0.0, 1.0, 21))
    positions = trajectory.positions.copy()
    positions[7, 1] = 9.0
    trajectory = JointTrajectory(trajectory.joint_names, trajectory.time, positions,
                                 trajectory.velocities, trajectory.accelerations)
    # Joint a's velocity 1 − 4t + 9t² exceeds 6 from t = 1.0 on (exactly at step 20 only:
    # 6 at t = 1, below before); joint b's position bound 5 is only broken by step 7.
    found = limit_violations(trajectory, Limits([-10, -10], [10, 5], [5.9, 0]))
    velocity_steps = [v.step for v in found if v.kind == "velocity"]
    expected_velocity = [n for n, t in enumerate(trajectory.time) if abs(1 - 4 * t + 9 * t * t) > 5.9]
    assert velocity_steps == expected_velocity and all(v.joint == "a" for v in found if v.kind == "velocity")
    assert [(v.step, v.joint, v.value, v.limit) for v in found if v.kind == "position"] == [(7, "b", 9.0, 5.0)]


def test_cli_export_refuses_a_movement_beyond_the_urdf_limits(results, tmp_path, capsys):
    # The same results read with a URDF whose elbow (joint 2) stops at 0.9 rad and whose
    # velocity limits are lifted (the paper's 0.5 s SCARA movement is faster than the
    # packaged URDF's 3 rad/s: the demonstration itself peaks at 1.875·1.18/0.5 = 4.4 rad/s).
    copy = tmp_path / "results"
    shutil.copytree(results, copy)
    urdf = tmp_path / "scara_tight.urdf"
    text = Path(pi2kcca.robot_path("scara")).read_text()
    urdf.write_text(text.replace('lower="-2.6" upper="2.6"', 'lower="-2.6" upper="0.9"')
                    .replace('velocity="3.0"', 'velocity="100"'))
    config = yaml.safe_load((copy / "config.yaml").read_text())
    config["robot"]["urdf"] = str(urdf)
    (copy / "config.yaml").write_text(yaml.safe_dump(config))

    trajectory, robot = learned_trajectory(copy, "pi2-cma", 0)
    sampled = resample(trajectory, 100.0)
    first = int(np.argmax(sampled.positions[:, 1] > 0.9))
    assert first > 0
    out = tmp_path / "refused.csv"
    assert main(["export", str(copy), "--method", "pi2-cma", "--seed", "0", "--out", str(out)]) == 2
    message = capsys.readouterr().err
    assert f"step {first} " in message and f"joint {robot.joint_names[1]} position" in message
    assert not out.exists()
    assert main(["export", str(copy), "--method", "pi2-cma", "--seed", "0", "--out", str(out),
                 "--ignore-limits"]) == 0
    assert read_trajectory(out).time.size == sampled.time.size


@pytest.mark.parametrize("argv, fragment", [
    (["--method", "pi2", "--seed", "0"], "no finished run of method pi2 with seed 0"),
    (["--method", "pi2-cma", "--seed", "3"], "no finished run of method pi2-cma with seed 3"),
])
def test_cli_export_names_a_missing_run(results, argv, fragment, capsys):
    assert main(["export", str(results), *argv]) == 2
    assert fragment in capsys.readouterr().err


def test_cli_export_rejects_a_bad_rate(results, capsys):
    with pytest.raises(SystemExit) as exit_info:
        main(["export", str(results), "--method", "pi2-cma", "--seed", "0", "--rate", "0"])
    assert exit_info.value.code == 2
    assert "positive finite rate" in capsys.readouterr().err


def test_format_text_rejects_an_unknown_format():
    with pytest.raises(pi2kcca.errors.BadInput, match="unknown format"):
        format_text(cubic_trajectory(np.linspace(0, 1, 3)), "xml")


def test_cli_export_lists_the_packaged_scara_velocity_violations(results, tmp_path, capsys):
    # With the packaged URDF the learned movement is too fast for q2 (see above): the
    # refusal names the first step where |q2'| exceeds 3 rad/s, found here independently.
    trajectory, _ = learned_trajectory(results, "pi2-cma", 0)
    speed = np.abs(resample(trajectory, 200.0).velocities)
    first_step, first_joint = np.argwhere(speed > 3.0)[0]
    assert main(["export", str(results), "--method", "pi2-cma", "--seed", "0", "--rate", "200",
                 "--out", str(tmp_path / "x.json"), "--format", "json"]) == 2
    assert f"step {first_step} " in capsys.readouterr().err
    assert trajectory.joint_names[first_joint] == "q2"
