"""Issue 11 diagnosis: one bout's actions and events (story, seed, depth for all, length [, gap]).

    nice -n 19 .venv/bin/python tests/diag_show.py tests/stories/diag/boxers-in-reach.story 2 3 10
"""
import sys; from pathlib import Path; sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from tests.diag_fight import *
story=compile_story(sys.argv[1],quiet=True); libs=load_libraries(story)
seed=int(sys.argv[2]); depth=int(sys.argv[3]); length=float(sys.argv[4]); gap=float(sys.argv[5]) if len(sys.argv)>5 else None
import dataclasses; s=dataclasses.replace(story,seed=seed,length=length)
if gap: s=with_gap(s,gap)
for c in s.characters[:2]: s=with_intelligence(s,c.name,depth)
tl=plan_story(s,libs,jobs=1)
for ch in tl.characters:
    print(ch.name)
    for r in ch.actions: print(f"  {r.start:6.2f}-{r.end:6.2f} {r.category:10s} {'F' if r.forced else ' '} {r.action} root=({r.root[0]:.2f},{r.root[1]:.2f})")
for e in tl.events: print(e.time, e.kind, e.who, e.other, e.detail)
