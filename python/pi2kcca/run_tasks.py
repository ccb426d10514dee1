"""Units of work for a process pool or a Ray cluster: a task is several runs of one
experiment config; executing it returns the runs' files as plain data, and only the
driver writes them into the results folder. A task that is executed twice (a retry after
a worker died) therefore returns the same files and leaves nothing behind.

How many runs a task holds is chosen so that the cost of shipping a task (for Ray about a
millisecond, see bench/sweep_benchmark.py) stays below a percent of its time, while there are
still several tasks per worker to balance the load.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from time import perf_counter
from typing import Sequence

from . import run_store
from .config import ExperimentConfig, dump_config
from .experiment import Experiment, build, compute_run

TARGET_TASK_SECONDS = 2.0
TASKS_PER_WORKER = 4  # at least, when there are runs enough, so no worker idles long at the end


@dataclass(frozen=True)
class Task:
    """Runs (method, seed) of one config; ``key`` says where their results go."""

    key: str
    config: ExperimentConfig
    source: Path
    runs: tuple[tuple[str, int], ...]


@dataclass(frozen=True)
class FinishedRun:
    method: str
    seed: int
    files: run_store.RunFiles
    seconds: float


# The experiments a worker process has built, by resolved config: a worker builds each
# point's robot, DMP and task once, however many of its tasks it executes.
_experiments: dict[str, Experiment] = {}


def execute(task: Task) -> tuple[str, list[FinishedRun]]:
    """Computes every run of ``task`` (nothing is written); returns (key, runs)."""
    text = dump_config(task.config)
    experiment = _experiments.get(text)
    if experiment is None:
        experiment = _experiments[text] = build(task.config, task.source)
    finished = []
    for method, seed in task.runs:
        started = perf_counter()
        files = compute_run(experiment, method, seed)
        finished.append(FinishedRun(method, seed, files, perf_counter() - started))
    return task.key, finished


def runs_per_task(pending: int, seconds_per_run: float, workers: int) -> int:
    """Runs per task: enough for TARGET_TASK_SECONDS, but no more than leaves
    TASKS_PER_WORKER tasks per worker."""
    for_time = math.ceil(TARGET_TASK_SECONDS / max(seconds_per_run, 1e-6))
    for_balance = math.ceil(pending / (TASKS_PER_WORKER * max(workers, 1)))
    return max(1, min(for_time, for_balance))


def make_tasks(key: str, config: ExperimentConfig, source: Path, runs: Sequence[tuple[str, int]],
               size: int) -> list[Task]:
    """``runs`` in tasks of ``size`` (the last may hold fewer)."""
    return [Task(key, config, source, tuple(runs[i:i + size])) for i in range(0, len(runs), size)]

