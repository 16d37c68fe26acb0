"""runtime.motion: skeletons, BVH, captured sessions, the analyzer and the action-level motion graph.

The front door is ``runtime.motion.libraries`` (load, build, save, read and import compiled
libraries); the data model the planner reads is ``runtime.motion.library``.
"""
