"""The built-in motion sessions: a seeded performer boxes, fences and runs, and writes BVH.

There is no capture studio, so the project makes its own long sessions of one
actor: a procedural performer (``performer``, ``rig``) animates a humanoid
(``skeleton``) through continuous takes of actions built from key poses
(``poses``) with minimum-jerk transitions and IK, each library with its own
repertoire (``boxing``, ``sword``, ``running``; ``footwork``, ``guardwalk``
and ``reactions`` are shared), and writes beside every take the ground-truth
action boundaries and labels (``runtime.motion.annotations``).  See
docs/motion-generator.md.

Front door:

    session_files(library, *, cache_dir=None, seed=None, progress=None) -> [(bvh, annotations)]
    generate_session(library, rng, *, scale=1.0) -> (Motion, [ActionAnnotation])
"""

from __future__ import annotations

from .session import (
           FPS,
           LIBRARIES,
           generate_session,
           session_dir,
           session_files,
)
from .skeleton import build_skeleton

__all__ = ["FPS", "LIBRARIES", "build_skeleton", "generate_session", "session_dir", "session_files"]
