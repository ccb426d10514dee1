"""The demonstrated movement(s) of an experiment, from its config: each a minimum-jerk
joint trajectory between a start and a goal (each given in joint space or as a tool
position solved by IK), or a CSV file of joint positions."""
from __future__ import annotations

from pathlib import Path
from typing import Any, Optional

import numpy as np

from . import _core
from .config import DemonstrationConfig, DmpConfig, ExperimentConfig, PointConfig
from .config_errors import ConfigError


def build_demonstrations(config: ExperimentConfig, robot: Optional[Any], source: Path) -> list[np.ndarray]:
    """Every demonstration of the config (one, or the list), each (steps, dofs); all must
    have as many joints as the first."""
    demos = [build_demonstration(demo, config.dmp, robot, source, config.demonstration_key(i))
             for i, demo in enumerate(config.demonstrations)]
    for i, demo in enumerate(demos):
        if demo.shape[1] != demos[0].shape[1]:
            raise ConfigError(source, config.demonstration_key(i),
                              f"has {demo.shape[1]} joints, {config.demonstration_key(0)} {demos[0].shape[1]}")
    return demos


def build_demonstration(demo: DemonstrationConfig, dmp: DmpConfig, robot: Optional[Any],
                        source: Path, where: str = "demonstration") -> np.ndarray:
    """Joint positions (steps, dofs) sampled every ``dmp.dt`` over ``dmp.duration``;
    ``where`` is the demonstration's key path in error messages."""
    if demo.kind == "csv":
        return load_csv_demonstration(Path(demo.csv), dmp, source, where)
    start = point_joints(demo.start, robot, f"{where}.start", source)
    goal = point_joints(demo.goal, robot, f"{where}.goal", source)
    if start.size != goal.size:
        raise ConfigError(source, f"{where}.goal", f"has {goal.size} joints, the start {start.size}")
    return _core.minimum_jerk(start, goal, dmp.duration, dmp.dt)


def point_joints(point: PointConfig, robot: Optional[Any], where: str, source: Path) -> np.ndarray:
    """Joint vector of a start or goal; a Cartesian one by IK from its seed."""
    if point.space == "joint":
        joints = np.asarray(point.joints, dtype=float)
        check_joint_count(joints.size, robot, f"{where}.joints", source)
        return joints
    check_joint_count(len(point.ik_seed), robot, f"{where}.ik_seed", source)
    try:
        return np.asarray(robot.ik(point.position, point.ik_seed), dtype=float)
    except (_core.IkError, _core.InvalidArgument) as exc:
        raise ConfigError(source, f"{where}.position", f"no IK solution from ik_seed: {exc}") from None


def check_joint_count(count: int, robot: Optional[Any], where: str, source: Path) -> None:
    if robot is not None and count != robot.n_joints:
        raise ConfigError(source, where, f"has {count} values, the robot has {robot.n_joints} joints")


def load_csv_demonstration(path: Path, dmp: DmpConfig, source: Path, where: str = "demonstration") -> np.ndarray:
    """A CSV of one row per time step (every dmp.dt) and one column per joint; a first
    row of column names is allowed. Its length must match dmp.duration."""
    try:
        with path.open() as file:
            skip = 1 if _is_header(file.readline()) else 0
        data = np.loadtxt(path, delimiter=",", skiprows=skip, ndmin=2)
    except (OSError, ValueError) as exc:
        raise ConfigError(source, f"{where}.csv", f"cannot read {path}: {exc}") from None
    expected = int(round(dmp.duration / dmp.dt)) + 1
    if data.shape[0] != expected or not np.all(np.isfinite(data)):
        raise ConfigError(source, f"{where}.csv",
                          f"{path} must hold {expected} finite rows (duration/dt + 1), has {data.shape[0]}")
    return data


def _is_header(line: str) -> bool:
    """A first line that is not all numbers names the columns."""
    try:
        [float(cell) for cell in line.split(",")]
    except ValueError:
        return True
    return False
