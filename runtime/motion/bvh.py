"""BVH files: ``load`` reads them as real files come, ``save`` writes files Blender imports.

Reading accepts any hierarchy and joint names, rotation and position channels
in any order on any joint (6-channel joints below the root, 0-channel joints,
partial rotation channels), End Sites, tabs or spaces, CRLF or CR line ends, a
byte-order mark and trailing blank lines.  Position channels *replace* a
joint's OFFSET, as in Blender and MotionBuilder.  The skeleton is rigid, so a
joint below the root that has position channels gets the mean of its
translations as its offset; ``meta["varying_translations"]`` names the joints
whose translation moved (bone stretching that the skeleton cannot keep).

Real capture's dialects (docs/motion-files.md): a ROOT that never turns and
whose only child has position channels (Bandai Namco's ``joint_Root`` above
``Hips``) is dropped and its placement composed into the child
(``meta["dropped_still_roots"]``); the up axis is measured on the motion (head
over feet) and a Z-up file turned Y-up (``meta["up_axis"]``); lengths beyond
``MAX_LENGTH``, angles beyond ``MAX_ANGLE``, frame times beyond
``MAX_FRAME_TIME`` and takes beyond ``MAX_DURATION`` are located errors.

Units: lengths are scaled to metres by the rule in ``units_factor`` unless
``scale=`` forces a factor; ``meta["scale"]`` and ``meta["units"]`` record the
choice.  A ``Frame Time`` within 0.05 % of a whole frame rate is snapped to it
(CMU's ``.0083333`` is 120 fps), so resampling 120 -> 60 fps is exact.

Every problem with a file is a ``MotionFileError`` naming the file, the line
and what is wrong; nothing else escapes ``load``/``loads``.

Written files are in metres (Blender imports them at scale 1; ``scale=100``
writes centimetres), one 6-channel root (position then rotation in the
skeleton's orders) and 3 rotation channels per joint, End Sites kept, Euler
angles unwrapped along time, ``Frame Time`` with 10 significant digits.
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from runtime.errors import MotionFileError
from runtime.files import atomic_write_text

from . import rotations as R
from .bodyparts import joint_roles
from .skeleton import Motion, Skeleton, fk, resample

__all__ = ["UNIT_FACTORS", "dumps", "load", "loads", "save", "skeleton_from_data", "units_factor"]

UNIT_FACTORS: dict[str, float] = {
    "m": 1.0,
    "cmu": 0.0254 / 0.45,
    "in": 0.0254,
    "cm": 0.01,
    "mm": 0.001,
}
"""Length units a file may use and their factor to metres (``cmu`` is the CMU database's 1/0.45 inch)."""

TYPICAL_HIP_HEIGHT = 0.95
"""Metres: the standing hip height of an adult, the target of the units rule."""

MAX_LENGTH = 1e7
"""No OFFSET or position channel is larger than this in any unit (10 km in millimetres): the file's
numbers are broken (issue 16: offsets of 1e298 imported, then crashed the planner)."""
MAX_ANGLE = 1e5
"""Degrees: no rotation channel is larger (CMU's unwrapped angles reach a few hundred)."""
MAX_FRAME_TIME = 1.0
"""Seconds: a frame time above this is not motion capture (issue 16: 100000 tried to allocate 34 GiB)."""
MAX_DURATION = 3600.0
"""Seconds: a take lasts at most an hour (at 60 fps its arrays stay within a few hundred megabytes)."""
UP_SAMPLES = 200
"""Frames (evenly spread) on which the up axis is measured."""

MAX_DEPTH = 300
"""Joints nested deeper than this are refused (real skeletons stay below 100)."""

REST_POSE_JUMP_DEG = 10.0
"""A first frame is a rest pose when some joint turns more than this from it to the next frame, degrees ..."""
REST_POSE_RATIO = 3.0
"""... and more than this many times the largest step within ``REST_POSE_LOOKAHEAD`` after it."""
REST_POSE_LOOKAHEAD = 1.0
"""Seconds of motion after the jump whose steps it is compared with (at the file's own frame rate:
120 steps in the CMU's 120 fps files)."""

_CHANNEL = re.compile(r"^([xyz])(position|rotation)$", re.IGNORECASE)
_FRAMES = re.compile(r"^frames\s*:\s*(.*)$", re.IGNORECASE)
_FRAME_TIME = re.compile(r"^frame\s*time\s*:\s*(.*)$", re.IGNORECASE)


# --------------------------------------------------------------------------- reading


@dataclass
class _Joint:
    name: str
    parent: int
    line: int
    offset: tuple[float, float, float] | None = None
    channels: list[str] = field(default_factory=list)
    """Normalised channel names: ``"Xposition"``, ``"Zrotation"``..."""


class _Hierarchy:
    """A recursive-descent parser over the tokens of the HIERARCHY section."""

    def __init__(self, tokens: list[tuple[str, int]], path: str, end_line: int) -> None:
        self.tokens = tokens
        self.pos = 0
        self.path = path
        self.end_line = end_line
        self.joints: list[_Joint] = []
        self.end_sites: list[tuple[int, tuple[float, float, float]]] = []

    def fail(self, message: str, line: int | None) -> MotionFileError:
        return MotionFileError(message, path=self.path, line=line)

    def peek(self) -> tuple[str, int] | None:
        return self.tokens[self.pos] if self.pos < len(self.tokens) else None

    def take(self, what: str, context: str) -> tuple[str, int]:
        tok = self.peek()
        if tok is None:
            raise self.fail(f"the hierarchy ends where {what} was expected ({context}); "
                            "the file is truncated or the MOTION section starts too early", self.end_line)
        self.pos += 1
        return tok

    def number(self, context: str) -> float:
        tok, line = self.take("a number", context)
        try:
            value = float(tok)
        except ValueError:
            raise self.fail(f"{_show(tok)} is not a number ({context})", line) from None
        if not np.isfinite(value):
            raise self.fail(f"{_show(tok)} is not a finite number ({context})", line)
        if abs(value) > MAX_LENGTH:
            raise self.fail(f"{_show(tok)} is too large for a length ({context}): no skeleton measures more "
                            f"than {MAX_LENGTH:g} in any unit", line)
        return value

    def parse(self) -> None:
        tok = self.peek()
        if tok is None:
            raise self.fail("no ROOT joint in the HIERARCHY section", self.end_line)
        word, line = tok
        if word.upper() != "ROOT":
            if word.upper() == "JOINT":
                raise self.fail("the hierarchy must start with ROOT, not JOINT", line)
            raise self.fail(f"expected ROOT after HIERARCHY, found {_show(word)}", line)
        self.pos += 1
        self.joint(-1, line)
        tok = self.peek()
        if tok is not None:
            word, line = tok
            if word.upper() == "ROOT":
                raise self.fail("a second ROOT: files with more than one skeleton are not supported", line)
            if word == "}":
                raise self.fail("unbalanced '}': every joint is already closed here", line)
            raise self.fail(f"unexpected {_show(word)} after the skeleton's last '}}'; expected MOTION", line)

    def joint(self, parent: int, line: int, depth: int = 0) -> None:
        if depth > MAX_DEPTH:
            raise self.fail(f"the hierarchy nests more than {MAX_DEPTH} joints deep; this is not a skeleton", line)
        parts: list[str] = []
        while (tok := self.peek()) is not None and tok[1] == line and tok[0] != "{":
            parts.append(tok[0])
            self.pos += 1
        kind = "ROOT" if parent < 0 else "JOINT"
        if not parts:
            raise self.fail(f"{kind} without a name", line)
        name = " ".join(parts)
        me = len(self.joints)
        joint = _Joint(name, parent, line)
        self.joints.append(joint)
        ctx = f"joint {name!r}"
        word, at = self.take("'{'", ctx)
        if word != "{":
            raise self.fail(f"expected '{{' to open {ctx}, found {_show(word)}", at)
        while True:
            tok = self.peek()
            if tok is None:
                raise self.fail(f"{ctx} (line {line}) is never closed: a '}}' is missing before "
                                "MOTION or the end of the file", self.end_line)
            word, at = tok
            key = word.upper()
            self.pos += 1
            if word == "}":
                if joint.offset is None:
                    raise self.fail(f"{ctx} has no OFFSET", line)
                return
            if key == "OFFSET":
                if joint.offset is not None:
                    raise self.fail(f"{ctx} has a second OFFSET", at)
                joint.offset = (self.number(f"OFFSET of {ctx}"), self.number(f"OFFSET of {ctx}"),
                                self.number(f"OFFSET of {ctx}"))
            elif key == "CHANNELS":
                self.channels(joint, at)
            elif key == "JOINT":
                self.joint(me, at, depth + 1)
            elif key == "END":
                self.end_site(me, at)
            elif key == "ROOT":
                raise self.fail(f"ROOT inside {ctx}: only the first joint is a ROOT; a '}}' may be missing", at)
            elif key == "MOTION":
                raise self.fail(f"MOTION inside {ctx}: a '}}' is missing", at)
            else:
                raise self.fail(f"unexpected {_show(word)} in {ctx}; expected OFFSET, CHANNELS, "
                                "JOINT, End Site or '}'", at)

    def channels(self, joint: _Joint, line: int) -> None:
        ctx = f"CHANNELS of joint {joint.name!r}"
        if joint.channels:
            raise self.fail(f"joint {joint.name!r} has a second CHANNELS line", line)
        tok, at = self.take("the channel count", ctx)
        if not (tok.isascii() and tok.isdigit()):
            raise self.fail(f"the channel count {_show(tok)} is not a whole number ({ctx})", at)
        count = int(tok)
        names: list[str] = []
        for _ in range(count):
            nxt = self.peek()
            if nxt is None or not _CHANNEL.match(nxt[0]):
                found = "nothing" if nxt is None else _show(nxt[0])
                raise self.fail(f"CHANNELS says {count} but lists {len(names)} channel names "
                                f"(then {found}); channels are Xposition ... Zrotation", line)
            self.pos += 1
            m = _CHANNEL.match(nxt[0])
            assert m is not None
            name = m.group(1).upper() + m.group(2).lower()
            if name in names:
                raise self.fail(f"channel {name} appears twice ({ctx})", nxt[1])
            names.append(name)
        joint.channels = names
        nxt = self.peek()
        if nxt is not None and nxt[1] == line and _CHANNEL.match(nxt[0]):
            raise self.fail(f"CHANNELS says {count} but lists more channel names", line)

    def end_site(self, parent: int, line: int) -> None:
        tok = self.peek()
        if tok is None or tok[0].upper() != "SITE":
            raise self.fail("expected 'End Site'", line)
        self.pos += 1
        while (tok := self.peek()) is not None and tok[1] == line and tok[0] != "{":
            self.pos += 1  # some exporters name their End Sites; the name is not kept
        ctx = f"End Site of joint {self.joints[parent].name!r}"
        word, at = self.take("'{'", ctx)
        if word != "{":
            raise self.fail(f"expected '{{' to open the {ctx}, found {_show(word)}", at)
        offset: tuple[float, float, float] | None = None
        while True:
            word, at = self.take("'}'", ctx)
            if word == "}":
                break
            if word.upper() == "OFFSET" and offset is None:
                offset = (self.number(f"OFFSET of the {ctx}"), self.number(f"OFFSET of the {ctx}"),
                          self.number(f"OFFSET of the {ctx}"))
            else:
                raise self.fail(f"unexpected {_show(word)} in the {ctx}; expected OFFSET or '}}'", at)
        if offset is None:
            raise self.fail(f"the {ctx} has no OFFSET", line)
        self.end_sites.append((parent, offset))


def _show(token: str) -> str:
    """A token as the user should see it in a message: quoted, short, printable."""
    text = "".join(c if c.isprintable() else "?" for c in token)
    if len(text) > 30:
        text = text[:27] + "..."
    return f"'{text}'"


def _count(n: int, noun: str) -> str:
    return f"{n} {noun}" if n == 1 else f"{n} {noun}s"


def _decode(data: bytes, path: str) -> str:
    if not data.strip():
        raise MotionFileError("the file is empty", path=path)
    if b"\x00" in data:
        raise MotionFileError("this is binary data, not a BVH text file", path=path, line=None)
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError:
        return data.decode("latin-1")  # old exporters wrote joint names in Latin-1


def load(path: str | os.PathLike[str], *, scale: float | None = None, fps: float | None = None) -> Motion:
    """Read a BVH file into a ``Motion`` in metres (see ``units_factor``), resampled to ``fps`` if given."""
    where = str(path)
    try:
        data = Path(path).read_bytes()
    except OSError as exc:
        raise MotionFileError(f"cannot read the file: {exc.strerror or exc}", path=where) from None
    return loads(_decode(data, where), name=where, scale=scale, fps=fps)


def loads(text: str, *, name: str, scale: float | None = None, fps: float | None = None) -> Motion:
    """Read BVH text; ``name`` is the file name used in errors (its stem names the motion)."""
    path = name
    if "\x00" in text:
        raise MotionFileError("this is binary data, not a BVH text file", path=path)
    text = text.removeprefix("\ufeff")
    lines = text.replace("\r\n", "\n").replace("\r", "\n").split("\n")
    if not any(s.strip() for s in lines):
        raise MotionFileError("the file is empty", path=path)
    if scale is not None and not (np.isfinite(scale) and scale > 0):
        raise ValueError(f"scale must be a positive number, not {scale!r}")
    if fps is not None and not (np.isfinite(fps) and fps > 0):
        raise ValueError(f"fps must be a positive number, not {fps!r}")

    # HIERARCHY: tokens up to the MOTION line
    first = next(i for i, s in enumerate(lines) if s.strip())
    head = lines[first].split()[0]
    if head.upper() != "HIERARCHY":
        raise MotionFileError(f"a BVH file starts with HIERARCHY, this one with {_show(head)}",
                              path=path, line=first + 1)
    tokens: list[tuple[str, int]] = []
    motion_at: int | None = None
    for i in range(first, len(lines)):
        s = lines[i].split(None, 1)[1:] if i == first else [lines[i]]
        words = " ".join(s).replace("{", " { ").replace("}", " } ").split()
        if words and words[0].upper() == "MOTION":
            motion_at = i
            break
        tokens.extend((w, i + 1) for w in words)
    last_line = len(lines) if motion_at is None else motion_at + 1
    while last_line > 1 and not lines[last_line - 1].strip():
        last_line -= 1
    hier = _Hierarchy(tokens, path, last_line)
    hier.parse()
    if motion_at is None:
        raise MotionFileError("no MOTION section: the file ends after the hierarchy (truncated?)",
                              path=path, line=last_line)
    if lines[motion_at].split() != [lines[motion_at].split()[0]]:
        raise MotionFileError("the MOTION line should hold only the word MOTION", path=path, line=motion_at + 1)

    # MOTION: Frames, Frame Time, then one line of numbers per frame
    body = [(i + 1, lines[i]) for i in range(motion_at + 1, len(lines)) if lines[i].strip()]
    if not body or not (m := _FRAMES.match(body[0][1].strip())):
        at = body[0][0] if body else motion_at + 1
        raise MotionFileError("expected 'Frames: <count>' after MOTION", path=path, line=at)
    frames_line, count_text = body[0][0], m.group(1).strip()
    if not (count_text.isascii() and count_text.isdigit()):
        raise MotionFileError(f"the frame count {_show(count_text)} is not a whole number", path=path, line=frames_line)
    frame_count = int(count_text)
    if len(body) < 2 or not (m := _FRAME_TIME.match(body[1][1].strip())):
        at = body[1][0] if len(body) > 1 else frames_line
        raise MotionFileError("expected 'Frame Time: <seconds>' after the Frames line", path=path, line=at)
    time_line, time_text = body[1][0], m.group(1).strip()
    try:
        frame_time = float(time_text)
    except ValueError:
        raise MotionFileError(f"the frame time {_show(time_text)} is not a number", path=path, line=time_line) from None
    if not (np.isfinite(frame_time) and frame_time > 0):
        raise MotionFileError(f"the frame time must be a positive number of seconds, not {_show(time_text)}",
                              path=path, line=time_line)
    if frame_time > MAX_FRAME_TIME:
        raise MotionFileError(f"a frame time of {_show(time_text)} seconds is too long for motion capture "
                              f"(at most {MAX_FRAME_TIME:g} s a frame)", path=path, line=time_line)
    # Compared as count > limit / time: a count of hundreds of digits is an int too large for a float.
    if frame_count > MAX_DURATION / frame_time:
        hours = (f"{frame_time * frame_count / 3600:.1f} hours" if frame_count < 1e300
                 else "far longer than an hour")
        raise MotionFileError(f"{_count(frame_count, 'frame') if len(count_text) <= 30 else _show(count_text) + ' frames'} "
                              f"of {_show(time_text)} seconds last {hours}; a take may last at most "
                              f"{MAX_DURATION / 3600:g} hour(s)", path=path, line=time_line)
    if frame_time < 1e-5:
        raise MotionFileError(f"a frame time of {_show(time_text)} seconds is too short for motion capture "
                              "(over 100,000 frames a second)", path=path, line=time_line)
    data = body[2:]
    joints = hier.joints
    n_channels = sum(len(j.channels) for j in joints)
    rotation_columns = np.array([c.endswith("rotation") for j in joints for c in j.channels], dtype=bool)
    table = _frame_table(data, n_channels, path)
    _check_frame_values(table, rotation_columns, data, path)
    if len(data) != frame_count:
        what = "only " if len(data) < frame_count else ""
        tail = " (the file is truncated?)" if len(data) < frame_count else ""
        raise MotionFileError(f"Frames: says {_count(frame_count, 'frame')} but the file has {what}"
                              f"{_count(len(data), 'frame line')}{tail}", path=path, line=frames_line)

    file_fps = 1.0 / frame_time
    whole = round(file_fps)
    if whole > 0 and abs(file_fps - whole) <= 5e-4 * file_fps:
        file_fps = float(whole)
    motion = _build(joints, hier.end_sites, table, file_fps, Path(path).stem, scale)
    motion.meta.update(source=path, frame_time=frame_time, file_fps=file_fps)
    if fps is not None and abs(fps - file_fps) > 1e-9:
        motion = resample(motion, float(fps))
        motion.meta["resampled_from"] = file_fps
    return motion


def _frame_table(data: list[tuple[int, str]], n_channels: int, path: str) -> np.ndarray:
    """(frames, channels) float array of the frame lines, or the first problem with them."""
    if not data:
        return np.zeros((0, n_channels))
    try:  # numpy's C reader checks the column count of every line
        table = np.loadtxt([s for _, s in data], dtype=float, comments=None, ndmin=2)
        if table.shape == (len(data), n_channels) and np.isfinite(table).all():
            return table
    except ValueError:
        pass
    # something is wrong (or numpy is stricter than Python): find it line by line
    rows = []
    for line, text in data:
        row = text.split()
        if len(row) != n_channels:
            raise MotionFileError(f"this frame line has {len(row)} values but the hierarchy has "
                                  f"{n_channels} channels", path=path, line=line)
        values = []
        for c, tok in enumerate(row):
            try:
                v = float(tok)
            except ValueError:
                raise MotionFileError(f"{_show(tok)} is not a number (value {c + 1} of this frame)",
                                      path=path, line=line) from None
            if not np.isfinite(v):
                raise MotionFileError(f"{_show(tok)} is not a finite number (value {c + 1} of this frame)",
                                      path=path, line=line)
            values.append(v)
        rows.append(values)
    return np.array(rows, dtype=float).reshape(len(rows), n_channels)


def _check_frame_values(table: np.ndarray, rotation: np.ndarray, data: list[tuple[int, str]], path: str) -> None:
    """Refuse frame values no capture has: positions beyond ``MAX_LENGTH``, angles beyond ``MAX_ANGLE``."""
    if not table.size:
        return
    limit = np.where(rotation, MAX_ANGLE, MAX_LENGTH)
    bad = np.abs(table) > limit
    if bad.any():
        row, c = (int(x[0]) for x in np.nonzero(bad))
        what = "an angle" if rotation[c] else "a position"
        raise MotionFileError(f"{table[row, c]:.3g} is too large for {what} (value {c + 1} of this frame; at most "
                              f"{limit[c]:g})", path=path, line=data[row][0])


def _build(joints: list[_Joint], end_sites: list[tuple[int, tuple[float, float, float]]],
           table: np.ndarray, fps: float, name: str, scale: float | None) -> Motion:
    """The Motion of parsed joints and frame values (file units converted to metres, +Y up)."""
    n, frames = len(joints), table.shape[0]
    names = _unique_names([j.name for j in joints])
    renamed = {new: j.name for new, j in zip(names, joints) if new != j.name}
    offsets = np.array([j.offset for j in joints], dtype=float)
    col = 0
    eulers = np.zeros((frames, n, 3))
    orders: list[str] = []
    translations: dict[int, np.ndarray] = {}
    position_orders: list[str] = []
    for k, j in enumerate(joints):
        rot = [c[0] for c in j.channels if c.endswith("rotation")]
        pos = [c[0] for c in j.channels if c.endswith("position")]
        order = "".join(rot) + "".join(a for a in "XYZ" if a not in rot)
        orders.append(order)
        position_orders.append("".join(pos) + "".join(a for a in "XYZ" if a not in pos))
        if pos:
            t = np.broadcast_to(offsets[k], (frames, 3)).copy()
        for c in j.channels:
            axis, kind = c[0], c[1:]
            if kind == "rotation":
                eulers[:, k, order.index(axis)] = table[:, col]
            else:
                t[:, "XYZ".index(axis)] = table[:, col]
            col += 1
        if pos:
            translations[k] = t
    quats = np.empty((frames, n, 4))
    for order in set(orders):
        idx = [k for k, o in enumerate(orders) if o == order]
        quats[:, idx] = R.from_euler(eulers[:, idx], order)
    parents = [j.parent for j in joints]
    ends = list(end_sites)
    position_order = position_orders[0] if 0 in translations else "XYZ"

    # a ROOT that never turns and whose only child has position channels (Bandai Namco's joint_Root above
    # Hips: still in most takes, the floor travel in others, the child carrying the height or all of the
    # motion): the child becomes the root, the dropped root's placement composed into it (exact: the
    # child's world transform is kept)
    dropped: list[str] = []
    while len(names) > 1:
        kids = [k for k, p in enumerate(parents) if p == 0]
        if (len(kids) != 1 or kids[0] not in translations or any(j == 0 for j, _ in ends)
                or not _never_turns(quats[:, 0])):
            break
        c = kids[0]  # == 1: joints are in file order, a parent first
        t0 = translations.get(0, np.broadcast_to(offsets[0], (frames, 3)))
        world = t0 + R.rotate(quats[:, 0], translations[c])
        qc = R.qmul(quats[:, 0], quats[:, c])
        dropped.append(names[0])
        names, orders, position_orders = names[1:], orders[1:], position_orders[1:]
        parents = [-1 if p == 0 else p - 1 for p in parents[1:]]
        offsets = offsets[1:].copy()
        ends = [(j - 1, off) for j, off in ends if j != 0]
        translations = {k - 1: v for k, v in translations.items() if k != 0}
        translations[c - 1] = world
        quats = np.ascontiguousarray(quats[:, 1:])
        quats[:, c - 1] = qc
        position_order = position_orders[c - 1]
    n = len(names)

    sk_file = Skeleton(tuple(names), tuple(parents), offsets, tuple(orders),
                       tuple((j, off) for j, off in ends), position_order)
    if scale is None:
        factor, units = units_factor(sk_file)
        rule = "rest hip height"
    else:
        factor, units, rule = float(scale), "given", "scale="
    root = translations.get(0, np.broadcast_to(offsets[0], (frames, 3))) * factor
    meta: dict = {"scale": factor, "units": units, "scale_rule": rule}
    if dropped:
        meta["dropped_still_roots"] = dropped
    varying = {}
    for k, t in translations.items():
        if k == 0:
            continue
        mean = t.mean(axis=0) if frames else offsets[k]
        offsets[k] = mean
        spread = float(np.abs(t - mean).max() * factor) if frames else 0.0
        if spread > 1e-4:
            varying[names[k]] = round(spread, 6)
    if varying:
        meta["varying_translations"] = varying
    if renamed:
        meta["renamed_joints"] = renamed
    sk = Skeleton(tuple(names), tuple(parents), offsets * factor, tuple(orders),
                  tuple((j, tuple(float(v) * factor for v in off)) for j, off in ends),  # type: ignore[misc]
                  position_order)
    up = _up_axis(sk, root, quats)
    if up != "+Y":
        turn = _TO_Y_UP[up]
        root = R.rotate(np.broadcast_to(turn, (frames, 4)), root)
        quats[:, 0] = R.qmul(np.broadcast_to(turn, (frames, 4)), quats[:, 0])
    meta["up_axis"] = up
    meta["rest_pose_first_frame"] = _starts_with_rest_pose(quats, fps)
    return Motion(sk, fps, np.ascontiguousarray(root, dtype=float), quats, name, meta)


def _never_turns(q: np.ndarray) -> bool:
    """Whether a joint's rotation is the same in every frame."""
    return len(q) > 0 and bool(np.abs(np.abs(np.sum(q * q[:1], axis=-1)) - 1.0).max() <= 1e-9)


_TO_Y_UP: dict[str, np.ndarray] = {
    "+Z": R.about_axis(0, np.array(-np.pi / 2)),
    "-Z": R.about_axis(0, np.array(np.pi / 2)),
    "-Y": R.about_axis(0, np.array(np.pi)),
}
"""The world turn that brings each other up axis onto +Y (about X, keeping X)."""


def _up_axis(sk: Skeleton, root: np.ndarray, quats: np.ndarray) -> str:
    """Which world axis is up in the file: ``+Y`` unless the head stands above the feet along Z (or -Y).

    Measured on the motion, not on the rest pose (whose bones may lie along any axis): the median over
    up to ``UP_SAMPLES`` frames of the head (or neck) minus the mean of the feet.  Y-up unless another
    axis carries more than twice the Y component.  Without head and feet joint names: +Y.
    """
    roles = joint_roles(sk)
    head = [j for j, (_s, r) in roles.items() if r in ("head", "neck")]
    feet = [j for j, (_s, r) in roles.items() if r in ("ankle", "toe")]
    if not head or not feet or len(root) == 0:
        return "+Y"
    pick = np.unique(np.linspace(0, len(root) - 1, min(len(root), UP_SAMPLES)).round().astype(int))
    pos, _ = fk(sk, root[pick], quats[pick])
    v = np.median(pos[:, head].mean(axis=1) - pos[:, feet].mean(axis=1), axis=0)
    y, z = float(v[1]), float(v[2])
    if abs(z) > 2.0 * abs(y):
        return "+Z" if z > 0 else "-Z"
    if y < 0 and abs(y) > 2.0 * abs(z):
        return "-Y"
    return "+Y"


def _unique_names(names: list[str]) -> list[str]:
    seen: dict[str, int] = {}
    out = []
    for s in names:
        if s in seen:
            seen[s] += 1
            new = f"{s}_{seen[s]}"
            while new in seen:
                seen[s] += 1
                new = f"{s}_{seen[s]}"
            seen[new] = 1
            out.append(new)
        else:
            seen[s] = 1
            out.append(s)
    return out


def _starts_with_rest_pose(quats: np.ndarray, fps: float) -> bool:
    """Whether frame 0 jumps to frame 1 far more than the motion moves afterwards.

    CMU's conversions (and some other exporters) put a rest pose as the first
    frame; the analyzer may want to drop it.  The jump is the largest joint
    rotation between two frames; "far more" is above ``REST_POSE_JUMP_DEG``
    and above ``REST_POSE_RATIO`` times the largest step of the next
    ``REST_POSE_LOOKAHEAD`` seconds (``fps``: the file's frame rate).
    """
    if len(quats) < 3:
        return False
    dots = np.abs(np.sum(quats[:-1] * quats[1:], axis=-1)).clip(0.0, 1.0)
    steps = np.degrees(2 * np.arccos(dots)).max(axis=1)
    later = steps[1:1 + max(1, round(REST_POSE_LOOKAHEAD * fps))].max()
    return bool(steps[0] > REST_POSE_JUMP_DEG and steps[0] > REST_POSE_RATIO * later)


def units_factor(skeleton: Skeleton) -> tuple[float, str]:
    """The factor from a rest skeleton's file units to metres, and the units' name.

    The rule: measure the rest skeleton's standing hip height ``h`` in file
    units, the larger of (a) how far the lowest joint or End Site lies below
    the root and (b) half the rest skeleton's largest extent (which covers
    Z-up files and skeletons whose root sits on the floor).  Pick, among the
    units in ``UNIT_FACTORS`` (m, CMU 1/0.45 in, in, cm, mm), the one that puts
    ``h`` nearest (in ratio) to an adult's 0.95 m.  So the CMU's hips at about
    17 units are CMU units, 35-40 inches, 90-100 centimetres, 0.8-1.1 metres.
    A skeleton with no extent (all offsets zero) is taken as metres.
    """
    with np.errstate(all="ignore"):  # absurd offsets must not warn; they end up as metres
        pts = _rest_points(skeleton)
        below = -float(pts[:, 1].min())
        extent = float((pts.max(axis=0) - pts.min(axis=0)).max())
    h = max(below, 0.5 * extent)
    if not (np.isfinite(h) and h > 0):
        return 1.0, "m"
    best = min(UNIT_FACTORS, key=lambda u: abs(np.log(h * UNIT_FACTORS[u] / TYPICAL_HIP_HEIGHT)))
    return UNIT_FACTORS[best], best


def _rest_points(skeleton: Skeleton) -> np.ndarray:
    """(joints + end sites, 3) rest positions relative to the root."""
    pos, _ = fk(skeleton, np.zeros((1, 3)), R.identity((1, skeleton.joint_count)))
    pts = [pos[0]]
    if skeleton.end_sites:
        pts.append(np.array([pos[0, j] + np.asarray(off) for j, off in skeleton.end_sites]))
    return np.concatenate(pts, axis=0)


# --------------------------------------------------------------------------- writing


def dumps(motion: Motion, *, decimals: int = 5, scale: float = 1.0) -> str:
    """The BVH text of a motion; lengths are multiplied by ``scale`` (1: metres, 100: centimetres)."""
    sk = motion.skeleton
    for s in sk.names:
        if not s.strip() or any(c in s for c in "{}\r\n"):
            raise ValueError(f"joint name {s!r} cannot be written to BVH")
    for order in sk.rotation_orders + (sk.root_position_order,):
        if sorted(order) != ["X", "Y", "Z"]:
            raise ValueError(f"channel order {order!r} is not a permutation of XYZ")
    lines: list[str] = ["HIERARCHY"]
    ends: dict[int, list[tuple[float, float, float]]] = {}
    for j, off in sk.end_sites:
        ends.setdefault(j, []).append(off)
    fmt = f"{{:.{decimals}f}}"
    children: dict[int, list[int]] = {}
    for i, p in enumerate(sk.parents):
        children.setdefault(p, []).append(i)

    def num(v: float) -> str:
        s = fmt.format(v * scale)
        return s[1:] if s.startswith("-") and float(s) == 0 else s

    def write(j: int, depth: int) -> None:
        pad = "\t" * depth
        kind = "ROOT" if sk.parents[j] < 0 else "JOINT"
        lines.append(f"{pad}{kind} {sk.names[j]}")
        lines.append(f"{pad}{{")
        off = sk.offsets[j]
        lines.append(f"{pad}\tOFFSET {num(off[0])} {num(off[1])} {num(off[2])}")
        rot = " ".join(f"{c}rotation" for c in sk.rotation_orders[j])
        if kind == "ROOT":
            pos = " ".join(f"{c}position" for c in sk.root_position_order)
            lines.append(f"{pad}\tCHANNELS 6 {pos} {rot}")
        else:
            lines.append(f"{pad}\tCHANNELS 3 {rot}")
        for c in children.get(j, []):
            write(c, depth + 1)
        for e in ends.get(j, []):
            lines.append(f"{pad}\tEnd Site")
            lines.append(f"{pad}\t{{")
            lines.append(f"{pad}\t\tOFFSET {num(e[0])} {num(e[1])} {num(e[2])}")
            lines.append(f"{pad}\t}}")
        lines.append(f"{pad}}}")

    write(0, 0)
    lines.append("MOTION")
    lines.append(f"Frames: {motion.frame_count}")
    lines.append(f"Frame Time: {1.0 / motion.fps:.10g}")
    axis = {"X": 0, "Y": 1, "Z": 2}
    pos_cols = motion.root_positions[:, [axis[c] for c in sk.root_position_order]] * scale
    eulers = [_continuous_euler(R.to_euler(motion.rotations[:, j], sk.rotation_orders[j]))
              for j in range(sk.joint_count)]
    width = 3 + 3 * sk.joint_count
    table = np.concatenate([pos_cols] + eulers, axis=1) if motion.frame_count else np.zeros((0, width))
    table = np.round(table, decimals)
    table[table == 0] = 0.0  # no "-0.00000"
    row_fmt = " ".join([f"%.{decimals}f"] * width)
    lines.extend(row_fmt % tuple(row) for row in table.tolist())
    return "\n".join(lines) + "\n"


def _continuous_euler(e: np.ndarray) -> np.ndarray:
    """(frames, 3) Euler angles (degrees) of the same rotations, continuous in time.

    Every rotation has two Euler triples, ``(a, b, c)`` and ``(a + 180, 180 - b,
    c + 180)``, each up to whole turns.  Which of the two lies nearer the
    previous frame's triple does not depend on the previous frame's choice
    (the map between them preserves differences), so the choice is a running
    parity of switches, found for all frames at once; ``np.unwrap`` then
    removes the whole turns.  Tools that interpolate the angles between frames
    (Blender's F-curves) then never spin the long way round.
    """
    if len(e) < 2:
        return e
    alt = np.stack([e[:, 0] + 180.0, 180.0 - e[:, 1], e[:, 2] + 180.0], axis=-1)

    def dist(x: np.ndarray, y: np.ndarray) -> np.ndarray:
        d = (x - y + 180.0) % 360.0 - 180.0
        return np.sum(d * d, axis=-1)

    switch = dist(alt[1:], e[:-1]) < dist(e[1:], e[:-1])
    use_alt = np.r_[False, np.cumsum(switch) % 2 == 1]
    chosen = np.where(use_alt[:, None], alt, e)
    return np.unwrap(chosen, period=360.0, axis=0)


def save(path: str | os.PathLike[str], motion: Motion, *, decimals: int = 5, scale: float = 1.0) -> None:
    """Write ``motion`` to ``path`` atomically (temporary file, then rename)."""
    atomic_write_text(path, dumps(motion, decimals=decimals, scale=scale))


def skeleton_from_data(names, parents, offsets, rotation_orders, end_sites=()) -> Skeleton:  # type: ignore[no-untyped-def]
    """A ``Skeleton`` from the plain data a timeline stores."""
    return Skeleton(tuple(names), tuple(parents), np.asarray(offsets, float), tuple(rotation_orders),
                    tuple((int(j), tuple(float(v) for v in off)) for j, off in end_sites))
