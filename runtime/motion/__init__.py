"""runtime.motion: skeletons, BVH, captured sessions, the analyzer and the action-level motion graph."""
