"""Worker processes that die with their run: one start-up for every pool the runtime forks.

The planner's pools (``planner.fanout``) and the renderer's (``render.frames``) both start each
worker with ``die_with_parent``: SIGINT is left to the parent (which ends its pools), SIGTERM takes
its default (the worker dies), and the worker dies with its parent: on Linux by
``PR_SET_PDEATHSIG``, everywhere by a thread that polls ``os.getppid()``.
"""

from __future__ import annotations

import os
import signal
import sys
import threading
import time

PARENT_POLL_SECONDS = 0.5
"""How often a worker checks that its parent is alive (ours: a dead parent's workers stop within a second)."""
PR_SET_PDEATHSIG = 1
"""Linux prctl(2) option: the signal a process gets when its parent dies."""


def die_with_parent(parent: int) -> None:
    """In a new worker: leave SIGINT to the parent, die on SIGTERM, and die with the parent."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)  # not the parent's handler, inherited by fork
    if sys.platform.startswith("linux"):
        try:
            import ctypes  # only where prctl exists

            ctypes.CDLL(None, use_errno=True).prctl(PR_SET_PDEATHSIG, int(signal.SIGKILL), 0, 0, 0)
        except (OSError, AttributeError):
            pass
    if os.getppid() != parent:  # the parent died before the prctl: nobody will collect our work
        os._exit(1)
    threading.Thread(target=_watch_parent, args=(parent,), daemon=True, name="stagefight-parent-watch").start()


def _watch_parent(parent: int) -> None:
    while True:
        time.sleep(PARENT_POLL_SECONDS)
        if os.getppid() != parent:
            os._exit(1)
