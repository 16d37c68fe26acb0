# One performer of the Bandai Namco library walks where the story sends it (issue 12, item 8).
Title: Bandai Walk
Seed: 4
Length: 8s

CAST:
    RED: bandai, infighter, at (0, 0), facing 0 deg, red.

INT. DOJO - DAY

RED follows the path (2, 0), (2, 2).
CAMERA follows RED.
