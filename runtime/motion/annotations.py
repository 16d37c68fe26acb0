"""Action annotations: the plain-text file of a session's action boundaries and labels.

The generator writes one beside every session it makes (ground truth for the
analyzer's score); a person writes or amends one by hand to correct an
analyzer's segmentation of a real capture.  The format, version 1::

    # stagefight annotations v1
    # session boxing_01.bvh, 60 fps; frames are 0-based, end exclusive
    0    48   guard     transition
    48   91   jab       attack left punch part=left_hand targets=head directions=front active=58-70
    91   140  duck      defence covers=head,upper_torso directions=front,horizontal

One action per line: start frame, end frame (exclusive), base tag, category,
then any modifier tags (``left``, ``high``, ``punch``...) and ``key=value``
fields, separated by spaces or tabs.  Frames count from 0 at the first frame
of the BVH file the annotations sit beside.  Actions are contiguous: each
starts where the previous one ended.  ``#`` starts a comment (a whole line or
the end of one); blank lines are ignored.  The first line may declare the
version (``# stagefight annotations v1``); a ``# session NAME, FPS fps`` line
names the session and its frame rate.

Fields (lists are comma-separated, no spaces):

    part=left_hand            the striking body part of an attack (a body part name of
                              ``runtime.motion.vocabulary.PART_NAMES`` or ``sword``)
    targets=head,upper_torso  positions an attack aims at (head, upper_torso, lower_torso, legs)
    covers=head               positions a defence covers (same names)
    directions=front          directions an attack comes from, or a defence covers:
                              front, horizontal, upwards, downwards
    active=58-70              frames [first, last) in which an attack can land (session
                              frames, within the action)
    speed=3.52                mean speed of the root over the action, m/s (locomotion)
    impact=6.81               speed of the striking part at its fastest in the active
                              frames, m/s

Base tags and modifiers are words (lowercase letters, digits and ``_``) of
the vocabularies: ``read(..., vocabulary=...)`` checks them against a
library's vocabulary, and without one against every built-in vocabulary (an
import whose vocabulary is guessed later: a misspelt tag would otherwise
become an action of its own).  Errors name the file and line
(``runtime.errors.MotionFileError``), with a did-you-mean for a tag.
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass, field, replace
from pathlib import Path

from dsl.errors import did_you_mean
from runtime.errors import MotionFileError
from runtime.files import atomic_write_text

from .vocabulary import BUILTIN, CATEGORIES, DIRECTIONS, MODIFIERS, PART_NAMES, POSITIONS

HEADER = "# stagefight annotations v1"
FORMAT_VERSION = 1
STRIKING_PARTS = PART_NAMES + ("sword",)
FIELDS = ("part", "targets", "covers", "directions", "active", "speed", "impact")
"""The key=value fields, in the order they are written."""

ANY_VOCABULARY: dict[str, frozenset[str]] = {
    base: frozenset(v[base] for v in BUILTIN.values() if base in v) for voc in BUILTIN.values() for base in voc}
"""Base tag -> its categories in any built-in vocabulary: what an annotation file read without a
vocabulary may name."""

_WORD = re.compile(r"^[a-z][a-z0-9_]*$")
_HEADER = re.compile(r"^#\s*stagefight annotations v(\S+)\s*$")
_SESSION = re.compile(r"^#\s*session\s+(?P<name>[^,;]+?)\s*(?:,\s*(?P<fps>[0-9.]+)\s*fps)?\s*(?:;.*)?$")


@dataclass(frozen=True)
class ActionAnnotation:
    """One action of a session: its frames, tags and what it attacks or covers."""

    start: int
    """First frame (0-based)."""
    end: int
    """Frame just past the last one."""
    base: str
    """What the action is: ``jab``, ``duck``, ``fall``..."""
    category: str
    """``attack``, ``defence``, ``transition`` or ``reaction``."""
    modifiers: tuple[str, ...] = ()
    """More tags: ``left``/``right``, ``high``/``low``, ``horizontal``, ``punch``, ``step``..."""
    part: str | None = None
    """The striking body part of an attack."""
    targets: tuple[str, ...] = ()
    """Positions an attack aims at."""
    covers: tuple[str, ...] = ()
    """Positions a defence covers."""
    directions: tuple[str, ...] = ()
    """Directions an attack comes from, or a defence covers."""
    active: tuple[int, int] | None = None
    """Session frames [first, last) in which an attack can land."""
    speed: float | None = None
    """Mean root speed over the action, m/s."""
    impact: float | None = None
    """Speed of the striking part at its fastest in the active frames, m/s."""

    @property
    def tags(self) -> tuple[str, ...]:
        """Base tag, category, then modifiers."""
        return (self.base, self.category) + self.modifiers

    @property
    def frames(self) -> int:
        return self.end - self.start

    def shifted(self, frames: int) -> ActionAnnotation:
        """The same action ``frames`` later (negative: earlier)."""
        act = None if self.active is None else (self.active[0] + frames, self.active[1] + frames)
        return replace(self, start=self.start + frames, end=self.end + frames, active=act)


@dataclass(frozen=True)
class AnnotationFile:
    """The contents of an annotation file."""

    actions: tuple[ActionAnnotation, ...]
    session: str | None = None
    """The BVH file it annotates, when the file says."""
    fps: float | None = None
    """Its frame rate, when the file says."""
    path: str = field(default="<string>", compare=False)


def format_line(a: ActionAnnotation) -> str:
    """One action as a line of the file."""
    words = [f"{a.start:<6d}", f"{a.end:<6d}", f"{a.base:<13s}", a.category]
    words += list(a.modifiers)
    if a.part is not None:
        words.append(f"part={a.part}")
    if a.targets:
        words.append("targets=" + ",".join(a.targets))
    if a.covers:
        words.append("covers=" + ",".join(a.covers))
    if a.directions:
        words.append("directions=" + ",".join(a.directions))
    if a.active is not None:
        words.append(f"active={a.active[0]}-{a.active[1]}")
    if a.speed is not None:
        words.append(f"speed={a.speed:.2f}")
    if a.impact is not None:
        words.append(f"impact={a.impact:.2f}")
    return " ".join(words).rstrip()


def dumps(actions: list[ActionAnnotation] | tuple[ActionAnnotation, ...], *, session: str | None = None,
          fps: float | None = None) -> str:
    """The text of an annotation file (the same actions give the same bytes)."""
    lines = [HEADER]
    if session is not None:
        rate = "" if fps is None else f", {fps:g} fps"
        lines.append(f"# session {session}{rate}; frames are 0-based, end exclusive")
    else:
        lines.append("# frames are 0-based, end exclusive")
    lines.append("# start end   base          category [modifiers] [key=value fields]")
    lines += [format_line(a) for a in actions]
    return "\n".join(lines) + "\n"


def write(path: str | os.PathLike[str], actions: list[ActionAnnotation] | tuple[ActionAnnotation, ...], *,
          session: str | None = None, fps: float | None = None) -> None:
    """Write an annotation file atomically."""
    atomic_write_text(path, dumps(actions, session=session, fps=fps))


def read(path: str | os.PathLike[str], *, vocabulary: dict[str, str] | None = None,
         frames: int | None = None) -> AnnotationFile:
    """Read an annotation file; see ``parse`` for the checks."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise MotionFileError("annotation file not found", path=str(p)) from None
    except UnicodeDecodeError as e:
        raise MotionFileError(f"not a text file ({e.reason})", path=str(p)) from None
    return parse(text, path=str(p), vocabulary=vocabulary, frames=frames)


