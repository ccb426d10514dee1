"""The results folder of an experiment, on disk::

    DIR/config.yaml                    resolved config (defaults filled in, paths absolute)
    DIR/demonstration.npz              time, position (steps × dofs), tool (steps × 3),
                                       in task space tool_orientation (steps × 4, x y z w);
                                       with several demonstrations also each of them
                                       (demonstrations: N × steps × dofs, position their
                                       mean), their spread (std per step and joint)
                                       and the DMP fitted to them (fitted: steps × dofs)
    DIR/runs/<method>/seed_<k>/
        history.csv                    one row per update (row 0: before learning)
        history.npz                    weights (updates+1, dofs, basis), pcm (updates, dofs, dofs),
                                       dependence_* (the guided methods' dependence diagnostic:
                                       one row per PCM fit and joint)
        final.npz                      learned movement: time, position, velocity,
                                       acceleration (steps × dofs), tool (steps × 3), in
                                       task space tool_orientation (steps × 4, x y z w)

A run's folder is written under a temporary name and renamed when complete, so an
interrupted experiment leaves only finished runs (and temporary folders, removed by the
next run that holds the folder's lock).

One writer at a time: a process writes into DIR only while it holds the advisory lock
``DIR/.writer.lock`` (:func:`writer_lock`, ``flock``). The kernel releases it when the
holder exits in any way, kill -9 included, so a lock left by a dead process is simply
taken over; the file's text only names the holder for the refusal message.
"""
from __future__ import annotations

import csv
import fcntl
import os
import shutil
import socket
import time
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterator, Optional

import numpy as np

from .errors import BadInput

RUNS_DIR = "runs"
CONFIG_FILE = "config.yaml"
DEMONSTRATION_FILE = "demonstration.npz"
LOCK_FILE = ".writer.lock"
_TEMPORARY_MARK = ".partial-"


@contextmanager
def writer_lock(out: Path) -> Iterator[None]:
    """Holds DIR's writer lock for the block; raises BadInput at once, naming the holder,
    when another process holds it. Creates DIR if needed."""
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise BadInput(f"{out}: is a file, not a results folder")
    try:
        out.mkdir(parents=True, exist_ok=True)
        fd = os.open(out / LOCK_FILE, os.O_RDWR | os.O_CREAT, 0o644)
    except OSError as exc:
        raise BadInput(f"{out}: cannot write the results folder: {exc.strerror}") from None
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = os.pread(fd, 500, 0).decode("utf-8", "replace").strip() or "another process"
            raise BadInput(f"{out}: another run is writing this folder ({holder}); wait for it "
                           f"to finish or choose another --out") from None
        os.ftruncate(fd, 0)
        started = time.strftime("%Y-%m-%d %H:%M:%S UTC", time.gmtime())
        os.pwrite(fd, f"pid {os.getpid()} on {socket.gethostname()} since {started}\n".encode(), 0)
        yield
    finally:
        os.close(fd)  # closing the only descriptor releases the lock


@dataclass(frozen=True)
class RunRecord:
    """One finished run as read back from disk."""

    method: str
    seed: int
    table: dict[str, np.ndarray]   # history.csv columns, floats (NaN where empty)
    modes: list[str]               # exploration mode per update
    final: dict[str, np.ndarray]   # final.npz
    arrays: dict[str, np.ndarray]  # history.npz

    @property
    def cost(self) -> np.ndarray:
        """Noise-free cost per update, index 0 before learning."""
        return self.table["cost"]

    @property
    def rollouts(self) -> np.ndarray:
        """Rollouts done before each row's cost (x-axis of the learning curves)."""
        return self.table["rollouts"]


def run_dir(out: Path, method: str, seed: int) -> Path:
    return out / RUNS_DIR / method / f"seed_{seed}"


def is_finished(out: Path, method: str, seed: int) -> bool:
    return run_dir(out, method, seed).is_dir()


def remove_partial_runs(out: Path) -> None:
    """Removes the temporary folders that an interrupted experiment left behind. Call it
    only while holding :func:`writer_lock`: another writer's folders are in progress."""
    for partial in (out / RUNS_DIR).glob(f"*/{_TEMPORARY_MARK}*"):
        shutil.rmtree(partial, ignore_errors=True)


def history_columns(history: Any) -> dict[str, list]:
    """The per-update table of a core History: column name → values (updates+1 rows)."""
    updates = len(history.cost) - 1
    dofs = history.exploration.shape[1]
    per_update = lambda values: [float("nan")] + [float(v) for v in values]  # noqa: E731
    columns: dict[str, list] = {
        "update": list(range(updates + 1)),
        "rollouts": [u * history.rollouts_per_update for u in range(updates + 1)],
        "cost": [float(c) for c in history.cost],
    }
    for k, name in enumerate(history.term_names):
        columns[f"cost_{name}"] = [float(c) for c in history.cost_terms[:, k]]
    columns["rollout_mean_cost"] = per_update(history.rollout_mean_cost)
    columns["rollout_min_cost"] = per_update(history.rollout_min_cost)
    columns["trate"] = per_update(history.trate)
    columns["mode"] = [""] + list(history.mode)
    for j in range(dofs):
        columns[f"exploration_j{j + 1}"] = [float(e) for e in history.exploration[:, j]]
    for j in range(dofs):
        columns[f"correlation_j{j + 1}"] = per_update(history.correlations[:, j])
    return columns


