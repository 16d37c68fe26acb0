# Issue 11 directions (tuning set): timed blows a character must throw, and a must-not window.
Title: The Hook
Seed: 5
Length: 10s
Motions: boxing

CAST:
    HERO: boxer, intelligence 3, at (0, 0), facing RIVAL, red.
    RIVAL: boxer, intelligence 3, at (1.6, 0), blue.

INT. GYM - DAY

HERO and RIVAL fight.
At 0:05, HERO throws a right hook.
RIVAL throws a right uppercut between 0:07 and 0:09.
HERO must not fall before 0:08.
