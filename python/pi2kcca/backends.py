"""Where tasks (``run_tasks.Task``) execute: ``local``, a process pool on this machine,
or ``ray``, the tasks of Ray's core API on a Ray cluster (the optional extra
``pi2kcca[ray]``). Either way every task's result comes back to the calling process,
which alone writes results; ``deliver`` is called with each result as it arrives.

Ray retries a task whose worker process died (``max_retries``); since a task only
computes, a retried task gives the very same runs.
"""
from __future__ import annotations

import os
from concurrent.futures import ProcessPoolExecutor, as_completed
from contextlib import contextmanager
from typing import Any, Callable, Iterator, Optional, Sequence

from .errors import BadInput
from .run_tasks import FinishedRun, Task, execute

BACKENDS = ("local", "ray")
# Retries of a task after its worker process died (Ray's system-failure retries; an
# exception raised by the task itself is a bug or bad input and is not retried).
RAY_TASK_RETRIES = 3

Deliver = Callable[[str, list[FinishedRun]], None]


def run_local(tasks: Sequence[Task], workers: int, deliver: Deliver) -> None:
    """Executes tasks in this process (one worker) or on a pool of ``workers`` processes,
    at most one per task and per core: more would only cost start-up time and memory."""
    workers = min(workers, len(tasks), os.cpu_count() or 1)
    if workers <= 1:
        for task in tasks:
            deliver(*execute(task))
        return
    with ProcessPoolExecutor(workers) as pool:
        for future in as_completed([pool.submit(execute, task) for task in tasks]):
            deliver(*future.result())


def import_ray() -> Any:
    try:
        import ray
    except ImportError:
        raise BadInput("--backend ray needs Ray, which is not installed: pip install \"pi2kcca[ray]\"") from None
    return ray


@contextmanager
def ray_session(address: Optional[str], workers: int) -> Iterator[int]:
    """Connects to a Ray cluster for the ``with`` block and yields its number of CPUs:
    the cluster this process is already connected to, the one at ``address`` ("auto" or
    HOST:PORT), or, with no address, a local one of ``workers`` CPUs started here and
    stopped at the end."""
    ray = import_ray()
    started_here = not ray.is_initialized()
    if started_here:
        try:
            ray.init(address=address, num_cpus=workers if address is None else None,
                     include_dashboard=False, log_to_driver=False, configure_logging=False)
        except (ConnectionError, ValueError) as exc:
            raise BadInput(f"--address {address}: cannot connect to a Ray cluster: {exc}") from None
    try:
        yield int(ray.cluster_resources().get("CPU", 1))
    finally:
        if started_here:
            ray.shutdown()


def run_ray(tasks: Sequence[Task], deliver: Deliver) -> None:
    """Executes tasks on the connected Ray cluster (``ray_session``), one CPU each."""
    ray = import_ray()
    remote = ray.remote(num_cpus=1, max_retries=RAY_TASK_RETRIES, retry_exceptions=False)(execute)
    pending = [remote.remote(task) for task in tasks]
    while pending:
        done, pending = ray.wait(pending, num_returns=1)
        deliver(*ray.get(done[0]))
