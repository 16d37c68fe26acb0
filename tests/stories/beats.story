# Every beat of issue 11 item 2: blows and catches judged by the timeline's events, getting up and
# staying down, and a prop as a place.  (docs/language.md, "Blows, catches, falls and props as places")
Title: Beats
Seed: 5
Length: 12s
Motions: boxing

CAST:
    HERO: boxer, intelligence 3, at (0, 0), facing BRUTE, blue.
    BRUTE: boxer, intelligence 2, at (0.9, 0), red.
    HOUND: runner, chaser, intelligence 3, at (10, 0), facing RABBIT, orange.
    RABBIT: runner, runaway, intelligence 1, at (11.2, 0), facing HOUND, cyan.

PROP FOUNTAIN: box 2 m by 2 m at (4, 4), grey.

EXT. PLAZA - DAY

HERO and BRUTE fight.
HOUND chases RABBIT.
HERO lands a right hook on BRUTE at 0:03.
HERO hits BRUTE by 0:06.
BRUTE never hits HERO with a hook before 0:02.
BRUTE gets up by 0:09.
BRUTE stays down until 0:04.
HOUND catches RABBIT by 0:05.
HOUND catches RABBIT at (11, 0).
HERO and BRUTE go to the FOUNTAIN by 0:12.
At the FOUNTAIN, BRUTE falls.
