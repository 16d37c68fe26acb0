"""Progress on stderr for long work: the one place that prints it, and the callback types that carry it.

Work reports progress through a callback and never prints: counted work
(planning ticks, rendered frames) calls a ``Progress`` with ``(done, total)``,
work that tells what it is doing (library builds, experiment runs) calls a
``LineProgress`` with one line.  The command line turns them into output:
a ``ProgressBar`` for the first, ``line_printer`` for the second.

The bar redraws one line on a terminal; otherwise (logs, CI) it writes a line
at each quarter, so the log shows progress without flooding.
``enabled=False`` silences it.  Use ``update(n)`` to count work done, or call
the bar with ``(done, total)`` as a ``Progress`` callback.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from typing import TextIO

Progress = Callable[[int, int], None]
"""Receives ``(done, total)`` units of counted work (a ``ProgressBar`` is one)."""

LineProgress = Callable[[str], None]
"""Receives one line saying what the work is doing (``line_printer`` makes one for stderr)."""


class ProgressBar:
    def __init__(self, total: float, label: str, *, unit: str = "", enabled: bool = True,
                 stream: TextIO | None = None) -> None:
        self.total = max(float(total), 1e-9)
        self.label = label
        self.unit = unit
        self.enabled = enabled
        self.stream = stream or sys.stderr
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self.done = 0.0
        self.start = time.perf_counter()
        self._last = 0.0
        self._quarter = 0

    def update(self, n: float = 1) -> None:
        """Count ``n`` more units of work done."""
        self.set(self.done + n)

    def set(self, done: float, total: float | None = None) -> None:
        if total is not None:
            self.total = max(float(total), 1e-9)
        self.done = done
        if not self.enabled:
            return
        now = time.perf_counter()
        if self.tty:
            if now - self._last >= 0.1 or self.done >= self.total:
                self._last = now
                self.stream.write("\r" + self.line())
                self.stream.flush()
        else:
            quarter = int(4 * self.done // self.total)
            if quarter > self._quarter:
                self._quarter = quarter
                self.stream.write(self.line() + "\n")
                self.stream.flush()

    __call__ = set

    def line(self) -> str:
        elapsed = time.perf_counter() - self.start
        frac = min(1.0, self.done / self.total)
        rate = self.done / elapsed if elapsed > 0 else 0.0
        eta = (self.total - self.done) / rate if rate > 0 else 0.0
        width = 28
        fill = int(width * frac)
        counts = f" {self.done:.0f}/{self.total:.0f} {self.unit}, {rate:.1f} {self.unit}/s," if self.unit else ""
        return f"{self.label} [{'#' * fill}{'.' * (width - fill)}] {100 * frac:5.1f}%{counts} {eta:.0f}s left "

    def close(self) -> float:
        """Finish the line; returns the seconds since the bar was made."""
        if self.enabled and self.tty:
            self.stream.write("\n")
            self.stream.flush()
        return time.perf_counter() - self.start

    def __enter__(self) -> "ProgressBar":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def line_printer(prefix: str, *, stream: TextIO | None = None) -> LineProgress:
    """A ``LineProgress`` writing ``  PREFIX: line`` to stderr (or ``stream``), one line per call."""
    def show(line: str) -> None:
        print(f"  {prefix}: {line}", file=stream or sys.stderr, flush=True)
    return show


def status_line(message: str) -> None:
    """A ``LineProgress`` that keeps one status line on stderr, rewritten in place on a terminal (a
    message ending in a newline finishes it); in a log or CI, each message is a plain line."""
    if sys.stderr.isatty():
        sys.stderr.write(f"\r{message.rstrip()}\033[K" + ("\n" if message.endswith("\n") else ""))
    else:
        sys.stderr.write(message.rstrip() + "\n")
    sys.stderr.flush()