def read_resampled(path: str | os.PathLike[str], motion_fps: float, file_fps: float, frames: int,
                   vocabulary: str | None) -> list[ActionAnnotation]:
    """An annotation file's actions in a motion's frames (``motion_fps``, a library's 60 fps): the file's
    frames are at its declared rate, else at its BVH file's own rate (``file_fps``).  ``vocabulary`` names
    the built-in vocabulary its tags are checked against (None: not checked); ``frames`` is the motion's
    length, which the actions may not pass."""
    got = read(path, vocabulary=BUILTIN.get(vocabulary) if vocabulary else None)
    rate = got.fps or file_fps
    if abs(rate - motion_fps) < 1e-9:
        acts = list(got.actions)
    else:
        k = motion_fps / rate

        def f(x: int) -> int:
            return int(round(x * k))

        acts = []
        for a in got.actions:
            act = None if a.active is None else (f(a.active[0]), max(f(a.active[1]), f(a.active[0]) + 1))
            acts.append(ActionAnnotation(f(a.start), max(f(a.end), f(a.start) + 1), a.base, a.category,
                                         a.modifiers, a.part, a.targets, a.covers, a.directions, act,
                                         a.speed, a.impact))
    if acts and acts[-1].end > frames + 1:
        raise MotionFileError(f"the annotations reach frame {acts[-1].end} (at {motion_fps:g} fps) but the session "
                              f"has {frames} frames", path=str(path))
    return acts


