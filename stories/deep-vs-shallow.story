# Fig. 8 (middle) of Shum et al.: a boxer who thinks four moves ahead against
# one who thinks two.
#
# They square off at a plain boxer's preferred distance (0.8 m). Both are
# plain boxers with the same weights (they score blows dealt and
# blows taken alike); the only difference is the depth of their game trees,
# their "intelligence". The paper reports that the deeper one always wins.
# `stagefight experiment intelligence` replays this bout over many seeds.
Title: Four Moves Ahead
Seed: 4
Length: 15s
Motions: boxing

CAST:
    SAGE: boxer, boxer, intelligence 4, at (0, 0), facing ROOKIE, red.
    ROOKIE: boxer, boxer, intelligence 2, at (0.8, 0), blue.

INT. BOXING GYM - NIGHT

SAGE and ROOKIE fight.
CAMERA follows SAGE and ROOKIE.
