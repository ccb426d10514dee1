"""A learned movement as a file a robot controller can play: CSV, JSON, or YAML shaped
like ROS 2's ``trajectory_msgs/JointTrajectory`` (joint names, and per point
``time_from_start``, positions, velocities, accelerations), resampled at a chosen rate and
checked against the URDF's joint position and velocity limits.

``read_trajectory`` parses each format back, so an exported file can be verified.
"""
from __future__ import annotations

import csv
import io
import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Optional

import numpy as np
import yaml

from . import run_store
from .errors import BadInput

FORMATS = ("csv", "json", "ros-yaml")
SUFFIXES = {"csv": ".csv", "json": ".json", "ros-yaml": ".yaml"}
# A sample time within this of the movement's end is the end (no extra last point).
_TIME_EPS = 1e-9


@dataclass(frozen=True)
class JointTrajectory:
    """Samples of a joint movement: time (n,), positions/velocities/accelerations (n, D)."""

    joint_names: list[str]
    time: np.ndarray
    positions: np.ndarray
    velocities: np.ndarray
    accelerations: np.ndarray


@dataclass(frozen=True)
class LimitViolation:
    """Joint ``joint`` exceeds its ``kind`` ("position" or "velocity") limit at ``step``."""

    step: int
    time: float
    joint: str
    kind: str
    value: float
    limit: float

    def describe(self) -> str:
        """The violation in words, e.g. "step 12 (t = 0.12 s): joint q2 velocity ..."."""
        return (f"step {self.step} (t = {self.time:.6g} s): joint {self.joint} {self.kind} "
                f"{self.value:.6g} beyond its limit {self.limit:.6g}")


def sample_times(duration: float, rate: float) -> np.ndarray:
    """0, 1/rate, 2/rate, … up to ``duration``, and ``duration`` itself as the last time."""
    count = int(math.floor(duration * rate + _TIME_EPS))
    times = np.arange(count + 1) / rate
    if duration - times[-1] > _TIME_EPS:
        times = np.append(times, duration)
    return times


def resample(trajectory: JointTrajectory, rate: float) -> JointTrajectory:
    """The movement at ``rate`` Hz. Positions and velocities by cubic Hermite interpolation
    (each with its derivative), accelerations linearly; a time on the original grid gets
    exactly the original sample."""
    time = trajectory.time
    new_time = sample_times(float(time[-1] - time[0]), rate) + time[0]
    # A time within rounding of an original sample is that sample (1000 Hz on a 1 ms grid
    # gives the very samples, not k/1000 s one ulp beside n·dt).
    nearest = np.clip(np.searchsorted(time, new_time), 1, len(time) - 1)
    nearest -= np.abs(time[nearest - 1] - new_time) < np.abs(time[nearest] - new_time)
    new_time = np.where(np.abs(time[nearest] - new_time) < _TIME_EPS, time[nearest], new_time)
    # Interval of each new time: time[i] <= t <= time[i + 1].
    i = np.clip(np.searchsorted(time, new_time, side="right") - 1, 0, len(time) - 2)
    h = (time[i + 1] - time[i])[:, None]
    u = ((new_time - time[i])[:, None]) / h

    def hermite(value: np.ndarray, slope: np.ndarray) -> np.ndarray:
        h00, h10 = 2 * u**3 - 3 * u**2 + 1, u**3 - 2 * u**2 + u
        h01, h11 = -2 * u**3 + 3 * u**2, u**3 - u**2
        return h00 * value[i] + h10 * h * slope[i] + h01 * value[i + 1] + h11 * h * slope[i + 1]

    acc = trajectory.accelerations
    return JointTrajectory(
        trajectory.joint_names, new_time,
        hermite(trajectory.positions, trajectory.velocities),
        hermite(trajectory.velocities, acc),
        (1 - u) * acc[i] + u * acc[i + 1])


def limit_violations(trajectory: JointTrajectory, limits: Any) -> list[LimitViolation]:
    """Every (step, joint) outside [lower, upper] or faster than the velocity limit, in
    step order. A velocity limit of 0 in a URDF means none is given and is not checked."""
    found = []
    for step, t in enumerate(trajectory.time):
        for j, name in enumerate(trajectory.joint_names):
            q, qd = trajectory.positions[step, j], trajectory.velocities[step, j]
            if q > limits.upper[j]:
                found.append(LimitViolation(step, float(t), name, "position", float(q), float(limits.upper[j])))
            elif q < limits.lower[j]:
                found.append(LimitViolation(step, float(t), name, "position", float(q), float(limits.lower[j])))
            if limits.velocity[j] > 0 and abs(qd) > limits.velocity[j]:
                found.append(LimitViolation(step, float(t), name, "velocity", float(qd),
                                            float(math.copysign(limits.velocity[j], qd))))
    return found


def summarise(violations: list[LimitViolation]) -> list[str]:
    """One line per joint and kind of limit: how many steps, and the first of them."""
    groups: dict[tuple[str, str], list[LimitViolation]] = {}
    for violation in violations:
        groups.setdefault((violation.joint, violation.kind), []).append(violation)
    return [f"{len(group)} step(s) beyond the {kind} limit of joint {joint}, the first: {group[0].describe()}"
            for (joint, kind), group in groups.items()]