def parse(text: str, *, path: str = "<string>", vocabulary: dict[str, str] | None = None,
          frames: int | None = None) -> AnnotationFile:
    """Parse annotation text.

    Checks every line (frames are whole numbers, start < end, contiguous with
    the previous action, a known category, known field names and values, active
    frames inside the action) and, when given, that each base tag is in
    ``vocabulary`` (base tag -> category) with that category, that modifiers
    are known tags, and that the last action ends by ``frames``.
    """
    actions: list[ActionAnnotation] = []
    session: str | None = None
    fps: float | None = None
    last_line = 0
    for number, raw in enumerate(text.splitlines(), start=1):
        stripped = raw.strip()
        if stripped.startswith("#"):
            m = _HEADER.match(stripped)
            if m:
                if m.group(1) != str(FORMAT_VERSION):
                    raise MotionFileError(f"annotation format v{m.group(1)} is not supported (this is v1)",
                                          path=path, line=number)
                continue
            m = _SESSION.match(stripped)
            if m and session is None:
                session = m.group("name").strip()
                if m.group("fps"):
                    try:
                        fps = float(m.group("fps"))
                    except ValueError:
                        pass
            continue
        body = raw.split("#", 1)[0].strip()
        if not body:
            continue
        last_line = number
        a = _parse_action(body, path, number, vocabulary)
        if actions and a.start != actions[-1].end:
            prev = actions[-1].end
            what = "overlaps the previous action" if a.start < prev else "leaves a gap after the previous action"
            raise MotionFileError(f"action starts at frame {a.start} but the previous one ends at frame "
                                  f"{prev}: it {what} (actions must be contiguous)", path=path, line=number)
        actions.append(a)
    if frames is not None and actions and actions[-1].end > frames:
        raise MotionFileError(f"the last action ends at frame {actions[-1].end} but the session has "
                              f"only {frames} frames", path=path, line=last_line)
    return AnnotationFile(tuple(actions), session, fps, path)


