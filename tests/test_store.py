"""Compiled libraries on disk: the file format (round trip, stale and corrupt files), the cache's keys, the front door."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from runtime.errors import LibraryError, MotionFileError
from runtime.motion import cache, cachedir, libraries, store
from runtime.motion.libraries import import_library, library_names, load_library, read_library, save_library
from tests.motionkit import fake_session_files, small_library, write_session


def _same(a, b) -> None:  # type: ignore[no-untyped-def]
    assert a.name == b.name and a.fps == b.fps
    assert a.skeleton.same_as(b.skeleton) and a.skeleton.end_sites == b.skeleton.end_sites
    assert a.parts == b.parts
    assert a.actions == b.actions
    for k in ("offsets", "root", "capsules", "joints", "rotations", "root_height"):
        assert np.array_equal(getattr(a, k), getattr(b, k)), k
    assert a.table == pytest.approx(b.table, abs=1e-6)
    assert a.top_speed == pytest.approx(b.top_speed, abs=1e-6)
    assert (a.attack_range, a.defence_range) == pytest.approx((b.attack_range, b.defence_range))
    assert a.graph.number_of_edges() == b.graph.number_of_edges()


def test_round_trip(tmp_path: Path) -> None:
    lib = small_library("sword")
    npz, js = save_library(lib, tmp_path / "sword", key="abc")
    back = read_library(tmp_path / "sword", key="abc")
    assert back is not None
    _same(lib, back)
    # the same library gives the same bytes
    first = (npz.read_bytes(), js.read_bytes())
    save_library(back, tmp_path / "again", key="abc")
    assert (tmp_path / "again.npz").read_bytes() == first[0]
    doc = json.loads(js.read_text())
    assert doc["format"] == "stagefight.library" and doc["version"] == store.STORE_VERSION
    assert doc["summary"]["actions"] == len(lib.actions)
    # the front door's save and read are the file format's
    assert (libraries.save_library, libraries.read_library) == (store.save_library, store.read_library)


@pytest.mark.parametrize("damage", ["key", "version", "npz", "truncated_json", "missing_npz", "shape"])
def test_stale_or_corrupt_files_are_not_trusted(tmp_path: Path, damage: str) -> None:
    lib = small_library("boxing")
    npz, js = save_library(lib, tmp_path / "lib", key="k1")
    key = "k1"
    if damage == "key":
        key = "k2"
    elif damage == "version":
        doc = json.loads(js.read_text())
        doc["version"] = store.STORE_VERSION + 1
        js.write_text(json.dumps(doc))
    elif damage == "npz":
        data = bytearray(npz.read_bytes())
        data[len(data) // 2] ^= 0xFF
        npz.write_bytes(bytes(data))
    elif damage == "truncated_json":
        js.write_text(js.read_text()[:1000])
    elif damage == "missing_npz":
        npz.unlink()
    elif damage == "shape":
        doc = json.loads(js.read_text())
        doc["actions"][0]["frames"] += 1
        js.write_text(json.dumps(doc))
    assert read_library(tmp_path / "lib", key=key) is None


def test_builtin_front_door_builds_once_then_reads(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    calls = fake_session_files(monkeypatch)
    said: list[str] = []
    lib = load_library("running", cache_dir=tmp_path, progress=said.append)
    assert calls == ["running"] and any("building running" in s for s in said)
    assert (tmp_path / "libraries" / "running.json").is_file()
    built = []
    monkeypatch.setattr(libraries, "build_from", lambda *a, **k: built.append(1))
    again = load_library("running", cache_dir=tmp_path, progress=said.append)
    assert not built
    _same(lib, again)


def test_changed_inputs_or_a_corrupt_file_rebuild(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    fake_session_files(monkeypatch)
    quiet = lambda _m: None  # noqa: E731
    lib = load_library("boxing", cache_dir=tmp_path, progress=quiet)
    ann = next((tmp_path / "sessions").rglob("*.annotations.txt"))
    # relabel the first action: the key changes, the library is rebuilt from the new annotations
    lines = ann.read_text().splitlines()
    k = next(i for i, line in enumerate(lines) if line and not line.startswith("#"))
    words = lines[k].split()
    lines[k] = " ".join(words[:2] + ["guard", "transition"])
    ann.write_text("\n".join(lines) + "\n")
    rebuilt = load_library("boxing", cache_dir=tmp_path, progress=quiet)
    assert rebuilt.actions[0].base == "guard"
    assert json.loads((tmp_path / "libraries" / "boxing.json").read_text())["key"] != ""
    # a corrupt npz is rebuilt, not trusted
    npz = tmp_path / "libraries" / "boxing.npz"
    npz.write_bytes(npz.read_bytes()[:100])
    again = load_library("boxing", cache_dir=tmp_path, progress=quiet)
    _same(rebuilt, again)
    assert len(lib.actions) == len(again.actions)


def test_import_amend_and_names(tmp_path: Path) -> None:
    bvh_file, ann = write_session(tmp_path / "src", "boxing", name="take1")
    quiet = lambda _m: None  # noqa: E731
    lib = import_library("mine", [bvh_file], cache_dir=tmp_path / "cache", progress=quiet)
    assert lib.meta["vocabulary"] == "boxing" and len(lib.actions) >= 20
    assert "mine" in library_names(tmp_path / "cache")
    assert load_library("mine", cache_dir=tmp_path / "cache", progress=quiet).actions == lib.actions
    # with the ground truth as the animator's annotation file, the library takes its labels
    amended = import_library("mine", [bvh_file], annotations=[ann], cache_dir=tmp_path / "cache", progress=quiet)
    truth = [line.split()[2] for line in ann.read_text().splitlines() if line and not line.startswith("#")]
    assert [a.base for a in amended.actions] == truth
    # the source may go away: the import keeps its own copy
    bvh_file.unlink()
    assert load_library("mine", cache_dir=tmp_path / "cache", progress=quiet).actions == amended.actions


def test_import_errors(tmp_path: Path) -> None:
    with pytest.raises(LibraryError, match="built-in"):
        import_library("boxing", ["x.bvh"], cache_dir=tmp_path)
    with pytest.raises(LibraryError, match="not a library name"):
        import_library("My Lib", ["x.bvh"], cache_dir=tmp_path)
    bad = tmp_path / "bad.bvh"
    bad.write_text("HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition Zposition "
                   "Zrotation Yrotation Xrotation\n}\nMOTION\nFrames: 2\nFrame Time: 0.0166667\n0 0 0 0 0 0\n")
    with pytest.raises(MotionFileError, match="bad.bvh"):
        import_library("bad", [bad], cache_dir=tmp_path)
    assert not (tmp_path / "imports" / "bad").exists()  # nothing half-imported
    with pytest.raises(LibraryError) as err:
        load_library("boxng", cache_dir=tmp_path)
    assert 'did you mean "boxing"?' in (err.value.hint or "")


def test_the_code_version_is_every_source_file_of_the_package(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    real = cachedir.source_hash()
    assert {p.name for p in cachedir.PACKAGE.rglob("*.py")} >= {"library.py", "session.py", "boxing.py"}
    pkg = tmp_path / "motion"
    (pkg / "generate").mkdir(parents=True)
    (pkg / "a.py").write_text("x = 1\n")
    (pkg / "generate" / "b.py").write_text("y = 2\n")
    monkeypatch.setattr(cachedir, "PACKAGE", pkg)
    try:
        cachedir.source_hash.cache_clear()
        first = cachedir.source_hash()
        (pkg / "generate" / "b.py").write_text("y = 3\n")  # a generator module counts
        cachedir.source_hash.cache_clear()
        second = cachedir.source_hash()
        (pkg / "c.py").write_text("")  # so does a new, empty module
        cachedir.source_hash.cache_clear()
        assert len({first, second, cachedir.source_hash()}) == 3
    finally:
        monkeypatch.undo()
        cachedir.source_hash.cache_clear()
    assert cachedir.source_hash() == real


def test_the_key_changes_with_the_code(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    bvh_file, ann = write_session(tmp_path, "boxing")
    spec = libraries.Inputs("mine", (bvh_file,), (ann,), "boxing")
    key = spec.key()
    assert spec.key() == key
    monkeypatch.setattr(cache, "source_hash", lambda: "other code")
    assert spec.key() != key
