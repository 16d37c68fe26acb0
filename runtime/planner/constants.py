"""The planner's constants: those the paper gives, and those we had to choose (marked).

Every number the planner uses that is not in a story or a motion library
lives here, so that a reader can see at once what was read from the paper and
what was reconstructed.
"""

from __future__ import annotations

# pruning rule 3's ranges and the reactions never chosen: the paper's rules, defined once in the motion layer
from runtime.motion.vocabulary import ATTACK_RANGE, DEFENCE_RANGE, FORCED_ONLY, WEAPON_MARGIN  # noqa: F401

TICKS_PER_SECOND = 60
"""The planner's clock runs at the libraries' frame rate (the paper's 60 fps)."""

VELOCITY_NORMALISER = 100.0
"""V0 in D = |V| / V0 * w_part (paper).  Our velocities are in m/s; the paper's
unit is not stated (reconstructed), so this constant scales damage against the
movement terms and can be tuned here."""

PART_WEIGHT = {"head": 2.0, "upper_torso": 1.0, "lower_torso": 1.0}
"""w_part by body part (paper: torso 1.0; head and limbs reconstructed as 2.0 and 0.0);
every other part (arms, hands, legs, the sword) weighs 0: a blow on the guard does no damage."""

FACING_LIMIT_DEG = 60.0
"""Pruning rule 2: at the last frame of an action the opponent must be within this angle of
the character's heading (reconstructed: the paper says only "face their opponents")."""
AIM_MARGIN_DEG = 30.0
"""Pruning rule 2 for an attack (ours, issue 12 item 8): when its active frames begin, the nearest
opponent, seen from the attacker's start, must be within this angle of the arc the blow sweeps
(``LibView.aim``).  The end-of-action test alone let a captured round kick (its foot sweeps from 70
degrees right to 20 left, and the body turns a full circle and ends facing again) start with the
opponent 48-60 degrees to the left: the foot passed beside the body.  The margin is the target's
width (a torso 0.3 m across at 1 m is 17 degrees) and its step while the blow comes.  Measured on
the Bandai duel (seeds 1-14): the kicks that landed started at -51..+18 degrees, those 48-60 to the
left all missed; a margin of 25 landed 17 and 24 blows (burst, pause-rule cutter), 30 landed 19 and
27 (none 17 and 23), and knockout.story's default plan kept its 9 directions with none over 5 cm
at 30 and 35, one at 25 (9.0 cm deep)."""
AIM_REACH_SHARE = 0.5
"""The arc counts the active frames where the striking tip reaches at least this share of its farthest
from the root (ours): a kick's chambered foot beside the hip, or a fist still at the chin, cannot reach
an opponent in range, and would widen the arc to the side."""

PENETRATION_DEPTH = 0.06
"""The old rule 1 (before issue 10): two bodies "brutally overlap" when core capsules (head, torso) of
opponents interpenetrate deeper than this, metres (reconstructed).  Pruning now uses ``TOUCH_DEPTH`` on
every part of every pair; kept for the record (``tests.independent`` reproduces the old criterion)."""
PENETRATION_STEP = 10
"""Penetration is tested every this many ticks (6 Hz) and at the last frame: bodies move slowly,
and a brutal overlap lasts longer than a sixth of a second."""
PERFORMED_STEP = 2
"""The clip a character is about to perform (its chosen variant, ``actors.clear_clip``) and two
same-tick choices (``Simulation.collide``) are tested against the bodies around every this many ticks
(30 Hz, the video's frame rate): a running turn's arm crosses another body's in under a sixth of a
second, between two of the search's samples (pincer-close: 11 cm at one tick, 0 at the next sample);
once per decision it costs little, where halving ``PENETRATION_STEP`` in the search cost 1.7x (ours)."""

# ---- honest numbers (issue 10 item 5: what the summary, the metrics and the report count) ----------

