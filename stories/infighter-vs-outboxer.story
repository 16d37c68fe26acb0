# Fig. 8 (left) of Shum et al.: an in-fighter against an out-boxer.
#
# Same gym, same motions, same depth of thought; only the styles differ.
# BULL is an in-fighter: he wants to stand half a metre off and scores the
# short blows (hooks, uppercuts, body shots) a hundred times higher than the
# long ones. SLICK is an out-boxer: he keeps two metres away, scores the long
# blows (jabs, straights) and hates being hit. Watch BULL walk him down and
# SLICK back off and pick at him from range. (The seed is a take: on 4 of
# the seeds 0-9 SLICK lands blows, on the others neither fighter commits;
# docs/stories.md says why.)
Title: In-fighter against Out-boxer
Seed: 0
Length: 20s
Motions: boxing

CAST:
    BULL: boxer, infighter, intelligence 3, at (0, 0), facing SLICK, red.
    SLICK: boxer, outboxer, intelligence 3, at (1.0, 0), blue.

INT. BOXING GYM - DAY

BULL and SLICK fight.
CAMERA follows BULL and SLICK.
