"""The Ray backend on a real local Ray cluster (2 CPUs on 127.0.0.1, started once for the
module): its runs equal the local backend's run by run, and a sweep whose worker process
is killed mid-task completes, through Ray's task retries, to the same runs."""
from __future__ import annotations

import os
import signal
import threading
import time
from pathlib import Path

import pytest

from pi2kcca.sweep import run_sweep
from pi2kcca.sweep_config import load_sweep
from sweep_helpers import assert_same_runs, run_contents, write_sweep

ray = pytest.importorskip("ray", reason="Ray is not installed (pip install \".[ray]\"); the Ray backend is untested")


@pytest.fixture(scope="module")
def cluster():
    """One local Ray cluster for every test here (starting one takes seconds)."""
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False, configure_logging=False,
             _node_ip_address="127.0.0.1")
    yield
    ray.shutdown()


def parent(pid: int) -> int:
    # /proc/PID/stat: "pid (name) state ppid ..."; the name may hold spaces.
    return int(Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[1])


def descends_from_this_process(pid: int) -> bool:
    while pid > 1:
        if pid == os.getpid():
            return True
        pid = parent(pid)
    return False


def ray_task_processes() -> list[int]:
    """Worker processes of this test's cluster (its raylet is a child of this process)
    executing a sweep task now: Ray titles a busy worker ``ray::<function>``, here
    ``ray::execute`` (run_tasks.execute)."""
    found = []
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                title = Path(f"/proc/{entry}/cmdline").read_bytes().split(b"\0")[0]
                if title.startswith(b"ray::execute") and descends_from_this_process(int(entry)):
                    found.append(int(entry))
            except OSError:  # the process ended meanwhile
                continue
    return found


def test_ray_runs_equal_local_runs(cluster, tmp_path):
    sweep = load_sweep(write_sweep(tmp_path))
    on_ray = run_sweep(sweep, tmp_path / "ray", backend="ray", task_size=3, progress=False, report=False)
    local = run_sweep(sweep, tmp_path / "local", workers=1, progress=False, report=False)
    assert len(run_contents(local)) == 4 * 2 * 2 * 3
    assert_same_runs(run_contents(on_ray), run_contents(local))


def test_a_killed_worker_is_retried_and_the_sweep_equals_an_uninterrupted_one(cluster, tmp_path):
    # Tasks of 4 runs of 30 updates: long enough to be caught while running.
    sweep = load_sweep(write_sweep(tmp_path, updates=30, seeds=4))
    killed: list[int] = []
    stop = threading.Event()

    def kill_one_busy_worker() -> None:
        while not stop.is_set() and not killed:
            for pid in ray_task_processes():
                os.kill(pid, signal.SIGKILL)
                killed.append(pid)
                break
            time.sleep(0.002)

    killer = threading.Thread(target=kill_one_busy_worker)
    killer.start()
    try:
        on_ray = run_sweep(sweep, tmp_path / "ray", backend="ray", task_size=4, progress=False, report=False)
    finally:
        stop.set()
        killer.join()
    assert killed, "no Ray worker was seen executing a task"
    local = run_sweep(sweep, tmp_path / "local", workers=1, progress=False, report=False)
    assert len(run_contents(local)) == 4 * 2 * 4 * 3
    assert_same_runs(run_contents(on_ray), run_contents(local))
    assert not list(on_ray.rglob(".partial-*"))
