# Fig. 9 (left) of Shum et al.: a chaser catching a runaway.
#
# An open park, no path to follow. HOUND wants to be on top of RABBIT and is
# paid a fortune for a catch; RABBIT wants three metres between them and is
# penalised for being caught. HOUND thinks four moves ahead, RABBIT two: the
# paper reports that such a chaser catches its runaway quickly.
# `stagefight experiment chase` replays this chase for chasers of depth 2 to 4.
Title: The Catch
Seed: 9
Length: 20s
Motions: running

CAST:
    HOUND: runner, chaser, intelligence 4, at (0, 0), facing RABBIT, orange.
    RABBIT: runner, runaway, intelligence 2, at (3, 0), facing 0 deg, cyan.

EXT. CITY PARK - DAY

HOUND chases RABBIT.
CAMERA follows HOUND and RABBIT.
