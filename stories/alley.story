Title: The Alley
Seed: 3
Length: 30s
Motions: sword

CAST:
    HERO: sword, swordsman, intelligence 2, at (0, 0), facing ENEMY, blue.
    ENEMY: sword, swordsman, intelligence 4, at (1.5, 0), green.
    ALLY: sword, swordsman, intelligence 3, at (12, 6), enters at 0:20, yellow.

EXT. MARKET - DAY

HERO and ENEMY fight.
HERO and ENEMY follow the path (3, 0), (7, 2) at 0:10, (10, 5) at 0:18.

INT. ALLEY - CONTINUOUS

ALLY fights ENEMY.
ALLY knocks down ENEMY at (11, 6).
ENEMY never falls before 0:20.
CAMERA shows the whole scene.
