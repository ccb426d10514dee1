"""The bench protocol for Python bench scripts (bench/README.md), the twin of cases.hpp.

A script lists its cases and ends with ``run_cases(CASES)``:

    script.py --list        one line per case: "<id> <description>"
    script.py --case <id>   that case alone: "ROW <id> <seconds>", or "MISSING <id> <why>"
                            when the library it measures is not installed
    script.py               every case in turn

Standard library only, so that ``--list`` works in any interpreter (the orchestrator
lists a peer's cases even when the peer's venv failed to install). A case imports what it
measures inside its function and raises :class:`Missing` when that import fails.
"""
from __future__ import annotations

import os
import sys
import time
from dataclasses import dataclass
from importlib import metadata
from typing import Callable

# One thread each: the targets are single-core numbers. Set before any numpy import.
for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")


class Missing(Exception):
    """The library a case measures is not installed (or does not import)."""


@dataclass(frozen=True)
class Case:
    id: str
    description: str
    seconds: Callable[[], float]


def best_seconds_per_call(fn: Callable[[], object], calls: int, repeats: int = 5) -> float:
    """The best of `repeats` batches of `calls` calls, per call (the least disturbed)."""
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        for _ in range(calls):
            fn()
        best = min(best, time.perf_counter() - start)
    return best / calls


def require(module: str, distribution: str | None = None):
    """Imports `module`, printing "VERSION <distribution> <version>"; raises Missing."""
    import importlib

    try:
        imported = importlib.import_module(module)
    except Exception as error:  # a peer broken by its pins fails with anything
        raise Missing(f"{module} does not import ({type(error).__name__}: {error})") from error
    name = distribution or module
    try:
        print(f"VERSION {name} {metadata.version(name)}")
    except metadata.PackageNotFoundError:
        pass
    return imported


def _run(case: Case) -> None:
    try:
        seconds = case.seconds()
    except Missing as why:
        print(f"MISSING {case.id} {why}", flush=True)
        return
    print(f"ROW {case.id} {seconds:.6e}", flush=True)


def run_cases(cases: list[Case], argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    by_id = {case.id: case for case in cases}
    if not argv:
        for case in cases:
            print(f"# {case.description}")
            _run(case)
        return 0
    if argv == ["--list"]:
        for case in cases:
            print(f"{case.id} {case.description}")
        return 0
    if len(argv) == 2 and argv[0] == "--case":
        if argv[1] not in by_id:
            print(f"{sys.argv[0]}: no case named '{argv[1]}' (see --list)", file=sys.stderr)
            return 2
        _run(by_id[argv[1]])
        return 0
    print(f"usage: {sys.argv[0]} [--list | --case <id>]", file=sys.stderr)
    return 2