def format_text(trajectory: JointTrajectory, fmt: str) -> str:
    """The file's text in ``fmt`` (one of FORMATS). Floats are written exactly (repr)."""
    if fmt == "csv":
        return _csv_text(trajectory)
    if fmt == "json":
        return json.dumps({"joint_names": trajectory.joint_names, "points": _points(trajectory, _seconds)},
                          indent=1) + "\n"
    if fmt == "ros-yaml":
        message = {"header": {"stamp": {"sec": 0, "nanosec": 0}, "frame_id": ""},
                   "joint_names": trajectory.joint_names, "points": _points(trajectory, _duration)}
        return yaml.safe_dump(message, sort_keys=False, default_flow_style=None)
    raise BadInput(f"--format: unknown format {fmt!r}; choose from {', '.join(FORMATS)}")


def read_trajectory(path: Path, fmt: Optional[str] = None) -> JointTrajectory:
    """Parses a file written by ``format_text``; ``fmt`` defaults from the suffix."""
    path = Path(path)
    fmt = fmt or {suffix: name for name, suffix in SUFFIXES.items()}.get(path.suffix)
    text = path.read_text()
    if fmt == "csv":
        return _from_csv(text)
    if fmt == "json":
        data = json.loads(text)
        return _from_points(data["joint_names"], data["points"], lambda t: float(t))
    if fmt == "ros-yaml":
        data = yaml.safe_load(text)
        return _from_points(data["joint_names"], data["points"], lambda d: d["sec"] + 1e-9 * d["nanosec"])
    raise BadInput(f"{path}: cannot tell the format (use .csv, .json or .yaml)")


def learned_trajectory(results: Path, method: str, seed: int) -> tuple[JointTrajectory, Optional[Any]]:
    """The learned movement of one run of a results folder and the robot of its config
    (None without one: joints are then named q1, q2, …)."""
    from . import _core
    from .config import load_config

    results = Path(results)
    if not (results / run_store.CONFIG_FILE).is_file():
        raise BadInput(f"{results}: not a results folder (no {run_store.CONFIG_FILE})")
    if not run_store.is_finished(results, method, seed):
        raise BadInput(f"{results}: no finished run of method {method} with seed {seed}")
    config = load_config(results / run_store.CONFIG_FILE)
    robot = None if config.robot is None else _core.Robot.from_urdf(
        config.robot.urdf, base=config.robot.base, tip=config.robot.tip)
    final = run_store.load_run(results, method, seed).final
    dofs = final["position"].shape[1]
    names = list(robot.joint_names) if robot is not None else [f"q{j + 1}" for j in range(dofs)]
    return JointTrajectory(names, final["time"], final["position"], final["velocity"],
                           final["acceleration"]), robot


def _seconds(t: float) -> float:
    return float(t)


def _duration(t: float) -> dict[str, int]:
    """builtin_interfaces/Duration of ``t`` seconds, to the nearest nanosecond."""
    total = int(round(t * 1e9))
    return {"sec": total // 1_000_000_000, "nanosec": total % 1_000_000_000}


def _points(trajectory: JointTrajectory, time_of: Any) -> list[dict[str, Any]]:
    return [{"positions": [float(v) for v in trajectory.positions[n]],
             "velocities": [float(v) for v in trajectory.velocities[n]],
             "accelerations": [float(v) for v in trajectory.accelerations[n]],
             "time_from_start": time_of(t)}
            for n, t in enumerate(trajectory.time)]


def _from_points(names: list[str], points: list[dict[str, Any]], seconds_of: Any) -> JointTrajectory:
    column = lambda key: np.array([p[key] for p in points], dtype=float).reshape(len(points), len(names))  # noqa: E731
    return JointTrajectory(list(names), np.array([seconds_of(p["time_from_start"]) for p in points]),
                           column("positions"), column("velocities"), column("accelerations"))


def _csv_text(trajectory: JointTrajectory) -> str:
    names = trajectory.joint_names
    header = (["time"] + [f"{n}_position" for n in names] + [f"{n}_velocity" for n in names]
              + [f"{n}_acceleration" for n in names])
    table = np.column_stack([trajectory.time, trajectory.positions, trajectory.velocities,
                             trajectory.accelerations])
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(header)
    writer.writerows([repr(float(v)) for v in row] for row in table)
    return buffer.getvalue()


def _from_csv(text: str) -> JointTrajectory:
    rows = list(csv.reader(io.StringIO(text)))
    header, table = rows[0], np.array(rows[1:], dtype=float)
    names = [column[: -len("_position")] for column in header if column.endswith("_position")]
    dofs = len(names)
    return JointTrajectory(names, table[:, 0], table[:, 1:1 + dofs], table[:, 1 + dofs:1 + 2 * dofs],
                           table[:, 1 + 2 * dofs:1 + 3 * dofs])
