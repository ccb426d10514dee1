"""Throughput of `pi2kcca-cli sweep`: a 2-parameter sweep (σ × Trate_max, 2 values each)
× 3 methods × 30 seeds of the SCARA experiment (100 updates), on the local backend and on
a local Ray cluster, with 1 and 2 workers; and Ray's overhead per run, as the difference
from the local backend on one worker (where the local backend runs in-process), with the
default task size and with one run per task. Ray's start-up is timed apart. Not a test."""
from __future__ import annotations

import sys
import tempfile
from pathlib import Path
from time import perf_counter

import yaml

from pi2kcca.sweep import run_sweep
from pi2kcca.sweep_config import load_sweep

REPO = Path(__file__).resolve().parents[1]


def make_sweep(folder: Path):
    path = folder / "bench_sweep.yaml"
    path.write_text(yaml.safe_dump({
        "base": str(REPO / "configs" / "scara_via_one.yaml"),
        "grid": {"learner.sigma": [5.0, 10.0], "learner.kcca.trate_max": [0.2, 0.4]},
        "methods": ["pi2", "pi2-cma", "pi2-kcca"], "seeds": {"count": 30}, "updates": 100}))
    return load_sweep(path)


def timed(sweep, out: Path, **options) -> float:
    started = perf_counter()
    run_sweep(sweep, out, progress=False, report=False, **options)
    return perf_counter() - started


def main() -> None:
    try:
        import ray
    except ImportError:
        sys.exit("bench_sweep: needs Ray (pip install \".[ray]\")")
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        sweep = make_sweep(folder)
        runs = sweep.runs
        seconds: dict[tuple[str, int, str], float] = {}
        for workers in (1, 2):
            seconds["local", workers, "auto"] = timed(sweep, folder / f"local{workers}", workers=workers)
        for workers in (1, 2):
            started = perf_counter()
            ray.init(num_cpus=workers, include_dashboard=False, log_to_driver=False, configure_logging=False)
            start_up = perf_counter() - started
            seconds["ray", workers, "auto"] = timed(sweep, folder / f"ray{workers}", backend="ray")
            if workers == 1:
                seconds["ray", 1, "1"] = timed(sweep, folder / "ray1-single", backend="ray", task_size=1)
            ray.shutdown()
            print(f"Ray start-up with {workers} CPU(s): {start_up:.1f} s (not counted below)")
    print(f"sweep of {len(sweep.points)} points × {len(sweep.methods)} methods × {sweep.seeds} seeds "
          f"= {runs} runs of {sweep.points[0].config.learner.updates} updates (SCARA, one via-point)")
    print(f"{'backend':<8} {'workers':>7} {'runs/task':>9} {'seconds':>8} {'runs/s':>8}")
    for (backend, workers, size), value in seconds.items():
        print(f"{backend:<8} {workers:>7} {size:>9} {value:8.2f} {runs / value:8.1f}")
    for size in ("auto", "1"):
        overhead = (seconds["ray", 1, size] - seconds["local", 1, "auto"]) / runs
        print(f"Ray overhead per run, tasks of {size} run(s), 1 worker: {overhead * 1e3:.2f} ms "
              f"({100 * overhead * runs / seconds['local', 1, 'auto']:.1f} % of the local time)")


if __name__ == "__main__":
    main()
