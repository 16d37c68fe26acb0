# Issue 11 directions (held out): a timed blow, a fall in a window, a must-not.
Title: Guard Up
Seed: 23
Length: 10s
Motions: boxing

CAST:
    JO: boxer, intelligence 3, at (0, 0), facing MO, red.
    MO: boxer, intelligence 3, at (1.3, 0.3), blue.

INT. CLUB - NIGHT

JO and MO fight.
At 0:04, MO throws a left jab.
JO falls between 0:06 and 0:09.
MO must not fall before 0:09.
