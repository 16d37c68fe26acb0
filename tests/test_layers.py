"""The layers of docs/architecture.md hold as an import graph, imports inside functions included.

import-linter (``make lint``, run by ``make test``) checks the contracts between layers; this
checks what a layers contract cannot: no import cycle inside the motion package, and none between
the stages (dsl, compiler, runtime.motion, runtime.planner, runtime.render).  grimp, the graph
builder under import-linter, reads every import statement of a module wherever it stands.
"""

from __future__ import annotations

import grimp
import networkx as nx
import pytest

PACKAGES = ("dsl", "compiler", "runtime")
STAGES = ("dsl", "compiler", "runtime.motion", "runtime.planner", "runtime.render")


@pytest.fixture(scope="module")
def graph() -> grimp.ImportGraph:
    return grimp.build_graph(*PACKAGES)


def _digraph(graph: grimp.ImportGraph, name_of) -> nx.DiGraph:  # type: ignore[no-untyped-def]
    g = nx.DiGraph()
    for m in graph.modules:
        a = name_of(m)
        if a is None:
            continue
        g.add_node(a)
        for n in graph.find_modules_directly_imported_by(m):
            b = name_of(n)
            if b is not None and b != a:
                g.add_edge(a, b)
    return g


def _cycles(g: nx.DiGraph) -> list[list[str]]:
    return sorted(sorted(c) for c in nx.strongly_connected_components(g) if len(c) > 1)


def test_the_motion_package_has_no_import_cycle(graph: grimp.ImportGraph) -> None:
    inside = _digraph(graph, lambda m: m if m.startswith("runtime.motion") else None)
    assert inside.number_of_nodes() > 20  # the graph was really read
    assert _cycles(inside) == []


def test_the_stages_import_one_way(graph: grimp.ImportGraph) -> None:
    def stage(m: str) -> str | None:
        return next((s for s in STAGES if m == s or m.startswith(s + ".")), None)

    stages = _digraph(graph, stage)
    assert set(stages.nodes) == set(STAGES)
    assert _cycles(stages) == []
    assert nx.is_directed_acyclic_graph(stages)


def test_a_cycle_would_be_seen() -> None:
    g = nx.DiGraph([("a", "b"), ("b", "a"), ("b", "c")])
    assert _cycles(g) == [["a", "b"]]
