"""Throughput of `pi2kcca-cli sweep`: a 2-parameter sweep (σ × Trate_max, 2 values each)
× 3 methods × 30 seeds of the SCARA experiment (100 updates), on the local backend and on
a local Ray cluster, with 1 and 2 workers; and Ray's overhead per run, as the difference
in CPU time from the local backend on one worker (which runs in-process), with the
default task size and with one run per task, and Ray's own cost per task (tasks of no
runs). Wall times on a shared machine mostly show how much of it the sweep got; CPU
times (``cpu_seconds``) show the work. Ray's start-up is timed apart. Not a test."""
from __future__ import annotations

import os
import resource
import shutil
import sys
import tempfile
from pathlib import Path
from time import perf_counter, sleep

import yaml

from pi2kcca.backends import run_ray
from pi2kcca.run_tasks import Task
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


REPEATS = 3  # best of: the machine is shared, and the best repeat is the least disturbed


def cpu_seconds() -> float:
    """CPU time of this process, of its reaped children (pool workers) and of its living
    descendants with their reaped children (Ray's raylet, GCS and workers): the work done
    for a sweep, which, unlike wall time, does not depend on what else the machine runs."""
    own, children = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    total = own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime
    tick = os.sysconf("SC_CLK_TCK")
    for fields in descendant_stats():
        total += sum(int(value) for value in fields[11:15]) / tick  # utime stime cutime cstime
    return total


def descendant_stats() -> list[list[str]]:
    """/proc/PID/stat fields after the name (state, ppid, ...) of every descendant."""
    stats: dict[int, list[str]] = {}
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                stats[int(entry)] = Path(f"/proc/{entry}/stat").read_text().rsplit(")", 1)[1].split()
            except OSError:
                continue
    found, frontier = [], [os.getpid()]
    while frontier:
        parent = frontier.pop()
        for pid, fields in stats.items():
            if int(fields[1]) == parent:
                found.append(fields)
                frontier.append(pid)
    return found


def timed(sweep, folder: Path, **options) -> tuple[float, float]:
    """(best wall time, its CPU time) of REPEATS whole sweeps into fresh folders (the
    probe included)."""
    best = (float("inf"), float("inf"))
    for _ in range(REPEATS):
        shutil.rmtree(folder, ignore_errors=True)
        started, cpu = perf_counter(), cpu_seconds()
        run_sweep(sweep, folder, progress=False, report=False, **options)
        best = min(best, (perf_counter() - started, cpu_seconds() - cpu))
    return best


def idle_cpu_per_second(seconds: float = 5.0) -> float:
    """CPU seconds per second that a started, idle Ray uses (its raylet, GCS, agents):
    a cost per second of wall time, not per run."""
    started, cpu = perf_counter(), cpu_seconds()
    sleep(seconds)
    return (cpu_seconds() - cpu) / (perf_counter() - started)


def empty_task_seconds(sweep, count: int = 300) -> float:
    """Ray's own cost per task: tasks of no runs, submitted and collected as a sweep's are."""
    point = sweep.points[0]
    tasks = [Task(point.name, point.config, sweep.source, ())] * count
    run_ray(tasks[:1], lambda *_: None)  # the worker builds the point's experiment once
    started = perf_counter()
    run_ray(tasks, lambda *_: None)
    return (perf_counter() - started) / len(tasks)


def main() -> None:
    try:
        import ray
    except ImportError:
        sys.exit("sweep_benchmark: needs Ray (pip install \".[ray]\")")
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        sweep = make_sweep(folder)
        runs = sweep.runs
        seconds: dict[tuple[str, int, str], tuple[float, float]] = {}
        idle: dict[int, float] = {}
        for workers in (1, 2):
            seconds["local", workers, "auto"] = timed(sweep, folder / f"local{workers}", workers=workers)
        for workers in (1, 2):
            started = perf_counter()
            ray.init(num_cpus=workers, include_dashboard=False, log_to_driver=False, configure_logging=False)
            start_up = perf_counter() - started
            idle[workers] = idle_cpu_per_second()
            seconds["ray", workers, "auto"] = timed(sweep, folder / f"ray{workers}", backend="ray")
            if workers == 1:
                seconds["ray", 1, "1"] = timed(sweep, folder / "ray1-single", backend="ray", task_size=1)
                per_task = empty_task_seconds(sweep)
            ray.shutdown()
            print(f"Ray start-up with {workers} CPU(s): {start_up:.1f} s (not counted below); idle, its "
                  f"processes use {idle[workers] * 1e3:.0f} ms of CPU per second")
    print(f"sweep of {len(sweep.points)} points × {len(sweep.methods)} methods × {sweep.seeds} seeds "
          f"= {runs} runs of {sweep.points[0].config.learner.updates} updates (SCARA, one via-point), "
          f"best of {REPEATS}")
    print(f"{'backend':<8} {'workers':>7} {'runs/task':>9} {'wall s':>7} {'runs/s':>7} {'CPU s':>7} "
          f"{'ms CPU/run':>10}")
    for (backend, workers, size), (wall, cpu) in seconds.items():
        print(f"{backend:<8} {workers:>7} {size:>9} {wall:7.2f} {runs / wall:7.1f} {cpu:7.2f} {1e3 * cpu / runs:10.1f}")
    local = seconds["local", 1, "auto"][1]
    for size in ("auto", "1"):
        overhead = (seconds["ray", 1, size][1] - local) / runs
        print(f"Ray's CPU overhead per run, 1 worker, tasks of {size} run(s): {overhead * 1e3:+.2f} ms "
              f"({100 * overhead * runs / local:+.1f} % of the local backend's CPU time)")
    print(f"Ray's wall time per task (tasks of no runs, 1 worker): {per_task * 1e3:.2f} ms, "
          f"{100 * per_task / (local / runs):.1f} % of one run's CPU time")

if __name__ == "__main__":
    main()
