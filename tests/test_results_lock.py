"""One writer per results folder: a second run into a folder that another process holds
is refused at once (exit 2, the holder named), a lock left by a killed process is taken
over, only the holder removes half-written run folders, and a rerun of a finished folder
writes nothing (so it works on a read-only folder)."""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

from conftest import CONFIGS
from pi2kcca import run_store
from pi2kcca.cli import main

CONFIG = CONFIGS / "scara_via_one.yaml"
TINY = ["--seeds", "1", "--updates", "2", "--methods", "pi2", "--quiet", "--workers", "1"]

# A process that takes the folder's lock, says so, and sleeps until it is killed.
HOLDER = """
import sys, time
from pathlib import Path
from pi2kcca import run_store
with run_store.writer_lock(Path(sys.argv[1])):
    print("holding", flush=True)
    time.sleep(600)
"""


def run(out: Path) -> int:
    return main(["run", str(CONFIG), "--out", str(out), *TINY])


def start_holder(out: Path) -> subprocess.Popen:
    holder = subprocess.Popen([sys.executable, "-c", HOLDER, str(out)], stdout=subprocess.PIPE, text=True)
    assert holder.stdout.readline().strip() == "holding"
    return holder


def kill(holder: subprocess.Popen) -> None:
    holder.send_signal(signal.SIGKILL)
    holder.wait()


def files_and_times(out: Path) -> dict[str, int]:
    return {str(p.relative_to(out)): p.stat().st_mtime_ns for p in out.rglob("*")}


def test_a_second_writer_is_refused_naming_the_holder(tmp_path, capsys):
    out = tmp_path / "results"
    holder = start_holder(out)
    try:
        started = time.monotonic()
        assert run(out) == 2
        assert time.monotonic() - started < 30  # refused at once, not after waiting
        err = capsys.readouterr().err
        assert err.count("\n") == 1
        assert f"another run is writing this folder (pid {holder.pid} on " in err
        assert not (out / "runs").exists()  # the refused run wrote nothing
    finally:
        kill(holder)


def test_a_killed_holders_lock_is_taken_over_and_its_partial_folders_removed(tmp_path):
    out = tmp_path / "results"
    holder = start_holder(out)
    # What a killed run leaves: a half-written run folder.
    partial = out / "runs" / "pi2" / f".partial-seed_0-{holder.pid}"
    partial.mkdir(parents=True)
    assert run(out) == 2
    assert partial.is_dir()  # not the refused run's to remove: its writer may be alive
    kill(holder)
    assert run(out) == 0
    assert not partial.exists()
    assert (out / "runs" / "pi2" / "seed_0" / "history.csv").is_file()
    assert f"pid {os.getpid()} on " in (out / run_store.LOCK_FILE).read_text()


def test_a_rerun_of_a_finished_folder_writes_nothing(tmp_path, capsys):
    # No file created, replaced or touched: what a read-only folder needs (the tests run
    # as root in CI, where a read-only folder would not show it).
    out = tmp_path / "results"
    assert run(out) == 0
    before = files_and_times(out)
    capsys.readouterr()
    assert run(out) == 0
    assert files_and_times(out) == before
    assert "reached the lowest median final cost" in capsys.readouterr().out


def test_out_naming_a_file_exits_2(tmp_path, capsys):
    existing = tmp_path / "a-file"
    existing.write_text("not a folder")
    assert run(existing) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "is a file, not a results folder" in err