SOLID_TOUCH_DEPTH = 0.02
"""Frames where any parts of two characters interpenetrate deeper than this (metres) are counted as
"over 2 cm" (ours, issue 10): the capsules are coarser than the drawn bodies by a centimetre or two, so
below it a touch is not a visible overlap; above it a viewer sees a fist or a thigh go in."""
SOLID_DEEP_DEPTH = 0.05
"""Frames deeper than this (metres) are "over 5 cm": issue 10's target (at most 1 % of a story's frames;
no body ever more than 5 cm inside a prop), and the depth ``plan`` warns of.  Also what
``CharacterMetrics.penetration_frames`` counts for each character (any part, any other character)."""
SOLID_BOX_ITERATIONS = 48
"""Golden-section steps of the capsule-in-box depth (``solidity.segment_box_depth``): 0.618^48 of a
segment (< 1 m) is under 1e-9 m, far below the 0.1 mm the record keeps (ours)."""

HIT_STEP = 3
"""Striking parts are swept between samples this many ticks apart (20 Hz, swept segments: a fist at
10 m/s moves 17 cm between samples and is tested along the whole way)."""

CHECKPOINT_RADIUS = 1.0
"""A check point counts as reached within this distance, metres (reconstructed)."""
REQUIRED_GRACE = 3.0
"""Seconds a character waits at a check point for a required action before moving on anyway."""

RECENT_ACTIONS = 4
"""The recent-action penalty counts uses of the same action among this many previous actions."""

FALL_QUANTILE = 0.8
"""A blow faster than this quantile of the library's attack impact speeds knocks the victim
down when it lands on the head (reconstructed response rule)."""
STAGGER_QUANTILE = 0.5
"""A blow faster than this quantile makes the victim stagger or lose balance."""

DOWNED = frozenset({"fall", "get_up"})
"""A character falling or getting up cannot be struck: the blow passes (no damage, nothing
forced).  Boxers do not hit a man who is down, and a falling body is out of the way; without
this a knock-down chains into blow after blow on the way down (ours: the paper is silent)."""

SEVERITY = {"hit_head": 1, "hit_body": 1, "stumble": 1, "lose_balance": 2, "stagger": 2, "fall": 3}
"""How hard a response rocks the victim.  A blow that finds its victim still reeling from another (its
current action a reaction) forces at least the next stronger response than the one it is in: a
fighter already off balance goes down, so a flurry ends in a knock-down (and a falling or rising
fighter cannot be struck, ``DOWNED``) instead of chaining reactions for ever (ours: the paper is
silent)."""

BLEND_TICKS = 8
"""Transitions between consecutive actions are cross-faded over this many ticks."""
RESPONSE_BLEND_TICKS = 10
"""A response motion is blended in from the simulated posture over this many ticks."""

PHYSICS_TICKS = 6
"""Jakobsen's method simulates this many ticks after an impulse before matching a response."""

VARIANT_TICKS = 18
"""Action variants: clips with the same tags whose durations round to the same multiple of this
many ticks (0.3 s), whose displacements round to the same VARIANT_METRES, turns to the same
VARIANT_DEGREES and (attacks) reaches to the same VARIANT_METRES / 2 are searched as one choice;
the scene then performs the least recently used clip of the chosen group.  This keeps a library
of 400 clips from branching 200 ways at every node without losing any kind of action."""
VARIANT_METRES = 0.25
VARIANT_DEGREES = 20.0

FINE_PLIES = 1
"""Search width: the first this many decisions of a tree (the decider's own choice) consider every
variant group; deeper decisions consider one clip per kind of action (same tags, same graph nodes:
its median-length clip).  An exact min-max over ~37 actions per node costs 37**4 = 1.9 million nodes per decision
at depth 4, and this backup rule (two scores, different selections at max and min nodes) admits
no alpha-beta cut-off; narrowing the far plies, as game programs do, keeps depth 4 within a few
times real time.  ``SearchLimits(exact=True)`` (``stagefight plan --exact``) searches every variant at every ply."""


# ---- the scene -------------------------------------------------------------------

