"""`stagefight check` and `stagefight compile`: not built yet (issue 2)."""

from __future__ import annotations

import argparse


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    pass
