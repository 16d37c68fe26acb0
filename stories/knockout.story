Title: Knockout in the Street
Seed: 7
Length: 40s
Motions: boxing

STYLE brawler, like infighter:
    keeps 0.6 m from the opponent, weight 10
    deals damage 1000
    avoids damage 10

CAST:
    HERO: boxer, outboxer, intelligence 2, at (0, 0), facing BRUTE, blue.
    BRUTE: boxer, brawler, intelligence 4, at (1.2, 0), red.

PROP CAR: box 4.5 m by 1.8 m, from (-15, 14) to (25, 14) at 8 m/s, from 0:30.

EXT. STREET - NIGHT

HERO and BRUTE fight.
HERO and BRUTE follow the path (2, 0), (5, 3) at 0:12, (8, 9) at 0:24, (9, 14) at 0:32.
BRUTE must not fall before 0:30.
From 0:20, HERO fights like a brawler.
CAMERA follows HERO and BRUTE.