START_JITTER_METRES = 0.03
START_JITTER_DEGREES = 3.0
"""The seed moves every start position by up to this many metres on each floor axis and turns every
start heading by up to this many degrees (uniform): different seeds give different bouts of one story,
by too little for the staging to change (ours)."""

VARIANT_MEMORY = 12
"""The scene performs the chosen action's least recently used variant among this many most recent
actions (clips not among them count as never used): enough that a fighter cycles through its
variants of a jab, few enough that an old use does not decide today's clip (ours)."""

IMPULSE_TRANSFER = 0.25
"""Share of the striking part's speed given to the struck joint (reconstructed)."""
PROP_IMPULSE_TRANSFER = 0.5
"""Share of a moving prop's speed given to the lower torso of the character it strikes (reconstructed)."""
PROP_STEP = 1
"""Moving props are tested against every capsule of every character at every tick: a car at 8 m/s
moves 13 cm a tick, so a body is met at most that deep (at 2 ticks it was 27 cm; ours)."""
PROP_THROW_ASIDE = 0.5
"""A body struck by a moving prop takes the prop's speed along its motion and this share of it
aside, away from the prop's centre line: a pedestrian struck by a car's front is carried and
thrown off to the side it stood on, and at 8 m/s clears a 1.8 m car's half-width in ~0.3 s
(reconstructed: the paper's car throws the enemy, it gives no numbers)."""
PROP_THROW_ASIDES = (0.5, 0.25, 0.8, 0.1)
"""The shares aside tried in turn (``PROP_THROW_ASIDE`` first) when a throw lands a body in another's
(two fighters struck together fly apart, not into each other), then the same on the other side (ours)."""
PROP_FRICTION = 7.0
"""Deceleration of a thrown body sliding and tumbling on the floor, m/s^2 (a friction coefficient
of ~0.7, a body on asphalt; reconstructed)."""
PROP_CLEARANCE = 0.01
"""A thrown body is kept this far outside a prop's box, metres (1 cm: clear, not glued; ours)."""
PROP_PARTICLE_CLEARANCE = 0.08
"""Jakobsen's particles of a body struck by a moving prop are held this far (metres) beyond their parts'
radii outside its box (``physics.simulate``).  Ours, measured on knockout: the first ticks of the
response are drawn from the rotations that best fit the particles with the bones' own lengths
(``retarget.align_to_positions``), so a body pressed against the car's front and shortened by the
constraints is redrawn longer, and HERO's upper arm was 7.4 cm inside the car 3 ticks after the
collision; 8 cm is that measured depth."""
PROP_FALL_SPEED = 3.0
"""A moving prop faster than this (m/s) knocks a body down (fall, else lose_balance, else stagger);
slower, it staggers it (stagger, lose_balance, fall): a walking pace pushes, a car at speed fells (ours)."""
PROP_TRAVEL_FRAMES = 18
"""A response clip's direction is its root travel over its first this many ticks (0.3 s: the
stumble or fall's first step, before it lands; ours)."""
PROP_TRAVEL_MIN = 0.1
"""A response whose root travels less than this (m) in those ticks has no direction: it is kept at
the body's heading and chosen only when no travelling one fits (``PROP_STILL_PENALTY``; ours)."""
PROP_DETOUR_MARGIN = 0.6
"""A check point behind a standing prop is approached round it: the path term aims at the corner of
the prop's footprint grown by this much (m) that is in sight and shortest, until the way is clear
(a body's half width and a step to spare, so the corner itself is free of the box; ours)."""
PROP_DETOUR_SIGHT = 0.25
"""The way to a check point is blocked when it passes within this much (m) of a standing prop's
footprint: a body's half width (ours)."""
PROP_CONTACT_DEPTH = 0.01
"""Pruning: an action whose capsules (any part) go deeper than this into a standing prop's box is
blocked, like penetration (1 cm: a hand may touch a wall, a body may not lean into it; ours)."""
PROP_STILL_PENALTY = 1.0e3
"""Added to the posture distance of a response without direction (ours: any travelling one wins)."""


