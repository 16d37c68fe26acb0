"""Running experiments by name and writing what they found: tables (CSV, Markdown, text), plots, an HTML page.

``run_experiment(name, stories=, seeds=, quick=)`` builds the experiment's
``Config`` (full or quick sizes, the seed count overridden) and runs it on the
compiled stories ``stories`` gives (the command compiles them).
``write_result(result, out_dir)`` writes ``NAME.csv``, ``NAME.md``,
``NAME.json`` and ``NAME.png``; ``write_index(results, out_dir)`` writes
``index.html`` linking and showing all of them (jinja2, autoescaped: no
text becomes markup).  Plots use matplotlib's Agg canvas, never pyplot.

An experiment's runs go through ``common.parallel_map`` and so ``planner.fanout.fan_out``: under
``stagefight experiment --scheduler ADDRESS`` (``fanout.remote``) they run on a Dask cluster,
with the same numbers (docs/scale.md); nothing here changes.
"""

from __future__ import annotations

import csv
import dataclasses
import io
import json
import os
import platform
import time
from collections.abc import Sequence
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from runtime.files import atomic_write_bytes, atomic_write_text
from runtime.progress import LineProgress

from . import NAMES, module
from .common import Column, Result, StoryLoader


def make_config(name: str, *, seeds: int | None = None, quick: bool = False, exact: bool = False) -> Any:
    """The experiment's sizes: quick or full, with ``seeds`` seeds when given; ``exact``: every variant at
    every ply, for the experiments whose ``Config`` has that switch (chase, pruning; the others ignore it)."""
    cfg_type = module(name).Config
    config = cfg_type.quick() if quick else cfg_type.full()
    if exact and "exact" in {f.name for f in dataclasses.fields(config)}:
        config = dataclasses.replace(config, exact=True)
    if seeds is not None:
        if seeds < 1:
            raise ValueError("--seeds must be at least 1")
        config = dataclasses.replace(config, seeds=seeds)
    return config


def run_experiment(name: str, *, stories: StoryLoader, seeds: int | None = None, quick: bool = False,
                   jobs: int | None = None, progress: LineProgress | None = None, config: Any = None,
                   exact: bool = False) -> Result:
    """Run experiment ``name`` on the stories ``stories`` gives, and time it (wall clock)."""
    config = config if config is not None else make_config(name, seeds=seeds, quick=quick, exact=exact)
    start = time.perf_counter()
    result: Result = module(name).run(config, stories=stories, jobs=jobs, progress=progress)
    result.seconds = round(time.perf_counter() - start, 1)
    result.config = {**result.config, "quick": quick}
    return result


# ---- tables ------------------------------------------------------------------

def text_table(result: Result) -> str:
    """The table as aligned plain text, for a terminal."""
    cols = result.columns
    cells = [[c.show(r.get(c.key)) for c in cols] for r in result.rows]
    widths = [max([len(c.header)] + [len(row[k]) for row in cells]) for k, c in enumerate(cols)]
    lines = ["  ".join(c.header.rjust(w) for c, w in zip(cols, widths)),
             "  ".join("-" * w for w in widths)]
    lines += ["  ".join(v.rjust(w) for v, w in zip(row, widths)) for row in cells]
    return "\n".join(lines)


def markdown_table(result: Result) -> str:
    cols = result.columns
    lines = ["| " + " | ".join(c.header for c in cols) + " |",
             "|" + "|".join("---:" if _numeric(result, c) else "---" for c in cols) + "|"]
    lines += ["| " + " | ".join(c.show(r.get(c.key)) for c in cols) + " |" for r in result.rows]
    return "\n".join(lines)


def _numeric(result: Result, column: Column) -> bool:
    return any(isinstance(r.get(column.key), (int, float)) and not isinstance(r.get(column.key), bool)
               for r in result.rows)


def csv_text(result: Result) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow([c.key for c in result.columns])
    for r in result.rows:
        w.writerow(["" if r.get(c.key) is None else r.get(c.key) for c in result.columns])
    return buf.getvalue()


