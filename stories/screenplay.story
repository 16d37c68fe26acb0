# Fig. 8 (left) of Shum et al., directed: an out-boxer against an in-fighter, shot as a screenplay
# directs the camera (docs/language.md, "Camera"; issue 10 item 4): a side-on two-shot at 4 m, then
# cuts at times to a close-up of RIVAL, a view from above, a medium shot from behind HERO and the
# whole scene from the north. A wall stands on the fighters' south side, where the side-on camera
# would go first: watch it take the north side instead, the wall behind the fighters.
Title: Cut To
Seed: 3
Length: 16s
Motions: boxing

CAST:
    HERO: boxer, outboxer, intelligence 2, at (0, 0), facing RIVAL, blue.
    RIVAL: boxer, infighter, intelligence 2, at (1.0, 0), red.

PROP WALL: box 8 m by 30 cm by 3 m at (0.5, -2.5), facing 0 deg, brown.

EXT. ROOFTOP - NIGHT

HERO and RIVAL fight.
CAMERA follows HERO and RIVAL from the side at 4 m.
At 0:04, CUT TO a close-up of RIVAL.
At 0:06, CUT TO HERO and RIVAL from above.
At 0:09, CUT TO a medium shot of HERO from behind.
At 0:12, CUT TO the whole scene from the north.
