"""The files between the stages round-trip: compiled stories and timelines."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from compiler.compiled import (
    CameraDirective,
    Character,
    CheckPoint,
    CompetitiveTerms,
    CompiledStory,
    CooperativeTerms,
    Opponent,
    Phase,
    Prop,
    Requirement,
    Scene,
)
from runtime.timeline import (
    ActionRecord,
    BlowDetail,
    CharacterMetrics,
    CharacterTrack,
    Event,
    Metrics,
    PropTrack,
    SkeletonData,
    Timeline,
)


def small_story() -> CompiledStory:
    comp = CompetitiveTerms(10, 0, 10, 0.8, 1000, 1000, 1000, 10, 0, 0, 5)
    coop = CooperativeTerms(0, 10, 100000)
    hero = Character(
        name="HERO", library="boxing", colour=(0.1, 0.2, 0.9), colour_name="blue", team=None,
        start=(0.0, 0.0), facing=None, facing_target="BRUTE", enters=0.0,
        phases=(Phase(0.0, "boxer", comp, coop, 2),),
        opponents=(Opponent("BRUTE", "fights", 0.0),),
        path=(CheckPoint((2.0, 0.0), None), CheckPoint((5.0, 3.0), 12.0, (("fall",),))),
        requirements=(Requirement("must_not", ("fall",), None, 30.0, line=3),),
    )
    return CompiledStory(
        title="T", author=None, source="t.story", seed=7, length=40.0, frame_rate=30.0,
        default_library="boxing", characters=(hero,),
        props=(Prop("CAR", (4.5, 1.8, 1.5), (-15.0, 14.0), (25.0, 14.0), 8.0, 30.0, 0.0),),
        scenes=(Scene("EXT. STREET - NIGHT", 0.0),),
        camera=(CameraDirective(0.0, "follow", ("HERO",)),),
    )


def test_compiled_story_round_trip() -> None:
    s = small_story()
    text = s.to_json()
    back = CompiledStory.from_json(text)
    assert back == s
    assert back.to_json() == text


def test_prop_motion() -> None:
    car = small_story().props[0]
    assert car.position_at(0.0) == (-15.0, 14.0)
    assert np.allclose(car.position_at(31.0), (-7.0, 14.0))
    assert car.position_at(100.0) == (25.0, 14.0)


def test_timeline_round_trip(tmp_path: Path) -> None:
    f = 5
    track = CharacterTrack(
        name="HERO", colour=(0.1, 0.2, 0.9), library="boxing",
        skeleton=SkeletonData(("Hips",), (-1,), ((0.0, 0.0, 0.0),), ("ZYX",)),
        part_names=("head",), part_radii=(0.1,),
        actions=(ActionRecord(0.0, 1.0, "jab_0", ("jab", "attack"), "attack"),),
        joints=np.ones((f, 1, 3), np.float32), capsules=np.ones((f, 1, 2, 3), np.float32),
        root_positions=np.ones((f, 3), np.float32), rotations=np.ones((f, 1, 4), np.float32),
        visible=np.ones(f, bool),
    )
    prop = PropTrack("CAR", (4.5, 1.8, 1.5), (0.5, 0.5, 0.5), np.zeros((f, 2), np.float32), np.zeros(f, np.float32))
    tl = Timeline("T", "t.story", 7, 30.0, f, f / 30, scenes=(Scene("EXT. A", 0.0),), characters=[track], props=[prop],
                  events=[Event(0.5, "hit", "HERO", "BRUTE", BlowDetail(1.5, "head", 4.0, "jab_0", ""))],
                  metrics=Metrics({"HERO": CharacterMetrics(1.5, 0.0, 1, 0, 0, 0, 3, 40, 12.0, 4.5, 0)}))
    j, n = tl.save(tmp_path)
    first = (j.read_bytes(), n.read_bytes())
    back = Timeline.load(j)
    assert back.to_json() == tl.to_json()
    assert np.array_equal(back.characters[0].capsules, track.capsules)
    back.save(tmp_path / "again")
    assert (tmp_path / "again" / "timeline.npz").read_bytes() == first[1]