def _parse_action(body: str, path: str, line: int, vocabulary: dict[str, str] | None) -> ActionAnnotation:
    def fail(message: str, hint: str | None = None) -> MotionFileError:
        return MotionFileError(message, path=path, line=line, hint=hint)

    words = body.split()
    if len(words) < 4:
        raise fail(f"expected 'START END BASE CATEGORY [tags] [key=value]', found {len(words)} word(s)")
    start, end = (_frame(w, what, fail) for w, what in ((words[0], "start"), (words[1], "end")))
    if end <= start:
        raise fail(f"end frame {end} is not after start frame {start}")
    base, category = words[2], words[3]
    for w in (base, category):
        if "=" in w or not _WORD.match(w):
            raise fail(f"'{w}' is not a tag (lowercase letters, digits and _)")
    if category not in CATEGORIES:
        raise fail(f"unknown category '{category}' (expected one of {', '.join(CATEGORIES)})")
    if vocabulary is not None:
        if base not in vocabulary:
            raise fail(f"unknown action '{base}' for this library (known: {', '.join(sorted(vocabulary))})",
                       did_you_mean(base, vocabulary))
        if vocabulary[base] != category:
            raise fail(f"'{base}' is a {vocabulary[base]}, not a {category}")
    else:
        if base not in ANY_VOCABULARY:
            raise fail(f"unknown action '{base}' (known in the built-in vocabularies: "
                       f"{', '.join(sorted(ANY_VOCABULARY))})", did_you_mean(base, ANY_VOCABULARY))
        if category not in ANY_VOCABULARY[base]:
            raise fail(f"'{base}' is a {' or '.join(sorted(ANY_VOCABULARY[base]))}, not a {category}")
    modifiers: list[str] = []
    values: dict[str, str] = {}
    for w in words[4:]:
        if "=" in w:
            key, _, value = w.partition("=")
            if key not in FIELDS:
                raise fail(f"unknown field '{key}' (known: {', '.join(FIELDS)})")
            if key in values:
                raise fail(f"field '{key}' given twice")
            if not value:
                raise fail(f"field '{key}' has no value")
            values[key] = value
        else:
            if values:
                raise fail(f"tag '{w}' after key=value fields (tags come first)")
            if not _WORD.match(w):
                raise fail(f"'{w}' is not a tag (lowercase letters, digits and _)")
            known = vocabulary if vocabulary is not None else ANY_VOCABULARY
            if w not in MODIFIERS and w not in known:
                raise fail(f"unknown tag '{w}' (modifiers: {', '.join(MODIFIERS)})",
                           did_you_mean(w, (*MODIFIERS, *known)))
            if w in modifiers:
                raise fail(f"tag '{w}' given twice")
            modifiers.append(w)
    part = values.get("part")
    if part is not None and part not in STRIKING_PARTS:
        raise fail(f"unknown body part '{part}' (expected one of {', '.join(STRIKING_PARTS)})")
    targets = _names(values.get("targets"), POSITIONS, "target position", fail)
    covers = _names(values.get("covers"), POSITIONS, "position", fail)
    directions = _names(values.get("directions"), DIRECTIONS, "direction", fail)
    active = None
    if "active" in values:
        lo, sep, hi = values["active"].partition("-")
        if not sep:
            raise fail(f"active frames '{values['active']}' should be FIRST-LAST, e.g. active=58-70")
        active = (_frame(lo, "active first", fail), _frame(hi, "active last", fail))
        if not (start <= active[0] < active[1] <= end):
            raise fail(f"active frames {active[0]}-{active[1]} are not inside the action {start}-{end}")
    speed = _number(values.get("speed"), "speed", fail)
    impact = _number(values.get("impact"), "impact", fail)
    return ActionAnnotation(start, end, base, category, tuple(modifiers), part, targets, covers,
                            directions, active, speed, impact)


def _frame(word: str, what: str, fail) -> int:  # type: ignore[no-untyped-def]
    if not word.isdigit():
        raise fail(f"{what} frame '{word}' is not a whole number of frames")
    return int(word)


def _number(word: str | None, what: str, fail) -> float | None:  # type: ignore[no-untyped-def]
    if word is None:
        return None
    try:
        value = float(word)
    except ValueError:
        raise fail(f"{what} '{word}' is not a number") from None
    if not value >= 0 or value == float("inf"):
        raise fail(f"{what} '{word}' is not a non-negative number")
    return value


def _names(value: str | None, allowed: tuple[str, ...], what: str, fail) -> tuple[str, ...]:  # type: ignore[no-untyped-def]
    if value is None:
        return ()
    names = tuple(value.split(","))
    for nm in names:
        if nm not in allowed:
            raise fail(f"unknown {what} '{nm}' (expected one of {', '.join(allowed)})")
    if len(set(names)) != len(names):
        raise fail(f"a {what} is listed twice in '{value}'")
    return names