# ---- contact at the surface (issue 10 item 2) -------------------------------------

CONTACT_DEPTH = 0.03
"""A landed blow's striking part (fist, foot, sword) may be at most this deep in the body it hits,
metres: a glove compresses a body by about that much, deeper would be a limb drawn through a torso
(issue 10: "no deeper than 3 cm")."""
CONTACT_REST_DEPTH = 0.015
"""The depth the drawn striking part is brought back to when the captured strike would go deeper
(``reach.rest_on_surfaces``), metres: half of ``CONTACT_DEPTH``, so a visible touch that stays under
the limit between ticks (a frame between two ticks is interpolated) and after the few fixed-point
steps below (ours)."""
CONTACT_DIRECTIONS = 4
"""Directions a limb too deep in a body is tried out along: back towards its root (the shoulder, the hip:
a strike stopped short), and the push-out normals of its three deepest pairs (sliding round the body, out
of a guard it crossed); ours."""
CONTACT_SEARCH_STEP = 0.015
CONTACT_SEARCH_REACH = 0.3
"""Each direction is searched on a grid of this step (m) up to this far: the deepest captured strike
measured went 20 cm in (ours)."""
CONTACT_BISECTIONS = 5
"""Bisections of the last grid step: to 0.5 mm (ours)."""
CONTACT_BACK_PREFERENCE = 0.6
"""Going back towards the limb's root is taken unless another direction needs less than this share of
its move: one way out kept from tick to tick instead of a limb jumping between two (ours)."""
CONTACT_IK_ROUNDS = 4
"""Rounds of push and IK per strike: the IK turns the forearm (or shin) that carries the striking part,
so the re-posed limb is measured and pushed again (the last round the striking part alone, so that it
ends at the rest depth wherever the limb can reach; ours, measured)."""
CONTACT_SETTLE_DEPTH = 0.025
"""The moves of each round are averaged over neighbouring ticks so that a limb never jumps from one
tick to the next; in the last round a tick keeps its own, unaveraged move only where the averaged one
would leave the striking part deeper than this (m): under ``CONTACT_DEPTH`` with half a centimetre for
the frames between ticks (ours, measured)."""
CONTACT_FAR_SIDE = -0.5
"""A fist (foot, blade) whose normal out of a torso or head points more than 120 degrees away from its own
shoulder (hip) has gone past the capsule's axis: it is pushed back out of the front, not out of the back.
No blow lands on the far side of a body from the limb that throws it; a hook round the flank stays
within 120 degrees (ours)."""
CONTACT_FOLLOW_TICKS = 60
"""After contact the striking part is kept out of the victim for at most this many ticks (1 s), and
no later than ``BLEND_TICKS`` after the strike's action ends: long enough for every captured strike
to recoil (ours)."""
CATCH_RELEASE_TICKS = 10
"""A catch's hands rest on the runaway while the grab is active (its active frames), then let go over
this many ticks (1/6 s, about a blend; ours)."""
CATCH_EASE_TICKS = 30
"""After a grab that caught, the catcher's drawn body, held back from the runaway (``reach._hold_back``),
eases back onto its planned path over this many ticks (half a second: at most ``RESPONSE_PUSH_MAX`` over
it, about a third of a run's speed; ours)."""
CATCH_ARM_DEPTH = 0.03
"""A catch's hold is let go at the ticks where drawing a hand onto the runaway carries the catcher's arm
(hand, forearm, upper arm) deeper than this, metres, into the runaway's body (``reach._hold_limbs``):
``TOUCH_DEPTH`` and a centimetre for the frames between ticks, under the 5 cm of issue 10 (ours)."""
CATCH_HOLD_ROUNDS = 4
"""Bisections of ``reach._hold_limbs`` for the share of a catch's hold its arm allows, tick by tick: the
share to 1/16 (a 35 cm pull to 2 cm; ours)."""
CATCH_SHARE_EASE_TICKS = 4
"""Where an arm allows a catch's hold only a share (``reach._hold_limbs``), the share changes by at most
1/this a tick on either side, so the hand does not jump (ours, measured over the 10 catches of
chase-lanes, pincer-close, two-chasers, the-catch and circle-chase: a hand within 3 cm of the runaway
in 51 of their first 79 frames with 4 ticks, 42 when eased over ``CATCH_RELEASE_TICKS``' 10; 69 before
the share, with arms 5-9 cm through the runaway's; no catch frame over 5 cm with either)."""
CATCH_MAX_PULL = 0.35
"""While a catch holds, a hand that is off the body is drawn onto it by at most this much, metres: the
second hand of a grab closing on the runaway (measured on chase-lanes: it starts up to 78 cm off, the
arm reaching the rest; ours)."""


