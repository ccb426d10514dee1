"""``pi2kcca-cli run CONFIG``: every method × seed of an experiment, then its report."""
from __future__ import annotations

import argparse
import json
import os
from pathlib import Path

from ..config import load_config
from ..experiment import run_experiment
from ..report import console_lines
from .arguments import method_list, non_negative_int, positive_int


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("run", help="run an experiment config (methods × seeds), write results and report")
    p.add_argument("config", type=Path, help="experiment YAML file (see configs/template.yaml)")
    p.add_argument("--seeds", type=positive_int, help="number of seeds (default: the config's)")
    p.add_argument("--first-seed", type=non_negative_int,
                   help="run seeds N … N+seeds-1, e.g. fresh seeds to confirm a finding (default: the config's, 0)")
    p.add_argument("--methods", type=method_list, help="comma-separated, e.g. pi2,pi2-cma,pi2-kcca")
    p.add_argument("--updates", type=positive_int, help="updates per run (default: the config's)")
    p.add_argument("--out", type=Path, help="results folder (default: the config's output)")
    p.add_argument("--workers", type=positive_int, default=os.cpu_count() or 1,
                   help="parallel processes (default: all cores); results do not depend on it")
    p.add_argument("--quiet", action="store_true", help="no progress output")
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    config = load_config(args.config)
    out = run_experiment(config, methods=args.methods, seeds=args.seeds, out=args.out,
                         workers=args.workers, updates=args.updates, progress=not args.quiet,
                         source=args.config, first_seed=args.first_seed)
    print("\n".join(console_lines(json.loads((out / "summary.json").read_text()), out)))
    return 0
