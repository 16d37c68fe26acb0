"""runtime.timeline: typed events and metrics, the format version, and runtime.files beneath it."""

from __future__ import annotations

import json
import typing
from pathlib import Path

import numpy as np
import pytest

from runtime.files import atomic_write_text, npz_bytes
from runtime.timeline import (
    DETAIL_TYPES,
    VERSION,
    BlockDetail,
    BlowDetail,
    CharacterMetrics,
    CharacterTrack,
    CheckPointDetail,
    CheckPointRecord,
    Event,
    EventKind,
    IntelligenceDetail,
    Metrics,
    NoDetail,
    PropCollisionDetail,
    RequirementDetail,
    RequirementOutcome,
    SkeletonData,
    StyleDetail,
    Timeline,
)


def every_kind() -> list[Event]:
    return [
        Event(0.0, "enter", "HERO"),
        Event(0.5, "hit", "HERO", "BRUTE", BlowDetail(1.25, "head", 5.5, "jab_0", "stagger")),
        Event(0.6, "catch", "HERO", "BRUTE", BlowDetail(0.0, "upper_torso", 2.0, "grab_0", "")),
        Event(0.7, "blocked", "BRUTE", "HERO", BlockDetail("left_hand", "hook_1")),
        Event(0.8, "prop_collision", "HERO", "CAR", PropCollisionDetail(8.0)),
        Event(0.9, "checkpoint", "HERO", None, CheckPointDetail(0, 0.25, 0.55)),
        Event(1.0, "requirement_met", "BRUTE", "HERO", RequirementDetail("must", ("fall",), 12)),
        Event(1.1, "requirement_missed", "HERO", None, RequirementDetail("must_not", ("jab", "right"), 13)),
        Event(1.2, "style_change", "HERO", None, StyleDetail("brawler")),
        Event(1.3, "intelligence_change", "HERO", None, IntelligenceDetail(4)),
    ]


def small_timeline() -> Timeline:
    f = 4
    track = CharacterTrack(
        name="HERO", colour=(0.1, 0.2, 0.9), library="boxing",
        skeleton=SkeletonData(("Hips",), (-1,), ((0.0, 0.0, 0.0),), ("ZYX",)),
        part_names=("head",), part_radii=(0.1,),
        path=(CheckPointRecord((2.0, 0.0), 1.0, 1.55, 0.25), CheckPointRecord((5.0, 3.0), None, None, -1.0)),
        joints=np.zeros((f, 1, 3), np.float32), capsules=np.zeros((f, 1, 2, 3), np.float32),
        root_positions=np.zeros((f, 3), np.float32), rotations=np.zeros((f, 1, 4), np.float32),
        visible=np.ones(f, bool),
    )
    metrics = Metrics(
        characters={"HERO": CharacterMetrics(1.25, 0.0, 2, 0, 1, 0, 5, 120, 30.5, 9.25, 3)},
        requirements=(RequirementOutcome("HERO", "must_not", ("jab", "right"), None, 20.0, (1.0, 2.0), None, False, 13),),
    )
    return Timeline("T", "t.story", 3, 30.0, f, f / 30, characters=[track], events=every_kind(), metrics=metrics)


def test_every_event_kind_has_a_detail_record() -> None:
    assert set(DETAIL_TYPES) == set(typing.get_args(EventKind))
    assert {e.kind for e in every_kind()} == set(DETAIL_TYPES)


def test_an_event_refuses_the_wrong_detail_or_an_unknown_kind() -> None:
    with pytest.raises(TypeError, match="a hit event carries a BlowDetail, not a BlockDetail"):
        Event(0.0, "hit", "A", "B", BlockDetail("head", "jab_0"))
    with pytest.raises(TypeError, match="carries a CheckPointDetail, not a NoDetail"):
        Event(0.0, "checkpoint", "A")
    with pytest.raises(ValueError, match="unknown event kind 'punch'"):
        Event(0.0, "punch", "A", None, NoDetail())  # type: ignore[arg-type]


def test_typed_records_round_trip(tmp_path: Path) -> None:
    tl = small_timeline()
    j, _ = tl.save(tmp_path)
    back = Timeline.load(j)
    assert back.events == tl.events
    assert back.metrics == tl.metrics
    assert back.characters[0].path == tl.characters[0].path
    assert back.to_json() == tl.to_json()


def test_the_file_keeps_each_fact_once(tmp_path: Path) -> None:
    data = json.loads(small_timeline().to_json())
    assert data["version"] == VERSION
    assert set(data["metrics"]) == {"characters", "requirements", "solidity"}  # check points live in the tracks only
    assert data["characters"][0]["path"][0] == {"position": [2.0, 0.0], "time": 1.0, "reached": 1.55, "error": 0.25}


def test_check_point_lateness() -> None:
    on, untimed = small_timeline().characters[0].path
    assert on.late == pytest.approx(0.55) and untimed.late is None
    assert CheckPointRecord((0.0, 0.0), 2.0, None, 1.0).late is None


def test_an_unknown_version_is_refused_with_what_to_do(tmp_path: Path) -> None:
    j, _ = small_timeline().save(tmp_path)
    data = json.loads(j.read_text())
    data["version"] = 2  # the last version without the requirements' reasons
    j.write_text(json.dumps(data))
    with pytest.raises(ValueError, match=r"format version 2; this stagefight reads version 3 only: plan the story again"):
        Timeline.load(j)


def test_a_misspelt_metric_is_an_error_not_a_blank() -> None:
    m = small_timeline().metrics.characters["HERO"]
    with pytest.raises(AttributeError):
        m.damage_delt  # type: ignore[attr-defined]


def test_npz_bytes_are_deterministic_and_writes_atomic(tmp_path: Path) -> None:
    arrays = {"b": np.arange(6, dtype=np.float32).reshape(2, 3), "a": np.ones(3, bool)}
    assert npz_bytes(arrays) == npz_bytes(dict(reversed(list(arrays.items()))))
    out = tmp_path / "deep" / "x.txt"
    atomic_write_text(out, "hé\n")
    assert out.read_bytes() == "hé\n".encode() and [p.name for p in out.parent.iterdir()] == ["x.txt"]


def test_a_record_missing_a_field_is_a_value_error(tmp_path: Path) -> None:
    j, _ = small_timeline().save(tmp_path)
    data = json.loads(j.read_text())
    del data["events"][1]["detail"]["damage"]
    j.write_text(json.dumps(data))
    with pytest.raises(ValueError, match="a hit event at 0.5 s: .*damage"):
        Timeline.load(j)
    del data["events"][1]
    del data["metrics"]["characters"]["HERO"]["nodes"]
    j.write_text(json.dumps(data))
    with pytest.raises(ValueError, match="metrics: .*nodes"):
        Timeline.load(j)
