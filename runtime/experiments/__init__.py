"""runtime.experiments: the paper's claims as experiments anyone can rerun (``stagefight experiment NAME``).

One module per experiment, each planning one of the project's stories many
times and reducing the timelines to a table:

- ``intelligence``: depth 4 against depth 2 boxers, the deeper one's win rate;
- ``chase``: time to catch a depth-2 runaway for chasers of depth 2 to 5;
- ``path``: path following with the paper's separate cooperative score and
  with the folded objective of [1], depths 1 to 4;
- ``pruning``: actions per node before and after pruning (Table V);
- ``cost``: nodes and planning time per second of animation, depths 1 to 5.

Each module has a ``Config`` (its sizes; ``Config.full()`` and
``Config.quick()``), ``run(config, jobs=, progress=) -> Result`` and
``plot(result, ax)``.  ``runner`` runs them by name and writes the tables
(CSV, Markdown), plots (PNG) and an HTML page.  Nothing heavy is imported
until an experiment runs.
"""

from __future__ import annotations

import importlib
from types import ModuleType

NAMES = ("intelligence", "chase", "path", "pruning", "cost")


def module(name: str) -> ModuleType:
    """The module of experiment ``name`` (one of ``NAMES``)."""
    if name not in NAMES:
        raise KeyError(name)
    return importlib.import_module(f"{__name__}.{name}")


__all__ = ["NAMES", "module"]
