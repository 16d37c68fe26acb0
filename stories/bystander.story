# A bystander walks across a fight (issue 10). PASSERBY is nobody's
# opponent; his way from the west to the east goes straight through where
# HERO and RIVAL box. Watch whether he walks round them or through them.
Title: The Passer-by
Seed: 5
Length: 12s
Motions: boxing

CAST:
    HERO: boxer, boxer, intelligence 3, at (-0.4, 0), facing RIVAL, blue.
    RIVAL: boxer, boxer, intelligence 3, at (0.4, 0), red.
    PASSERBY: boxer, boxer, intelligence 2, at (-5, 0.2), facing 0 deg, green.

EXT. MARKET SQUARE - DAY

HERO and RIVAL fight.
PASSERBY goes to (5, 0.2) by 0:10.
RIVAL falls between 0:05 and 0:11.
CAMERA shows the whole scene.