# ---- solid bodies (issue 10 item 1) ---------------------------------------------------------------

TOUCH_DEPTH = 0.02
"""Pruning rule 1: no capsule of a character (every part: head, torsos, arms, hands, legs, a sword) may
sink deeper than this, metres, into any capsule of any other character within reach: an opponent, an
ally, or a character of the scene who is not in the game at all (an obstacle, ``SOLID_OBSTACLE_RADIUS``).
Ours: the paper asks only that bodies not "brutally overlap"; issue 10 asks that no overlap exceed 5 cm,
and the rule is sampled (``PENETRATION_STEP``), so 3 cm are left for the motion between samples: two
bodies may graze (clothes, a guard touching a guard) but not pass into each other.  Exempt, between
opponents only and facing one who can be struck (not ``DOWNED``): an attack's striking part(s) from its
first active frame to its end, and the forearm or shin behind them (a grab's whole arms; never a blow's
upper arm or thigh: ``pruning.striking``), against any part of the other (the blow, block or grab that
``contact.first_hits`` resolves)."""
TOUCH_SLACK = 0.02
"""The rule's fallback when every action of a node sinks deeper than ``TOUCH_DEPTH`` (bodies already
tangled at the decision, or hemmed in): keep the least deep, and those within this much (metres) of it,
rather than dropping the rule.  Ours: the paper's order keeps the rule's best; a 2 cm band keeps a
choice between actions that separate about as well (an exact minimum would leave a single action)."""
PROP_ROOT_DEPTH = 1.0
"""A sample whose root stands inside a standing prop's footprint (grown by 0.25 m) counts as this deep
(metres) for the solid rule: worse than any body overlap, so the fallback never prefers it (ours)."""
SOLID_OBSTACLE_RADIUS = 4.0
"""Characters outside the decider's game whose roots are within this distance (metres) of the decider's
are obstacles of its search: their committed actions are played on (held at their last frame), and no
player of the game may move into them.  Ours: the longest action a search expands spans about a second,
and two walkers closing at 2-3 m/s, or a chaser at 6 m/s meeting a still body, cover under 4 m in it."""
SOLID_MEET_DISTANCE = 8.0
"""Groups of characters linked by fights, chases or teams are simulated together when any start or check
point of one is within this distance (metres) of any of the other's, or when either holds a runaway with
no check points (it may run anywhere): then they can come within reach and must see each other.  Farther
apart they never meet and keep simulating apart (in parallel).  Ours: two fights 8 m apart drift 1-2 m
each over a bout; the margin covers that twice."""
RESPONSE_PUSH_DEPTH = 0.01
"""A response forced by a blow or a catch is carried clear of the other bodies (``physics.push_clear``):
at every tick of the response no capsule of the victim may be deeper than this, metres, in any capsule
of another character, or the whole body is pushed away from the one who struck it until it is not.
Ours: the victim's response clip was captured alone and begins where the body stands, so a fall or a
stumble plays on into the fist, the arm or the runaway's catcher that is still moving on (issue 10,
measured: 4-22 cm on bystander and pincer-close); 1 cm leaves the drawn blend, which starts from the
simulated particles, room inside the 5 cm target.  The paper's Jakobsen particles take the blow's
impulse; this is the same push carried over the rest of the response."""
RESPONSE_PUSH_SPEED = 3.0
"""The push of ``RESPONSE_PUSH_DEPTH`` starts early enough that the body never moves faster than this
(m/s) on account of it: about the speed a blow gives a body (``IMPULSE_TRANSFER`` of an 8-12 m/s fist,
doubled), so the push reads as the blow's, not as a jump (ours)."""
RESPONSE_PUSH_MAX = 0.6
"""The most a response is pushed, metres: past that the overlap is not the victim's to leave (two
bodies thrown together), and the push stops growing (ours)."""
RESPONSE_PUSH_STEPS = 6
"""Fixed-point steps of ``physics.push_clear`` per tick (each adds the depth left; a push straight out
of one capsule needs one, a limb at a slant a few more; ours)."""
RESPONSE_PUSH_EPS = 0.002
"""What each step of ``physics.push_clear`` adds beyond the depth left, metres, so that it ends clear
rather than on the limit (ours)."""
RESPONSE_PUSH_FAN_DEGREES = 30.0
"""When the push away from the striker leaves a tick deeper than ``SOLID_DEEP_DEPTH`` (a crowd's neighbour
stands on that side: tight-ring, the stagger pushed from the striker into the next pair and refused),
``physics.push_clear`` tries directions turned this many degrees at a time either way (ours: fine enough
to pass between two bodies a shoulder apart, few enough to cost little)."""
RESPONSE_PUSH_FAN_MAX = 90.0
"""The farthest the push turns from away-from-the-striker, degrees: beyond a right angle it would carry
the victim back toward the one who struck it, which no blow does (ours)."""

