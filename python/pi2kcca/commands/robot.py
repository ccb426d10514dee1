"""``pi2kcca-cli robot URDF``: print a URDF chain (joints, types, limits) and the tool pose
for given joints."""
from __future__ import annotations

import argparse
import os

import numpy as np

from .._core import InvalidArgument, Robot
from ..errors import BadInput, bad_input_from
from ..robot_files import packaged_robots, robot_path


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "robot",
        help="print a URDF's kinematic chain and the tool pose",
        description=__doc__.splitlines()[0],
    )
    parser.add_argument("urdf", metavar="URDF", help="a URDF file, or a packaged robot: "
                        + ", ".join(packaged_robots()))
    parser.add_argument("--base", help="base link of the chain (default: the URDF root)")
    parser.add_argument("--tip", help="tip link of the chain (default: the single moving leaf)")
    parser.add_argument("--joints", metavar="Q1,Q2,...",
                        help="joint values in rad (m for prismatic joints), comma separated, e.g. "
                        "--joints -0.5,0,0,0 (default: all zero)")
    parser.set_defaults(handler=run)


def _urdf_path(argument: str) -> str:
    # A packaged robot's name works as well as a path, unless a file of that name exists.
    if not os.path.exists(argument) and argument in packaged_robots():
        return str(robot_path(argument))
    return argument


def _joints(text: str | None, robot: Robot) -> np.ndarray:
    if text is None:
        return np.zeros(robot.n_joints)
    try:
        q = np.array([float(value) for value in text.split(",")])
    except ValueError:
        raise BadInput(f"--joints: '{text}' is not a comma-separated list of numbers") from None
    if q.size != robot.n_joints:
        raise BadInput(f"--joints: {q.size} values given; the chain {robot.base_link} -> "
                       f"{robot.tip_link} has {robot.n_joints} joints")
    return q


def _describe(robot: Robot, q: np.ndarray) -> str:
    limits = robot.limits
    lines = [f"chain {robot.base_link} -> {robot.tip_link}: {robot.n_joints} joints",
             f"  {'#':>2}  {'joint':<24} {'type':<11} {'lower':>10} {'upper':>10} {'velocity':>10}"]
    for i, (name, kind) in enumerate(zip(robot.joint_names, robot.joint_types)):
        lines.append(f"  {i + 1:>2}  {name:<24} {kind:<11} {limits.lower[i]:>10.4f} "
                     f"{limits.upper[i]:>10.4f} {limits.velocity[i]:>10.4f}")
    frame = robot.fk_frame(q)
    lines.append("joints: " + " ".join(f"{value:.6g}" for value in q)
                 + ("" if robot.within_limits(q) else "  (outside the joint limits)"))
    lines.append("tool point (m): " + " ".join(f"{value:.6f}" for value in frame[:3, 3]))
    lines.append("tool frame:")
    lines.extend("  " + " ".join(f"{value:>10.6f}" for value in row) for row in frame)
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    try:
        robot = Robot.from_urdf(_urdf_path(args.urdf), base=args.base, tip=args.tip)
    except InvalidArgument as exc:  # UrdfError messages already name the file
        raise BadInput(str(exc)) from None
    q = _joints(args.joints, robot)
    try:
        report = _describe(robot, q)
    except InvalidArgument as exc:  # NaN or inf among the joints
        raise bad_input_from(exc, "--joints") from None
    print(report)
    return 0
