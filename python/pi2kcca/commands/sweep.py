"""``pi2kcca-cli sweep SWEEP.yaml``: every point × method × seed of a parameter sweep, on
this machine or a Ray cluster, one results folder per point (see configs/sweeps/)."""
from __future__ import annotations

import argparse
import os
from pathlib import Path

from ..backends import BACKENDS
from ..errors import BadInput
from ..sweep import build_points, estimate, pending, run_sweep
from ..sweep_config import Sweep, load_sweep
from .arguments import positive_int


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("sweep", help="run a parameter sweep (points × methods × seeds), locally or on Ray")
    p.add_argument("sweep", type=Path, help="sweep YAML file (see configs/sweeps/template.yaml)")
    p.add_argument("--out", type=Path, help="sweep folder (default: the sweep file's output)")
    p.add_argument("--backend", choices=BACKENDS, default="local",
                   help="local: a process pool on this machine (default); ray: a Ray cluster "
                   "(pip install \"pi2kcca[ray]\")")
    p.add_argument("--address", help="Ray cluster to join: auto, or HOST:PORT of its head; default: start "
                   "a local one of --workers CPUs")
    p.add_argument("--workers", type=positive_int, default=os.cpu_count() or 1,
                   help="local processes, or CPUs of a Ray cluster started here (default: all cores); "
                   "results do not depend on it")
    p.add_argument("--runs-per-task", type=positive_int,
                   help="runs shipped together (default: enough for about 2 s of work per task)")
    p.add_argument("--dry-run", action="store_true",
                   help="validate every point, print points, runs and an estimated time; run nothing")
    p.add_argument("--quiet", action="store_true", help="no progress output")
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    sweep = load_sweep(args.sweep)
    if args.address is not None and args.backend != "ray":
        raise BadInput("--address: only with --backend ray")
    if args.dry_run:
        print(dry_run(sweep, (args.out or sweep.output).resolve(), args.workers))
        return 0
    out = run_sweep(sweep, args.out, backend=args.backend, workers=args.workers, address=args.address,
                    task_size=args.runs_per_task, progress=not args.quiet)
    print(f"wrote {len(sweep.points)} results folders under {out}/points/")
    return 0


def dry_run(sweep: Sweep, out: Path, workers: int) -> str:
    """Points, runs (to do of all) and the estimated time on one core and on ``workers``."""
    experiments = build_points(sweep)
    plan = estimate(sweep, experiments, pending(sweep, out))
    lines = [f"{sweep.source}: {len(sweep.points)} points × {len(sweep.methods)} methods "
             f"({', '.join(sweep.methods)}) × {sweep.seeds} seeds ({sweep.first_seed} … "
             f"{sweep.first_seed + sweep.seeds - 1}) = {sweep.runs} runs, "
             f"{plan.runs} to do in {out}"]
    for point in sweep.points:
        lines.append(f"  {point.name}: {len(plan.pending[point.name])} to do, "
                     f"≈ {plan.seconds_per_run[point.name]:.3g} s per run")
    lines.append(f"estimated time: {_duration(plan.seconds)} on one core, {_duration(plan.seconds / workers)} "
                 f"on {workers} workers (from timed runs of each method, taken as proportional to "
                 "updates × rollouts × steps)")
    return "\n".join(lines)


def _duration(seconds: float) -> str:
    if seconds < 120:
        return f"{seconds:.0f} s"
    if seconds < 7200:
        return f"{seconds / 60:.1f} min"
    return f"{seconds / 3600:.1f} h"