# ---- directions and fights (issue 11) ------------------------------------------------

PREDICT_SHALLOWER = 1
"""An opponent whose action ends at the same tick as the decider's chooses at the same moment and
cannot see the decider's choice: the decider predicts it by the opponent's own search, this many
decisions shallower than the opponent's depth (at least 1), and searches with that action committed.
Without it each tree lets the other answer its choice at once (full information, no reaction time),
so two fighters choosing together only ever see their attacks countered and neither attacks
(docs/notes/issue11-diagnosis.md, M3: swords landed 2 blows in 24 s, with it 11; ours)."""

REQUIREMENT_DISCOUNT = 0.2
"""A positive requirement (Eq. 10's +w_a) kept t seconds after the root of a tree earns
w_a (1 - REQUIREMENT_DISCOUNT t), at least ``REQUIREMENT_DISCOUNT_FLOOR`` of it: a fall the tree
foresees at its last ply (coarse, one clip per kind, maybe never performed) is worth less than one
kept now, so the tree does not put it off to its horizon (diagnosis B: a fall required at 0:06 kept
2 of 5 times without, 4 of 5 with; ours, the paper is silent).  Must-not requirements are not
discounted: breaking one later is as bad as breaking it now."""
REQUIREMENT_DISCOUNT_FLOOR = 0.1

