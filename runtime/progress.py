"""A small progress bar on stderr for long work (library builds, planning, rendering).

It draws only when stderr is a terminal, or when ``STAGEFIGHT_PROGRESS=1``;
otherwise it prints nothing, so logs and tests stay clean.
"""

from __future__ import annotations

import os
import sys
import time
from typing import TextIO


class ProgressBar:
    def __init__(self, label: str, total: float, *, stream: TextIO | None = None, enabled: bool | None = None,
                 unit: str = "") -> None:
        self.label = label
        self.total = max(float(total), 1e-9)
        self.stream = stream or sys.stderr
        if enabled is None:
            enabled = os.environ.get("STAGEFIGHT_PROGRESS") == "1" or getattr(self.stream, "isatty", lambda: False)()
        self.enabled = enabled
        self.unit = unit
        self.start = time.perf_counter()
        self._last = 0.0
        self._done = 0.0

    def update(self, done: float, total: float | None = None) -> None:
        if total is not None:
            self.total = max(float(total), 1e-9)
        self._done = done
        now = time.perf_counter()
        if not self.enabled or (now - self._last < 0.1 and done < self.total):
            return
        self._last = now
        frac = min(1.0, done / self.total)
        width = 28
        fill = int(frac * width)
        elapsed = now - self.start
        eta = elapsed / frac - elapsed if frac > 0 else 0.0
        self.stream.write(f"\r{self.label:<12} [{'#' * fill}{'.' * (width - fill)}] {frac * 100:5.1f}%  "
                          f"{elapsed:6.1f}s elapsed, {eta:5.1f}s left ")
        self.stream.flush()

    def __call__(self, done: float, total: float | None = None) -> None:
        self.update(done, total)

    def close(self) -> float:
        """Finish the line; returns the elapsed seconds."""
        elapsed = time.perf_counter() - self.start
        if self.enabled:
            self.update(self.total)
            self.stream.write("\n")
            self.stream.flush()
        return elapsed

    def __enter__(self) -> "ProgressBar":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
