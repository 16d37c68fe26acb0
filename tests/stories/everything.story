Title: Everything at Once
Author: A. Nimator
Seed: 42
Length: 1:00
Frame rate: 30 fps
Motions: boxing

# A style built from nothing, and one from another.
STYLE counterpuncher:
    keeps 1.2 m from the opponent, weight 20
    faces 15 deg off the opponent, weight 5
    deals short-range damage 500, long-range damage 800
    avoids damage 2000
    reads defences 40
    follows paths 20
    keeps heading 1
    obeys directions 50000
    avoids repeating 8

STYLE desperate, like counterpuncher:
    deals damage 5000
    avoids damage 1

CAST:
    HERO: boxer, counterpuncher, intelligence 4, at (0, 0), facing RIVAL, #3366ff, team GOOD.
    RIVAL: boxing, infighter, at (1.0, 0), facing 180 deg.
    COACH: boxer, at (-3, 2), enters at 0:10, team GOOD.
    FENCER: sword, swordsman, intelligence 2, at (8, 8), magenta.
    DUELIST: swordsman, at (9.5, 8).

PROP BENCH: box 2 m by 50 cm by 45 cm at (-4, -3), facing 90 deg, brown.
PROP TRUCK: box 6 m by 2.2 m by 3 m, from (-30, 20) to (30, 20) at 10 m/s, from 0:40, #aa3300.

TABLE:
    duck against right jab: 0.8
    jump back against kick: 0.7
    block against hook: 0.5

INT. GYM - DAY

HERO fights RIVAL.
FENCER and DUELIST fight.
HERO and RIVAL follow the path (2, 0), +(4, 1) at 0:15, (6, 4) by 0:25.
At 0:05, RIVAL throws a right jab.
HERO never kicks.
RIVAL must not fall between 0:10 and 0:20.
HERO ducks after 0:05.
At (6, 4), RIVAL gets up.
When HERO reaches the 2nd check point, RIVAL steps back.
DUELIST goes to (12, 8) at 0:20.
FENCER must parry at 0:12.
CAMERA follows HERO and RIVAL.

EXT. YARD - LATER

From 0:30, HERO fights like a desperate.
From 0:30, RIVAL's intelligence is 5.
From 0:30, COACH fights RIVAL.
COACH knocks down RIVAL at (9, 6).
DUELIST heads toward (0, 0), 3 m by 0:45.
At 0:50, FENCER slashes.
CAMERA shows the whole scene.
From 0:40, CAMERA orbits (0, 0) at 12 m.