GUIDE_SHARE = 1.0e-3
"""The leaf estimate of a requirement due beyond the tree (``guidance``): a leaf earns at most this
share of w_a for standing ready to keep it (at the built-in w_a 1e5: 100, above one edge's movement
terms, 2-10, and below a landed blow's 60-260 and far below a kept requirement; ours)."""
GUIDE_SPEED = 1.5
"""Metres a second the one who must act is assumed to close a gap at, when the estimate judges how
long getting into range takes (a boxer's steps, 1.2-1.8 m/s in the built-in library; ours)."""
GUIDE_SETUP = 1.0
"""Seconds an attack needs once in range (an approach step and the blow's wind-up, ours)."""
GUIDE_RAMP = 2.0
"""Seconds over which the estimate fades in before the last moment to start getting into range: a
pair 6 m apart for a fall at 0:06 starts closing at about 0:00, a pair in reach about 0:03 (ours)."""
GUIDE_REACH_SHARE = 0.8
"""In range means within this share of the attacker's attack range (its blows land inside it, ours)."""
GUIDE_GAP_SCALE = 0.4
"""Metres of gap beyond range at which readiness halves (1 / (1 + (gap / scale)^2), ours)."""
GUIDE_PATH_SPEED = 1.0
"""The least metres a second a character is assumed to cover on its path (a boxer's steps while it fights,
ours).  Charged on the leaf's clock, it must not be above what a character makes along its path, turns
included: at running's median 2.3 m/s, a turn then a run (1.9 m in 1.9 s) looked later than standing
still, and circle-chase's runners stood (ours)."""
GUIDE_PATH_SHARE = 2.0
"""A leaf pays w_p * GUIDE_PATH_SHARE * sum_j (v * seconds late_j)^2 over each character's remaining timed
check points j, walking the rest of its path at GUIDE_PATH_SPEED from where and when its own last
action at the leaf ends (at the built-in boxing w_p 100: 200 for a second late, a landed blow's size; on top
of the per-edge w_p |p - p_d|^2, which pulls by distance only, not by time left; ours).  The first version
counted only the current point, on the root's clock: arriving at a point made the next leg or the next
point count and the leaf look later, so stories/circle-chase.story's runners froze 1.0-1.1 m short of
the second point (2 of 18 directions kept, 8 with it off; issue 11)."""
GUIDE_PATH_LEAD = 1.0
"""Seconds before a timed check point's time from which the leaf estimate counts arriving as late (a point
the character has arrived at costs nothing): the estimate walks at ``GUIDE_PATH_SPEED`` straight along
the path, while a boxer facing its opponent covers it in sideways walks and steps (timed-path's ANA made
0.64 m/s toward its point and came 1.6 s late twice with none; the judge keeps a point reached up to 1 s
late; tests/stories/directions timed check points 13/16 -> 16/16 with it; ours).  Only for a character who
fights (the facing rule keeps it turned to its opponent): a chase runs along its path, and with the lead
circle-chase's runners stood (13 -> 5 of 18 kept)."""
GUIDE_PATH_HORIZON = 6.0
"""Seconds ahead of the root whose timed check points a leaf's estimate counts (at least the next one):
the rest are too far for a 2-3 s tree to steer, and each would add its own pull (ours)."""
GUIDE_PLACE_SHARE = 3.0
"""A placed fall's leaf estimate (``guidance.place_eta``) charges this share of its guide weight (w_a *
GUIDE_SHARE * urgency: 100 at the built-in w_a) per second before the victim and the one who must strike
it could both be at the place (a guard held 2 s far from it: 200, a landed blow's size, above one edge's
movement terms; ours)."""
GUIDE_PLACE_MARGIN = 0.3
"""Metres inside a place's radius the victim is asked to stand by the estimate: a fall begun at the very
edge may start its clip outside it (ours)."""
GUIDE_GET_UP = 2.0
"""Seconds a character lying at the end of a fall still needs to get up before it can walk on: the leaf
estimate of a timed check point adds them to its lateness (the built-in libraries' get_up, ~2 s), so a
knock-down that would make the victim miss its time costs the line what the delay costs (ours)."""


PROP_DRAWN_DEPTH = 0.02
"""A drawn body's test point deeper than this in a moving prop's box is carried out of it
(``tracks.clear_of_moving_props``): the 2 cm the honest count calls touching (issue 10 item 5); ours."""

PROP_DRAWN_SAMPLES = 5
"""Test points along each capsule for that net (its ends, quarters and middle: the three of
``props.capsule_points`` let a limb across a box's corner sit 16 cm inside between them); ours."""

PROP_DRAWN_NEAR = 1.5
"""Only ticks where the body's root is within the box's half diagonal plus this (m) are tested: no body
part reaches farther from its root; ours."""

PROP_DRAWN_EASE = 0.7
"""Once clear, the drawn push out of a moving prop keeps this share a tick (about 0.1 s to a tenth), so the
body does not snap back the next tick; ours."""
