"""Issue 11 diagnosis: chases (story with HOUND and RABBIT, chaser depth, runaway depth, length, seeds).

    nice -n 19 .venv/bin/python tests/diag_chase.py tests/stories/diag/face-off-chase.story 4 2 10 0,1,2,3
"""
import sys, time, dataclasses; from pathlib import Path; sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from tests.diag_fight import *
story=compile_story(sys.argv[1],quiet=True); libs=load_libraries(story)
dc, dr, length = int(sys.argv[2]), int(sys.argv[3]), float(sys.argv[4])
for seed in [int(x) for x in sys.argv[5].split(',')]:
    s=dataclasses.replace(story,seed=seed,length=length)
    s=with_intelligence(with_intelligence(s,'HOUND',dc),'RABBIT',dr)
    t0=time.perf_counter(); tl=plan_story(s,libs,jobs=1)
    catches=[round(e.time,2) for e in tl.events if e.kind=='catch']
    import numpy as np
    from runtime.experiments.common import floor_track
    tr={t.name:floor_track(t) for t in tl.characters}
    d=np.hypot(*(tr['HOUND']-tr['RABBIT']).T)
    print(f"chaser {dc} vs runaway {dr} seed {seed}: catches at {catches}; distance mean {d.mean():.2f} min {d.min():.2f} ({time.perf_counter()-t0:.0f} s)", flush=True)
