# Issue 11 directions (held out, not tuned on): a timed knock-down late in a bout, 3 m apart.
Title: Late Count
Seed: 21
Length: 12s
Motions: boxing

CAST:
    RED: boxer, intelligence 3, at (0, 0), facing BLUE, red.
    BLUE: boxer, intelligence 3, at (3, 1), blue.

INT. ARENA - NIGHT

RED and BLUE fight.
At 0:08, RED knocks down BLUE.
RED must not fall before 0:11.
