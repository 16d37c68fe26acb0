"""Which modules a few statements of stagefight load, asked of a fresh interpreter: the optional extras
(pygls, pxr, dask) must stay unloaded by every command that does not need them."""

from __future__ import annotations

import ast
import subprocess
import sys
from tests.conftest import ROOT


def modules_loaded(statements: str, names: tuple[str, ...]) -> list[str]:
    """The modules in ``sys.modules`` after ``statements`` run in a new interpreter (in the project's root)
    whose top-level package is one of ``names``, or whose dotted name is one of them."""
    code = (f"import sys\n{statements}\n"
            f"print(sorted(m for m in sys.modules if m in {names!r} or m.split('.')[0] in {names!r}))")
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr
    return ast.literal_eval(out.stdout.strip().splitlines()[-1])
