"""Runs one property of a cases module in a fresh Python process, so that a crash (a
signal, an abort) fails the calling test instead of killing pytest."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

TESTS = Path(__file__).resolve().parents[1]


def run_property(module: str, name: str, timeout: float = 1200) -> None:
    code = (f"import sys; sys.path.insert(0, {str(TESTS)!r}); "
            f"from properties.{module} import {name}; {name}(); print('cases passed')")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=timeout)
    if done.returncode != 0 or "cases passed" not in done.stdout:
        # Hypothesis prints the falsifying example and the traceback to stderr.
        raise AssertionError(f"property {name} failed (exit {done.returncode}):\n{done.stderr[-4000:]}")
