"""Runtime failures: the branch of the error hierarchy for motion files, planning and rendering."""

from __future__ import annotations

from dsl.errors import StagefightError


class RuntimeFailure(StagefightError):
    """Something the runtime could not do, told in the user's words."""


class MotionFileError(RuntimeFailure):
    """A motion capture file that cannot be read: names the file, the line and what is wrong."""

    def __init__(self, message: str, *, path: str, line: int | None = None, hint: str | None = None) -> None:
        where = f"{path}:{line}" if line is not None else path
        super().__init__(f"{where}: {message}", hint=hint)
        self.path = path
        self.line = line


class LibraryError(RuntimeFailure):
    """A motion library that is missing, stale beyond repair, or unusable."""


class RenderUnavailable(RuntimeFailure):
    """No way to render offscreen on this machine (names the system packages to install)."""
