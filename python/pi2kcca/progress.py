"""Progress of an experiment's runs on stderr: a bar redrawn in place on a terminal, one
line per finished run otherwise (logs, CI)."""
from __future__ import annotations

import sys
from time import perf_counter
from typing import TextIO

_WIDTH = 30


class Progress:
    """Counts finished runs out of ``total``; ``enabled=False`` prints nothing."""

    def __init__(self, total: int, enabled: bool = True, stream: TextIO = sys.stderr) -> None:
        self.total, self.done, self.enabled, self.stream = total, 0, enabled, stream
        self.interactive = enabled and stream.isatty()
        self.started = perf_counter()

    def skip(self, count: int) -> None:
        """Runs already finished by an earlier, interrupted experiment."""
        self.done += count
        if count and self.enabled:
            self._write(f"{count} of {self.total} runs already finished; resuming")

    def advance(self, method: str, seed: int, final_cost: float, seconds: float) -> None:
        self.done += 1
        if self.enabled:
            self._write(f"{self._bar()} {self.done}/{self.total}  {method} seed {seed}: "
                        f"final cost {final_cost:.4g} ({seconds:.2f} s)")

    def close(self) -> None:
        if self.enabled:
            self._write(f"{self.done}/{self.total} runs finished in {perf_counter() - self.started:.1f} s",
                        last=True)

    def _bar(self) -> str:
        filled = _WIDTH * self.done // max(self.total, 1)
        return "[" + "#" * filled + "-" * (_WIDTH - filled) + "]"

    def _write(self, text: str, last: bool = False) -> None:
        if self.interactive:
            self.stream.write("\r\033[K" + text + ("\n" if last else ""))
        else:
            self.stream.write(text + "\n")
        self.stream.flush()
