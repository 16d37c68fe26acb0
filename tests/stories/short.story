# A two-second exchange for the end-to-end test: every stage on real libraries, small and fast.
Title: Short Exchange
Seed: 2
Length: 2s
Motions: boxing

CAST:
    RED: boxer, infighter, intelligence 2, at (0, 0), facing BLUE, red.
    BLUE: boxer, outboxer, intelligence 1, at (1, 0), blue.

INT. GYM - DAY

RED and BLUE fight.
RED and BLUE follow the path (1, 1).
CAMERA follows RED and BLUE.
