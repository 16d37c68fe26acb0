"""runtime: motion libraries, the planner and the renderer, driven by a ``CompiledStory`` alone."""

__version__ = "0.1.0"
