"""Every number the compiler puts into a story that the story does not write itself.

The paper's values (``NOTES.md``, Tables III and IV) and the project's own
choices live here and nowhere else.  Each constant says where it comes from:

* *paper*: read from the paper as ``NOTES.md`` restates it;
* *reconstructed*: the paper's text lost a digit, a sign or an exponent, and
  ``NOTES.md`` chose a reading;
* *ours*: the paper says nothing; the project chose a value (see
  ``docs/language.md``).
"""

from __future__ import annotations

from .compiled import CompetitiveTerms, CooperativeTerms

# --------------------------------------------------------------------------
# Built-in styles (paper, Tables III and IV)

W_REPEAT = 5.0
"""Recent-action penalty of every built-in style.  *Reconstructed*: the paper uses such a
penalty but gives no value."""


def _comp(w_q: float, w_r: float, q_d: float, r_d: float, w_b_short: float, w_b_long: float,
          w_d: float, w_s: float, *, w_catch: float = 0.0, w_caught: float = 0.0) -> CompetitiveTerms:
    return CompetitiveTerms(
        w_q=float(w_q), q_d=float(q_d), w_r=float(w_r), r_d=float(r_d), w_b_short=float(w_b_short),
        w_b_long=float(w_b_long), w_d=float(w_d), w_s=float(w_s), w_catch=float(w_catch),
        w_caught=float(w_caught), w_repeat=W_REPEAT,
    )


def _coop(w_q: float, w_p: float, w_a: float) -> CooperativeTerms:
    return CooperativeTerms(w_q=float(w_q), w_p=float(w_p), w_a=float(w_a))


BOXING_COOPERATIVE = _coop(0, 100, 100000)
"""Table IV, boxer on a path: w_q 0, w_p 10^2, w_a 10^5.  *Reconstructed* exponents (the extraction
lost both).  w_p = 10^2 is measured, not guessed: with our units (metres, V in m/s over V0 = 100)
w_p = 10 let the fight drown the path (knockout.story reached its second check point 10 s late and
never its last), 10^2 keeps both boxers on schedule while they still exchange blows."""
SWORD_COOPERATIVE = _coop(0, 1000, 1000)
"""Table IV, sword fighter on a path: w_q 0, w_p 10^3, w_a 10^3.  *Reconstructed* exponents.  Sword
fighters score more per blow and barely avoid damage (w_d = 1), so the path needs 10^3 to hold:
measured on alley.story (10^2: the first check point 16 s late; 10^3: every one on time)."""
CHASE_COOPERATIVE = _coop(0, 100, 0)
"""Table IV, chaser and runaway on a path: w_q 0, w_p 10^2 (*reconstructed* exponent), w_a 0."""

BUILTIN_STYLES: dict[str, tuple[CompetitiveTerms, CooperativeTerms]] = {
    # name: (w_q, w_r, q_d, r_d, w_b short, w_b long, w_d, w_s)
    "infighter": (_comp(10, 10, 0, 0.5, 1000, 10, 1, 10), BOXING_COOPERATIVE),
    "outboxer": (_comp(10, 10, 0, 2.0, 10, 1000, 1000, 10), BOXING_COOPERATIVE),  # reconstructed w_b, w_d
    "boxer": (_comp(10, 10, 0, 0.8, 1000, 1000, 1000, 10), BOXING_COOPERATIVE),
    "swordsman": (_comp(10, 10, 0, 1.5, 1000, 1000, 1, 10), SWORD_COOPERATIVE),
    "chaser": (_comp(10, 10, 0, 0.1, 0, 0, 0, 0, w_catch=100000), CHASE_COOPERATIVE),
    "runaway": (_comp(10, 10, 0, 3.0, 0, 0, 0, 0, w_caught=10), CHASE_COOPERATIVE),
}
"""The styles every story knows (paper, Table III competitive, Table IV cooperative)."""

BASE_STYLE: tuple[CompetitiveTerms, CooperativeTerms] = (
    _comp(10, 10, 0, 1.0, 0, 0, 0, 0),
    _coop(0, 100, 1000),
)
"""Where a STYLE without ``like`` starts.  *Ours*: the facing and distance weights every
paper style shares (10, 10), a neutral 1 m distance, no scoring, w_p 10^2 and the sword fighter's w_a."""

