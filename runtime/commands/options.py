"""Numeric command-line options and their ranges, checked by argparse before any work.

Each function here is an argparse ``type=``: it turns the text into a number or raises
``argparse.ArgumentTypeError``, which argparse prints as ``stagefight CMD: error: argument
--NAME: ...`` and exits with status 2.  The ranges are documented in docs/commands.md.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Callable

from compiler.constants import MAX_INTELLIGENCE, MIN_INTELLIGENCE

MAX_JOBS = 256
"""Worker processes at most: ours, far above any machine's cores, so a typo (``--jobs 10000``) is
refused instead of forking thousands of processes."""
MIN_INTERVAL = 0.05
MAX_INTERVAL = 3600.0
"""``watch --interval`` in seconds: ours; below 50 ms the watch only burns a core, above an hour it is asleep."""
MAX_SCALE = 1e6
"""``motions import --scale`` in metres per file unit: ours; a wider range only makes infinities downstream."""
MAX_COUNT = 1_000_000
"""Frames, joints, repeats, seeds and characters of the bench and experiment commands, at most: ours."""
MAX_TAKES = 64
"""``--takes`` at most: ours; every take is a whole plan of the story, so 64 takes of a long story already
take a day, and a typo (``--takes 1000``) is refused instead."""
MAX_SECONDS = 24 * 3600.0
"""``bench plan --seconds`` at most: a day of animation (the story's own Length is checked by the compiler)."""


def _integer(text: str) -> int:
    try:
        return int(text.strip(), 10)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None


def _real(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"{text!r} is not a finite number")
    return value


def int_range(lo: int, hi: int, what: str = "") -> Callable[[str], int]:
    """A whole number from ``lo`` to ``hi``."""

    def parse(text: str) -> int:
        if len(text) > 30:
            raise argparse.ArgumentTypeError(f"{text[:20]}... is out of range ({lo} to {hi}{what})")
        value = _integer(text)
        if not lo <= value <= hi:
            raise argparse.ArgumentTypeError(f"{value} is out of range ({lo} to {hi}{what})")
        return value

    parse.__name__ = "whole number"
    return parse


def real_range(lo: float, hi: float, *, open_low: bool = False, what: str = "") -> Callable[[str], float]:
    """A finite number from ``lo`` (excluded when ``open_low``) to ``hi``."""

    def parse(text: str) -> float:
        value = _real(text)
        if value < lo or value > hi or (open_low and value == lo):
            low = f"more than {lo:g}" if open_low else f"{lo:g}"
            raise argparse.ArgumentTypeError(f"{text} is out of range ({low} to {hi:g}{what})")
        return value

    parse.__name__ = "number"
    return parse


depth = int_range(MIN_INTELLIGENCE, MAX_INTELLIGENCE, ", the range of a character's intelligence")
"""``--depth``: the tree depth for every character, in the story language's range of intelligence."""
jobs = int_range(1, MAX_JOBS)
"""``--jobs``: worker processes (leave it out for the default)."""
interval = real_range(MIN_INTERVAL, MAX_INTERVAL, what=" seconds")
scale = real_range(0.0, MAX_SCALE, open_low=True, what=" metres per file unit")
count = int_range(1, MAX_COUNT)
seconds = real_range(0.0, MAX_SECONDS, open_low=True, what=" seconds")
takes = int_range(1, MAX_TAKES)
"""``--takes``: variants of the story planned, each with its own seed (runtime/planner/takes.py)."""


SCHEDULER_SCHEMES = ("tcp", "tls", "ws", "wss", "ucx")
"""The address schemes a ``dask.distributed`` scheduler listens on (``dask scheduler`` prints tcp://)."""


def scheduler(text: str) -> str:
    """``--scheduler``: a Dask scheduler's address, ``[SCHEME://]HOST:PORT`` (tcp:// when no scheme)."""
    address = text.strip()
    scheme, sep, rest = address.partition("://")
    if not sep:
        scheme, rest = "tcp", address
    host, colon, port = rest.rpartition(":")
    if scheme not in SCHEDULER_SCHEMES or not colon or not host or not (port.isascii() and port.isdigit()) or not 0 < int(port) < 65536:
        raise argparse.ArgumentTypeError(f"{text!r} is not a scheduler address (SCHEME://HOST:PORT, e.g. "
                                         "tcp://10.0.0.5:8786, the address `dask scheduler` prints)")
    return f"{scheme}://{host}:{port}"


scheduler.__name__ = "address"


def add_scheduler(parser: argparse.ArgumentParser) -> None:
    """The ``--scheduler ADDRESS`` option of plan, render and experiment (docs/scale.md)."""
    parser.add_argument("--scheduler", type=scheduler, default=None, metavar="ADDRESS",
                        help="send the independent work (a crowd's groups, takes, experiment runs) to the Dask "
                             "scheduler at ADDRESS (docs/scale.md; needs the dask extra)")


def on_scheduler(run: Callable[[argparse.Namespace], int], *,
                 refused: dict[str, str] | None = None) -> Callable[[argparse.Namespace], int]:
    """``run`` inside ``runtime.distributed.connected(args.scheduler)`` when ``--scheduler`` is given, else
    ``run`` itself (and no Dask import); ``refused`` maps options that plan nothing (their dest) to their
    flag, refused beside ``--scheduler``."""

    def run_there(args: argparse.Namespace) -> int:
        address = getattr(args, "scheduler", None)
        if address is None:
            return run(args)
        for dest, flag in (refused or {}).items():
            if getattr(args, dest, None):
                from runtime.errors import RuntimeFailure

                raise RuntimeFailure(f"--scheduler plans on a cluster; {flag} plans nothing",
                                     hint=f"leave out --scheduler, or {flag}")
        from runtime.distributed import connected  # only here: the dask extra is optional

        with connected(address):
            return run(args)

    return run_there
