# Issue 11 directions (tuning set): a knock-down by a named fighter due beyond the horizon, the pair 5 m apart.
Title: From Afar
Seed: 2
Length: 12s
Motions: boxing

CAST:
    HERO: boxer, intelligence 3, at (0, 0), facing BRUTE, red.
    BRUTE: boxer, intelligence 3, at (5, 0), blue.

INT. WAREHOUSE - NIGHT

HERO and BRUTE fight.
HERO knocks down BRUTE between 0:06 and 0:10.
HERO must not fall before 0:10.
