"""Probes for diagnosing issues: unlike ``tests.independent`` these DO use the project's code
(they patch or call the planner and the renderer to see where a number comes from).  Not tests."""