LIBRARY_DEFAULT_STYLES: dict[str, str] = {"boxing": "boxer", "sword": "swordsman"}
"""The style of a character whose CAST line names none.  *Ours*."""

# --------------------------------------------------------------------------
# Title page defaults (ours)

DEFAULT_SEED = 0
DEFAULT_LENGTH = 30.0
"""Seconds, when the title page has no ``Length``."""
DEFAULT_FRAME_RATE = 30.0
MAX_FRAME_RATE = 240.0
DEFAULT_LIBRARY = "boxing"
"""The cast's motion library when the title page has no ``Motions``."""
DEFAULT_TITLE = "Untitled"

# --------------------------------------------------------------------------
# Characters (ours)

DEFAULT_INTELLIGENCE = 3
"""Game-tree depth when the CAST line gives none (the paper's sweet spot is up to 4)."""
MIN_INTELLIGENCE = 1
MAX_INTELLIGENCE = 6

RESERVED_NAMES = frozenset({"CAMERA", "CUT", "AT", "FROM", "WHEN", "EACH", "THE", "AND"})
"""Capitalised words the beats read as keywords; no character, prop or crowd may be called so."""

# --------------------------------------------------------------------------
# Directions (ours)

CHECKPOINT_RADIUS = 1.0
"""Metres: how near a floor point an ``At (x, y), ...`` or ``knocks down ... at (x, y)``
requirement applies, and how near counts as arriving at a check point."""
AT_TIME_WINDOW = 3.0
"""Seconds: ``At 0:30, X falls.`` asks for the fall between 0:30 and 0:33."""
BLOW_TOLERANCE = 0.25
"""Seconds either side: ``HERO hits BRUTE at 0:05.`` / ``GUARD catches THIEF at 0:05.`` asks for the
blow (the ``hit`` / ``catch`` event) between 0:04.75 and 0:05.25 (issue 11: "within 0.25 s of the
time"; a blow is an instant, where a fall is a 1.7 s action that may start within a window)."""
BODY_RADIUS = 0.3
"""Metres: a prop as a place (``goes to the FOUNTAIN``) is this far outside its box, on the side
nearest the character: about half a performer's shoulder width (0.25 m in the built-in skeletons)
plus a margin, so the body does not touch the box when standing on the point (ours)."""

MAX_OPPONENT_PAIRS = 2000
"""A beat that pairs more characters than this against each other is refused (``SPIRAL fight.``)."""

# --------------------------------------------------------------------------
# Props (ours)

DEFAULT_PROP_HEIGHT = 1.5
"""Metres, when a PROP's box gives only length and width."""
DEFAULT_PROP_COLOUR = (0.55, 0.55, 0.6)
"""Linear RGB of a prop without a colour (``compiled.Prop``'s default)."""

# --------------------------------------------------------------------------
# Crowds (ours)

CROWD_SPIRAL_PITCH = 3.0
"""Metres between the turns of a crowd's spiral."""
CROWD_PATH_STEP = 1.5
"""Metres between the check points made by ``moves along the spiral/circle``."""
CROWD_MIN_GAP = 0.8
"""Metres: closer than this, two fighters of different pairs get a warning."""
MAX_CROWD_PAIRS = 500

# --------------------------------------------------------------------------
# Colours (ours)

PALETTE: dict[str, str] = {
    "blue": "#2f6fde",
    "red": "#d8342c",
    "green": "#2e9e44",
    "yellow": "#e8c21a",
    "orange": "#ee7d1f",
    "purple": "#8346c2",
    "cyan": "#22b8cf",
    "magenta": "#d0329f",
    "pink": "#f28cb8",
    "brown": "#8b5a2b",
    "white": "#f2f2f2",
    "black": "#1c1c1c",
    "grey": "#8a8a8a",
}
"""Named colours (sRGB), in the order characters without a colour receive them."""

COLOUR_ALIASES = {"gray": "grey", "violet": "purple"}


def srgb_to_linear(hex_colour: str) -> tuple[float, float, float]:
    """``#rrggbb`` (sRGB) -> linear RGB in 0..1, as ``compiled.Character.colour`` holds it."""
    h = hex_colour.lstrip("#")
    out = []
    for i in (0, 2, 4):
        c = int(h[i:i + 2], 16) / 255.0
        out.append(c / 12.92 if c <= 0.04045 else ((c + 0.055) / 1.055) ** 2.4)
    return (out[0], out[1], out[2])
