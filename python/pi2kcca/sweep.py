"""Running a sweep (``sweep_config``): one ordinary results folder per point under
``OUT/points/<point>/`` (so ``report`` and ``table`` work on each), every pending run of
every point shipped in tasks to a backend (``backends``), each finished run written by
this process alone as it arrives, then each point's report and the sweep's summary
(``sweep_summary``). ``OUT/sweep.json`` lists the points.

Resuming works as for ``run``: each point folder keeps its finished runs, and a rerun
only does the missing ones. Results do not depend on the backend, the number of workers
or the task size: a run depends only on (config, method, seed).
"""
from __future__ import annotations

import json
from contextlib import ExitStack
from dataclasses import dataclass
from pathlib import Path
from time import perf_counter
from typing import Optional

from . import run_store
from .backends import ray_session, run_local, run_ray
from .experiment import Experiment, build, compute_run, open_results, pending_runs
from .progress import Progress
from .run_tasks import FinishedRun, Task, make_tasks, runs_per_task
from .sweep_config import Point, Sweep
from .sweep_summary import POINTS_DIR, SWEEP_FILE, write_sweep_report

# Updates of the runs that time one run of each method for the estimate and task sizes.
PROBE_UPDATES = 10


def point_dir(out: Path, point: Point) -> Path:
    return out / POINTS_DIR / point.name


@dataclass(frozen=True)
class Plan:
    """What a sweep still has to do: per point its pending (method, seed) runs, and the
    estimated seconds of one run (on one core)."""

    pending: dict[str, list[tuple[str, int]]]
    seconds_per_run: dict[str, float]

    @property
    def runs(self) -> int:
        return sum(len(runs) for runs in self.pending.values())

    @property
    def seconds(self) -> float:
        return sum(len(runs) * self.seconds_per_run[name] for name, runs in self.pending.items())


def build_points(sweep: Sweep) -> dict[str, Experiment]:
    """Builds every point's experiment (robot, IK, sizes), so that a bad point stops the
    sweep before any run."""
    return {point.name: build(point.config, sweep.source) for point in sweep.points}


def pending(sweep: Sweep, out: Path) -> dict[str, list[tuple[str, int]]]:
    """Each point's runs not finished in ``out`` (reads only)."""
    return {p.name: pending_runs(p.config, point_dir(out, p)) for p in sweep.points}


def estimate(sweep: Sweep, experiments: dict[str, Experiment], todo: dict[str, list[tuple[str, int]]]) -> Plan:
    """Times PROBE_UPDATES updates of each method on the first point that has runs to
    do; a run's time is taken as proportional to updates × rollouts × steps."""
    first = next((p for p in sweep.points if todo[p.name]), sweep.points[0])
    probe = experiments[first.name]
    probe_config = probe.config.with_overrides(updates=min(PROBE_UPDATES, probe.config.learner.updates))
    probed = build(probe_config, sweep.source)
    compute_run(probed, sweep.methods[0], 0)  # the first run pays one-off costs (memory, caches)
    started = perf_counter()
    for method in sweep.methods:
        compute_run(probed, method, 0)
    per_unit = (perf_counter() - started) / len(sweep.methods) / _work(probed)
    return Plan(todo, {name: per_unit * _work(experiment) for name, experiment in experiments.items()})


def _work(experiment: Experiment) -> int:
    learner = experiment.config.learner
    return learner.updates * learner.rollouts * experiment.demonstration.shape[0]


def run_sweep(sweep: Sweep, out: Optional[Path] = None, backend: str = "local", workers: int = 1,
              address: Optional[str] = None, task_size: Optional[int] = None, progress: bool = True,
              report: bool = True) -> Path:
    """Runs every pending run of every point on ``backend`` (``backends.BACKENDS``),
    writes each point's report; returns the sweep's folder. ``task_size`` None: runs per
    task from a timed probe (``run_tasks.runs_per_task``)."""
    out = (out or sweep.output).resolve()
    experiments = build_points(sweep)
    folders = {p.name: point_dir(out, p) for p in sweep.points}
    with ExitStack() as stack:
        for folder in folders.values():  # one writer per point folder, as for `run`
            stack.enter_context(run_store.writer_lock(folder))
        todo = {p.name: open_results(experiments[p.name], folders[p.name]) for p in sweep.points}
        run_store.write_text_atomically(out / SWEEP_FILE, json.dumps(sweep.describe(), indent=2) + "\n")
        bar = Progress(sweep.runs, enabled=progress)
        bar.skip(sweep.runs - sum(len(runs) for runs in todo.values()))

        def write(name: str, finished: list[FinishedRun]) -> None:
            for run in finished:
                run_store.write_run(folders[name], run.method, run.seed, run.files)
                bar.advance(f"{name} {run.method}", run.seed, run.files.final_cost, run.seconds)

        slots = stack.enter_context(ray_session(address, workers)) if backend == "ray" else workers
        tasks = _tasks(sweep, experiments, todo, task_size, slots)
        if backend == "ray":
            run_ray(tasks, write)
        else:
            run_local(tasks, workers, write)
        bar.close()
        if report:
            from .report import write_report  # matplotlib only when a report is wanted

            for folder in folders.values():
                write_report(folder)
            write_sweep_report(out)
    return out


def _tasks(sweep: Sweep, experiments: dict[str, Experiment], todo: dict[str, list[tuple[str, int]]],
           task_size: Optional[int], slots: int) -> list[Task]:
    total = sum(len(runs) for runs in todo.values())
    if total == 0:
        return []
    if task_size is None:
        plan = estimate(sweep, experiments, todo)
        task_size = runs_per_task(total, plan.seconds / total, slots)
    return [task for point in sweep.points
            for task in make_tasks(point.name, point.config, sweep.source, todo[point.name], task_size)]
