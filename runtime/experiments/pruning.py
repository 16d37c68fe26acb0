"""Experiment ``pruning``: actions per node before and after pruning, per motion library, at depth 3.

The paper's Table V: boxing 120.0 -> 35.5, sword 94.3 -> 68.2, running
95.8 -> 40.3 actions per node.  We plan one duel per library, both characters
at depth 3, for the first ``length`` seconds with seeds 0..N-1, and read the
planner's per-character metrics ``actions_before_pruning`` and
``actions_after_pruning``.  Those count the choices at every node expanded
with every variant (the first ``FINE_PLIES`` decisions of each tree; deeper
decisions take one clip per kind of action and would understate the width).
A character's ratio is weighted by its number of decisions when characters
and seeds are pooled.  With ``exact`` (the default outside ``--quick``) the
same scenes are also planned with ``exact=True``, every variant at every ply,
which counts every node of the tree.

Note that "actions" here are *variant groups*: clips of one kind whose
duration, displacement, turn and reach round to the same buckets are one
choice (``docs/planner.md``); the library holds more clips than that.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any

from compiler.compiled import CompiledStory
from runtime.motion.libraries import load_libraries
from runtime.progress import LineProgress

from .common import Column, Result, StoryLoader, parallel_map, variant

PAPER = {"boxing": (120.0, 35.5), "sword": (94.3, 68.2), "running": (95.8, 40.3)}
"""Table V: actions per node before and after pruning."""
STORIES = {"boxing": "infighter-vs-outboxer", "sword": "sword-duel", "running": "the-catch"}


@dataclass(frozen=True)
class Config:
    seeds: int = 2
    length: float = 8.0
    depth: int = 3
    exact: bool = True
    libraries: tuple[str, ...] = ("boxing", "sword", "running")

    @classmethod
    def full(cls) -> Config:
        return cls()

    @classmethod
    def quick(cls) -> Config:
        return cls(seeds=1, length=4.0, exact=False)


COLUMNS = [
    Column("library", "library"),
    Column("before", "before", "{:.1f}"),
    Column("after", "after", "{:.1f}"),
    Column("pruned_pct", "pruned %", "{:.1f}"),
    Column("paper_before", "paper before", "{:.1f}"),
    Column("paper_after", "paper after", "{:.1f}"),
    Column("paper_pruned_pct", "paper pruned %", "{:.1f}"),
    Column("exact_before", "exact: before", "{:.1f}"),
    Column("exact_after", "exact: after", "{:.1f}"),
    Column("decisions", "decisions"),
]


def pruning_run(story: CompiledStory, config: Config, seed: int, exact: bool, libraries: dict) -> dict[str, float]:
    """Decision-weighted actions per node before and after pruning over every character of one run."""
    from runtime.planner import SearchLimits, plan_story

    tl = plan_story(variant(story, seed=seed, length=config.length), libraries,
                    limits=SearchLimits(depth=config.depth, exact=exact), jobs=1)
    chars = tl.metrics.characters.values()
    decisions = sum(c.decisions for c in chars)
    return {"decisions": decisions,
            "before": sum(c.actions_before_pruning * c.decisions for c in chars),
            "after": sum(c.actions_after_pruning * c.decisions for c in chars)}


def run(config: Config, *, stories: StoryLoader, jobs: int | None = None,
        progress: LineProgress | None = None) -> Result:
    duels = {lib: stories(STORIES[lib]) for lib in config.libraries}
    libraries: dict = {}
    for s in duels.values():
        libraries.update(load_libraries(c.library for c in s.characters))
    modes = (False, True) if config.exact else (False,)
    tasks = [(lib, seed, exact) for exact in reversed(modes) for lib in config.libraries for seed in range(config.seeds)]
    runs = parallel_map(lambda t: pruning_run(duels[t[0]], config, t[1], t[2], libraries), tasks, jobs=jobs,
                        progress=progress, label=lambda t: f"{t[0]}, seed {t[1]}{', exact' if t[2] else ''}")
    rows = []
    for lib in config.libraries:
        row: dict[str, Any] = {"library": lib}
        for exact in modes:
            mine = [r for t, r in zip(tasks, runs) if t[0] == lib and t[2] == exact]
            n = sum(r["decisions"] for r in mine)
            before = sum(r["before"] for r in mine) / n if n else None
            after = sum(r["after"] for r in mine) / n if n else None
            prefix = "exact_" if exact else ""
            row[prefix + "before"] = None if before is None else round(before, 2)
            row[prefix + "after"] = None if after is None else round(after, 2)
            if not exact:
                row["decisions"] = n
                row["pruned_pct"] = None if not before else round(100 * (1 - after / before), 1)  # type: ignore[operator]
        row.setdefault("exact_before", None)
        row.setdefault("exact_after", None)
        pb, pa = PAPER.get(lib, (None, None))
        row["paper_before"], row["paper_after"] = pb, pa
        row["paper_pruned_pct"] = None if pb is None or pa is None else round(100 * (1 - pa / pb), 1)
        rows.append(row)
    finding = "; ".join(
        f"{r['library']}: {r['before']:.1f} -> {r['after']:.1f} ({r['pruned_pct']:.0f} % pruned; paper "
        f"{r['paper_before']:.1f} -> {r['paper_after']:.1f}, {r['paper_pruned_pct']:.0f} %)"
        for r in rows if r["before"] is not None and r["paper_before"] is not None) + "."
    setup = (f"one duel per library ({', '.join(f'{lib}: stories/{STORIES[lib]}.story' for lib in config.libraries)}), "
             f"first {config.length:g} s, seeds 0..{config.seeds - 1}, both characters at depth {config.depth}"
             + ("; also planned with exact=True" if config.exact else "") + ".")
    return Result(
        name="pruning", title=f"Actions per node before and after pruning (depth {config.depth})",
        claim="Table V: boxing 120.0 -> 35.5 (70.4 % pruned), sword 94.3 -> 68.2 (27.7 %), running 95.8 -> 40.3 "
              "(57.9 %).",
        setup=setup, columns=COLUMNS, rows=rows, finding=finding, config=asdict(config))


def plot(result: Result, ax: Any) -> None:
    """Before and after, ours beside the paper's, per library."""
    import numpy as np

    rows = result.rows
    x = np.arange(len(rows))
    w = 0.2
    ax.bar(x - 1.5 * w, [r["before"] or 0 for r in rows], w, color="#a8adb4", label="before (ours)")
    ax.bar(x - 0.5 * w, [r["after"] or 0 for r in rows], w, color="#2e86ab", label="after (ours)")
    ax.bar(x + 0.5 * w, [r["paper_before"] or 0 for r in rows], w, color="#e0c8a0", label="before (paper)")
    ax.bar(x + 1.5 * w, [r["paper_after"] or 0 for r in rows], w, color="#edae49", label="after (paper)")
    ax.set_xticks(x, [r["library"] for r in rows])
    ax.set_ylabel("actions per node")
    ax.set_title("pruning (Table V)")
    ax.legend(fontsize=8)
