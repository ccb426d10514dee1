"""``pi2kcca-cli validate CONFIG``: checks a config as ``run`` would, without learning."""
from __future__ import annotations

import argparse
from pathlib import Path

from ..config import load_config
from ..experiment import build
from ..formatting import count


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("validate", help="check an experiment config (types, ranges, files, robot, IK)")
    p.add_argument("config", type=Path, help="experiment YAML file")
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    experiment = build(load_config(args.config), args.config)
    config = experiment.config
    steps, dofs = experiment.demonstration.shape
    robot = f"{experiment.robot.n_joints}-joint robot, " if experiment.robot is not None else ""
    print(f"{args.config}: valid ({robot}{count(dofs, 'DOF')}, {count(steps, 'step')}, "
          f"{count(len(config.task.via_points), 'via-point')}, methods {', '.join(config.learner.methods)}, "
          f"{count(config.seeds, 'seed')} × {count(config.learner.updates, 'update')})")
    return 0
