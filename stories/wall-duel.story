# A duel beside a wall (issue 10): a standing prop 6 m long, 30 cm thick
# and 2.5 m high runs along the fighters' north side, 90 cm from them. Their
# path then takes them to the far side of the wall. Watch whether anyone
# passes through the wall, and whether the follow camera ends up inside it.
# A fence 3.3 m to their south stands where a side-on camera would go.
Title: Duel by the Wall
Seed: 4
Length: 12s
Motions: boxing

CAST:
    HERO: boxer, boxer, intelligence 3, at (-0.5, 0), facing RIVAL, blue.
    RIVAL: boxer, boxer, intelligence 3, at (0.5, 0), red.

PROP WALL: box 6 m by 30 cm by 2.5 m at (0, 0.9), facing 0 deg, brown.
PROP FENCE: box 10 m by 40 cm by 2.2 m at (0, -3.3), facing 0 deg, grey.

EXT. BACK YARD - NIGHT

HERO and RIVAL fight.
HERO and RIVAL follow the path (0, 0.4) at 0:04, (0, 2) at 0:10.
CAMERA follows HERO and RIVAL.