@dataclass(frozen=True)
class RunFiles:
    """One run's content as plain data (picklable), ready to be written: what a worker
    process or a cluster node sends back to the one process that writes the folder."""

    columns: dict[str, list]         # history.csv
    arrays: dict[str, np.ndarray]    # history.npz
    final: dict[str, np.ndarray]     # final.npz

    @property
    def final_cost(self) -> float:
        return self.columns["cost"][-1]


def run_files(history: Any, tool: dict[str, np.ndarray]) -> RunFiles:
    """The files of a core History (and the tool path of its final movement: "tool", and
    "tool_orientation" in task space; empty without a robot)."""
    arrays = {"weights": np.asarray(history.weights), "pcm": np.asarray(history.pcm)}
    arrays.update({f"dependence_{key}": np.asarray(value) for key, value in history.dependence.items()})
    return RunFiles(history_columns(history), arrays, _final_arrays(history.final, tool))


def write_run(out: Path, method: str, seed: int, files: RunFiles) -> Path:
    """Writes one run's files under a temporary name, then renames the folder; returns it."""
    final_dir = run_dir(out, method, seed)
    final_dir.parent.mkdir(parents=True, exist_ok=True)
    partial = final_dir.parent / f"{_TEMPORARY_MARK}{final_dir.name}-{os.getpid()}"
    shutil.rmtree(partial, ignore_errors=True)
    partial.mkdir()
    _write_csv(partial / "history.csv", files.columns)
    np.savez(partial / "history.npz", **files.arrays)
    np.savez(partial / "final.npz", **files.final)
    os.rename(partial, final_dir)
    return final_dir


def _final_arrays(final: dict[str, np.ndarray], tool: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    arrays = {key: np.asarray(final[key]) for key in ("time", "position", "velocity", "acceleration")}
    arrays.update({key: np.asarray(value) for key, value in tool.items()})
    return arrays


def _write_csv(path: Path, columns: dict[str, list]) -> None:
    """Floats as repr() so that reading back gives the very same numbers."""
    with path.open("w", newline="") as file:
        writer = csv.writer(file)
        writer.writerow(columns)
        for row in zip(*columns.values()):
            writer.writerow([_cell(value) for value in row])


def _cell(value: Any) -> str:
    """A CSV cell: floats exactly (repr), NaN as empty."""
    if isinstance(value, float):
        return "" if np.isnan(value) else repr(value)
    return str(value)


def read_history_csv(path: Path) -> tuple[dict[str, np.ndarray], list[str]]:
    """(numeric columns as float arrays, modes per update) of a history.csv."""
    with path.open(newline="") as file:
        rows = list(csv.DictReader(file))
    names = [name for name in rows[0] if name != "mode"]
    table = {name: np.array([float(row[name]) if row[name] else np.nan for row in rows]) for name in names}
    return table, [row["mode"] for row in rows[1:]]


def load_run(out: Path, method: str, seed: int) -> RunRecord:
    folder = run_dir(out, method, seed)
    table, modes = read_history_csv(folder / "history.csv")
    with np.load(folder / "final.npz") as final, np.load(folder / "history.npz") as arrays:
        return RunRecord(method, seed, table, modes, dict(final), dict(arrays))


def save_demonstration(out: Path, time: np.ndarray, position: np.ndarray, tool: dict[str, np.ndarray],
                       demonstrations: Optional[np.ndarray] = None, fitted: Optional[np.ndarray] = None) -> None:
    """``tool`` as for run_files."""
    arrays = {"time": time, "position": position, **tool}
    if demonstrations is not None:
        arrays["demonstrations"] = demonstrations
        arrays["spread"] = demonstrations.std(axis=0)
        arrays["fitted"] = fitted
    write_atomically(out / DEMONSTRATION_FILE, lambda path: np.savez(path, **arrays))


def load_demonstration(out: Path) -> dict[str, np.ndarray]:
    with np.load(out / DEMONSTRATION_FILE) as data:
        return dict(data)


def write_atomically(path: Path, write: Any) -> None:
    """Calls ``write(temporary_path)`` then renames the result to ``path``."""
    path.parent.mkdir(parents=True, exist_ok=True)
    partial = path.with_name(f"{_TEMPORARY_MARK}{os.getpid()}-{path.name}")
    write(partial)
    os.replace(partial, path)


def write_text_atomically(path: Path, text: str) -> None:
    write_atomically(path, lambda partial: partial.write_text(text))
