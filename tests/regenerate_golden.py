"""Rewrite tests/golden/*.json from the stories, on purpose: ``make golden`` (then review ``git diff``).

Every story in ``stories/`` and ``tests/stories/`` has a golden file named
after it (``knockout.story`` -> ``tests/golden/knockout.json``); the golden
tests compare the compiler's output with them byte for byte.
"""

from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
GOLDEN = ROOT / "tests" / "golden"


def story_files() -> list[Path]:
    """Every story with a golden file, in a fixed order."""
    return sorted((ROOT / "stories").glob("*.story")) + sorted((ROOT / "tests" / "stories").glob("*.story"))


def golden_path(story: Path) -> Path:
    return GOLDEN / f"{story.stem}.json"


def compiled_text(story: Path) -> str:
    from compiler import compile_file

    return compile_file(story).story.to_json()


def main() -> int:
    sys.path.insert(0, str(ROOT))
    GOLDEN.mkdir(parents=True, exist_ok=True)
    stems = [s.stem for s in story_files()]
    if len(stems) != len(set(stems)):
        print("two stories share a name; golden files are named after stories", file=sys.stderr)
        return 1
    for story in story_files():
        out = golden_path(story)
        text = compiled_text(story)
        changed = not out.exists() or out.read_text(encoding="utf-8") != text
        out.write_text(text, encoding="utf-8")
        print(f"{'wrote' if changed else 'same '} {out.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
