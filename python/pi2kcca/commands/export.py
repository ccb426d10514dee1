"""``pi2kcca-cli export RESULTS --method M --seed K --format csv|json|ros-yaml``: one run's
learned movement as a file a robot controller can play, resampled at ``--rate`` Hz and
checked against the URDF's joint limits (a violation names its step and joint, and no
file is written unless ``--ignore-limits``)."""
from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

from .. import run_store
from ..errors import BadInput
from ..export import FORMATS, SUFFIXES, format_text, learned_trajectory, limit_violations, resample, summarise
from .arguments import method_list


def positive_rate(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not (value > 0 and math.isfinite(value)):
        raise argparse.ArgumentTypeError(f"must be a positive finite rate in Hz: {text}")
    return value


def non_negative_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not an integer: {text!r}") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be >= 0: {value}")
    return value


def single_method(text: str) -> str:
    methods = method_list(text)
    if len(methods) != 1:
        raise argparse.ArgumentTypeError(f"one method, not {len(methods)}: {text!r}")
    return methods[0]


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("export", help="write one run's learned movement as CSV, JSON or ROS "
                                      "JointTrajectory YAML, checked against the joint limits")
    p.add_argument("results", type=Path, help="results folder written by `run`")
    p.add_argument("--method", type=single_method, required=True, help="e.g. pi2-cma")
    p.add_argument("--seed", type=non_negative_int, required=True, help="seed of the run")
    p.add_argument("--format", choices=FORMATS, default="csv", help="file format (default: csv)")
    p.add_argument("--rate", type=positive_rate, default=100.0,
                   help="sampling rate in Hz (default: 100); the last point is the movement's end")
    p.add_argument("--out", type=Path,
                   help="output file (default: RESULTS/export/<method>_seed_<K>.<csv|json|yaml>)")
    p.add_argument("--ignore-limits", action="store_true",
                   help="write the file even when a joint limit is violated (violations are listed)")
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    trajectory, robot = learned_trajectory(args.results, args.method, args.seed)
    trajectory = resample(trajectory, args.rate)
    violations = [] if robot is None else limit_violations(trajectory, robot.limits)
    if violations and not args.ignore_limits:
        raise BadInput(f"{len(violations)} joint limit violation(s), the first at "
                       f"{violations[0].describe()}; nothing written (--ignore-limits writes anyway)")
    for line in summarise(violations):
        print(f"warning: {line}", file=sys.stderr)
    out = args.out or (args.results / "export" / f"{args.method}_seed_{args.seed}{SUFFIXES[args.format]}")
    run_store.write_text_atomically(out, format_text(trajectory, args.format))
    checked = "no robot in the config: limits not checked" if robot is None else \
        f"{len(violations)} limit violation(s)"
    print(f"wrote {out} ({len(trajectory.time)} points at {args.rate:g} Hz, {checked})")
    return 0