def report_text(result: Result) -> str:
    """What the command prints: title, claim, table, finding, sizes and time."""
    return "\n".join([
        f"{result.title}", f"paper: {result.claim}", "", text_table(result), "",
        f"found: {result.finding}", f"setup: {result.setup}", f"({result.seconds:.0f} s)",
    ])


def markdown_report(result: Result) -> str:
    return "\n".join([
        f"## {result.title}", "", f"**Paper:** {result.claim}", "", markdown_table(result), "",
        f"**Found:** {result.finding}", "", f"**Setup:** {result.setup} ({result.seconds:.0f} s wall clock)", "",
        f"![{result.name}]({result.name}.png)", "",
    ])


# ---- plots -------------------------------------------------------------------

def plot_png(result: Result, path: str | os.PathLike[str]) -> Path:
    """The experiment's figure as a PNG (Agg canvas; no pyplot, no display)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(7.0, 4.2), dpi=100, layout="constrained")
    FigureCanvasAgg(fig)
    module(result.name).plot(result, fig.add_subplot())
    buf = io.BytesIO()
    fig.savefig(buf, format="png", metadata={"Software": None})
    atomic_write_bytes(path, buf.getvalue())
    return Path(path)


# ---- files -------------------------------------------------------------------

def write_result(result: Result, out_dir: str | os.PathLike[str]) -> list[Path]:
    """NAME.csv, NAME.md, NAME.json and NAME.png in ``out_dir``."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths = [out / f"{result.name}.csv", out / f"{result.name}.md", out / f"{result.name}.json"]
    atomic_write_text(paths[0], csv_text(result))
    atomic_write_text(paths[1], markdown_report(result))
    atomic_write_text(paths[2], json.dumps(result_record(result), indent=1, sort_keys=True) + "\n")
    paths.append(plot_png(result, out / f"{result.name}.png"))
    return paths


def result_record(result: Result) -> dict[str, Any]:
    """Everything about a result, for NAME.json."""
    return {"name": result.name, "title": result.title, "claim": result.claim, "setup": result.setup,
            "finding": result.finding, "config": _jsonable(result.config), "seconds": result.seconds,
            "summary": result.summary, "rows": result.rows}


def _jsonable(value: Any) -> Any:
    if isinstance(value, dict):
        return {k: _jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    return value


def machine() -> str:
    """A line describing this machine, for the page."""
    cpu = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return f"{cpu}, {os.cpu_count()} cores, Python {platform.python_version()}, {platform.system()}"


def write_index(results: Sequence[Result], out_dir: str | os.PathLike[str], *, command: str = "") -> Path:
    """index.html: every experiment's claim, finding, table and plot, with links to its files."""
    import jinja2

    env = jinja2.Environment(loader=jinja2.FileSystemLoader(str(Path(__file__).parent / "templates")),
                             autoescape=True, undefined=jinja2.StrictUndefined, trim_blocks=True, lstrip_blocks=True)
    page = env.get_template("index.html.j2").render(
        results=[{"r": r, "headers": [c.header for c in r.columns],
                  "cells": [[c.show(row.get(c.key)) for c in r.columns] for row in r.rows]} for r in results],
        command=command, machine=machine(),
        date=datetime.now(UTC).strftime("%Y-%m-%d %H:%M UTC"),
        total=sum(r.seconds for r in results))
    path = Path(out_dir) / "index.html"
    atomic_write_text(path, page)
    return path


def run_all(out_dir: str | os.PathLike[str], *, stories: StoryLoader, seeds: int | None = None, quick: bool = False,
            jobs: int | None = None, progress: LineProgress | None = None, names: Sequence[str] = NAMES,
            command: str = "", exact: bool = False) -> list[Result]:
    """Every experiment in turn, each written as soon as it is done; then the page."""
    results = []
    for name in names:
        if progress:
            progress(f"running {name}")
        result = run_experiment(name, stories=stories, seeds=seeds, quick=quick, jobs=jobs, progress=progress, exact=exact)
        write_result(result, out_dir)
        results.append(result)
        write_index(results, out_dir, command=command)
    return results
