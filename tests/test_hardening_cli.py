"""Command-line rough edges: bad arguments as one line with exit 2, --workers capped to
the pending runs and the cores."""
from __future__ import annotations

import os

import pytest

from conftest import CONFIGS
from pi2kcca import backends
from pi2kcca.cli import main


@pytest.mark.parametrize("argv, message", [
    ([], "the following arguments are required: command"),
    (["bogus"], "invalid choice: 'bogus'"),
    (["run"], "the following arguments are required: config"),
    (["run", "x.yaml", "--workers", "0"], "argument --workers: must be between 1 and 10000000: 0"),
    (["run", "x.yaml", "--seeds", "many"], "argument --seeds: not an integer: 'many'"),
    (["run", "x.yaml", "--methods", "pi3"], "unknown method pi3"),
])
def test_bad_arguments_are_one_line_with_exit_2(argv, message, capsys):
    with pytest.raises(SystemExit) as stop:
        main(argv)
    assert stop.value.code == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err and err.startswith("pi2kcca-cli")


def test_help_still_prints_the_usage(capsys):
    with pytest.raises(SystemExit) as stop:
        main(["run", "--help"])
    assert stop.value.code == 0 and "usage: pi2kcca-cli run" in capsys.readouterr().out


class RecordingPool:
    """Stands in for ProcessPoolExecutor: records the number of workers asked for and
    runs the submitted calls in this process."""

    workers: list[int] = []

    def __init__(self, workers):
        RecordingPool.workers.append(workers)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return False

    def submit(self, call, *args):
        from concurrent.futures import Future

        future = Future()
        future.set_result(call(*args))
        return future


def run_tiny(out, seeds: int) -> int:
    return main(["run", str(CONFIGS / "scara_via_one.yaml"), "--out", str(out), "--quiet", "--seeds",
                 str(seeds), "--updates", "2", "--methods", "pi2", "--workers", "10000000"])


def test_workers_are_capped_to_the_pending_runs_and_the_cores(tmp_path, monkeypatch):
    RecordingPool.workers = []
    monkeypatch.setattr(backends, "ProcessPoolExecutor", RecordingPool)
    assert run_tiny(tmp_path / "one", seeds=1) == 0
    assert RecordingPool.workers == []  # one pending run: no pool at all
    assert run_tiny(tmp_path / "three", seeds=3) == 0
    assert RecordingPool.workers == [min(3, os.cpu_count())]
