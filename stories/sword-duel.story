# Fig. 8 (right) of Shum et al.: two sword fighters.
#
# Two fencers of the same style square off at a blade's length (1.5 m) and
# fight it out with slashes, thrusts, lunges, parries and blocks. A sword
# fighter scores blows a thousand times higher than he fears them, so both
# press the attack.
Title: Crossed Blades
Seed: 5
Length: 20s
Motions: sword

CAST:
    ARAMIS: swordsman, intelligence 3, at (0, 0), facing TYBALT, blue.
    TYBALT: swordsman, intelligence 3, at (1.5, 0), red.

EXT. CASTLE COURTYARD - DAY

ARAMIS and TYBALT fight.
CAMERA follows ARAMIS and TYBALT.
