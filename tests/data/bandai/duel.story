# Two fighters built from the Bandai Namco takes of one performer (issue 12, item 8): imported as "bandai"
# by tests/test_bandai_import.py (motions import ../shared/data/bandai/*.bvh --as bandai), which also measures
# the blows landed, the facing at each attack, and the BVH in Blender (docs/motion-library.md, "Your own takes").
Title: Bandai Duel
Seed: 3
Length: 20s

CAST:
    RED: bandai, infighter, intelligence 2, at (0, 0), facing BLUE, red.
    BLUE: bandai, outboxer, intelligence 2, at (2, 0), facing RED, blue.

INT. DOJO - DAY

RED and BLUE fight.
CAMERA follows RED and BLUE.
