"""``--scheduler``: the planner's fan-out on a Dask cluster (runtime/distributed.py, docs/scale.md).

One LocalCluster of two in-process workers (``processes=False``: fast to start) serves the module;
plans with and without it must give the same bytes.  A plain plan never imports dask.
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from runtime.cli import main
from runtime.commands import options
from tests.imports import modules_loaded

distributed = pytest.importorskip("distributed")

ROOT = Path(__file__).resolve().parents[1]
SHORT = ROOT / "tests" / "stories" / "short.story"
CROWD = """Title: Small Crowd
Seed: 5
Length: 1s
Motions: boxing

CROWD GRID:
    3 pairs of boxers, intelligence 1
    in a grid of 3 by 1, 12 m apart around (0, 0)

EXT. GYM - DAY

CAMERA shows the whole scene.
"""
PLANNED = ("timeline.json", "timeline.npz", "story.json", "takes.json")


@pytest.fixture(scope="module")
def cluster():
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False, protocol="tcp",
                                  host="127.0.0.1", dashboard_address=":0") as c:  # a real address
        yield c


def planned_bytes(out: Path) -> dict[str, bytes]:
    """Every file a plan wrote but timings.json (the one measured, not computed)."""
    return {p.name: p.read_bytes() for p in sorted(out.iterdir())
            if p.is_file() and p.name != "timings.json" and not p.name.startswith(".")}


def plan(story: Path, out: Path, *extra: str) -> dict[str, bytes]:
    assert main(["plan", str(story), "-o", str(out), *extra]) == 0
    return planned_bytes(out)


@pytest.mark.slow
def test_crowd_and_takes_same_bytes_on_a_cluster(cluster, tmp_path, capsys):
    story = tmp_path / "crowd.story"
    story.write_text(CROWD)
    here = plan(story, tmp_path / "here", "--jobs", "2")
    there = plan(story, tmp_path / "there", "--scheduler", cluster.scheduler_address)
    assert set(here) >= {"timeline.json", "timeline.npz", "story.json"}
    assert here == there
    takes_here = plan(SHORT, tmp_path / "takes_here", "--takes", "2", "--jobs", "1")
    takes_there = plan(SHORT, tmp_path / "takes_there", "--takes", "2", "--scheduler", cluster.scheduler_address)
    assert "takes.json" in takes_here
    assert takes_here == takes_there
    err = capsys.readouterr().err
    assert "planning 2 takes" in err  # the takes' bar moved as the cluster's results came in


def test_fan_out_on_the_cluster_reports_each_item(cluster):
    from runtime.distributed import connected
    from runtime.planner import fanout

    seen: list[int] = []
    offset = 10  # a closure: it travels by value (cloudpickle)
    with connected(cluster.scheduler_address) as c:
        assert c.threads == 2 and fanout.worker_count(1) == 2 and fanout.available()
        out = fanout.fan_out(lambda x: x * x + offset, list(range(6)), workers=1,
                             on_done=lambda k, _r: seen.append(k))
    assert out == [x * x + offset for x in range(6)]
    assert sorted(seen) == list(range(6))
    assert fanout.worker_count(1) == 1  # the seam is gone with the block


def test_libraries_travel_as_references():
    from runtime.distributed import _Refs
    from runtime.motion.libraries import load_library
    from runtime.planner.libview import build_view

    lib = load_library("boxing")
    view = build_view(lib)
    refs = _Refs()
    blob = refs.pack({"lib": lib, "view": view, "n": 3})
    assert len(blob) < 10_000  # the view alone is ~80 MB by value
    back = refs.unpack(blob)
    assert back["lib"] is lib and back["view"] is view
    fresh = _Refs().unpack(blob)  # as a worker does: from its own cache
    assert fresh["lib"].name == "boxing" and (fresh["view"].table == view.table).all()


def test_unreachable_scheduler_is_one_line_and_exit_2(tmp_path, capsys, monkeypatch):
    import socket

    import runtime.distributed as dist

    monkeypatch.setattr(dist, "CONNECT_SECONDS", 0.5)
    with socket.socket() as s:  # a port nobody listens on
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    out = tmp_path / "out"
    assert main(["plan", str(SHORT), "-o", str(out), "--scheduler", f"127.0.0.1:{port}"]) == 2
    err = capsys.readouterr().err
    assert f"error: cannot reach the Dask scheduler at tcp://127.0.0.1:{port} within 0.5 s" in err
    assert "Traceback" not in err
    assert not out.exists()  # before any work


def test_bad_address_is_an_argument_error():
    for text in ("nowhere", "tcp://host", "http://host:80", "host:0", "host:70000", "host:８７"):
        with pytest.raises(Exception, match="is not a scheduler address"):
            options.scheduler(text)
    assert options.scheduler("10.0.0.5:8786") == "tcp://10.0.0.5:8786"
    assert options.scheduler("tls://head:8786") == "tls://head:8786"


def test_render_from_refuses_the_scheduler(capsys):
    assert main(["render", "--from", "somewhere", "--scheduler", "127.0.0.1:8786"]) == 2
    assert "--scheduler plans on a cluster; --from plans nothing" in capsys.readouterr().err


def test_a_worker_with_other_code_is_refused(cluster, monkeypatch):
    import threading

    import runtime.distributed as dist
    from runtime.errors import RuntimeFailure

    real = dist.identity

    def identity() -> tuple[str, str]:  # the in-process workers answer from their own threads
        return real() if threading.current_thread() is threading.main_thread() else ("0.0.1", "0" * 64)

    monkeypatch.setattr(dist, "identity", identity)
    with pytest.raises(RuntimeFailure, match=r"runs stagefight 0\.0\.1 \(here: stagefight "):
        with dist.connected(cluster.scheduler_address):
            pass


@pytest.mark.slow
def test_a_dead_worker_is_a_clear_error():
    from runtime.distributed import connected
    from runtime.errors import RuntimeFailure
    from runtime.planner import fanout

    import dask

    with dask.config.set({"distributed.scheduler.allowed-failures": 0}), \
            distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=":0") as c:
        with connected(c.scheduler_address), pytest.raises(RuntimeFailure, match="died while working"):
            fanout.fan_out(lambda _x: os._exit(1), [1, 2], workers=2)


@pytest.mark.slow
def test_a_plain_plan_imports_no_dask(tmp_path):
    assert modules_loaded("from runtime.cli import main; "
                          f"assert main(['plan', {str(SHORT)!r}, '-o', {str(tmp_path / 'out')!r}, '--jobs', '1']) == 0",
                          ("dask", "distributed", "cloudpickle", "runtime.distributed")) == []
