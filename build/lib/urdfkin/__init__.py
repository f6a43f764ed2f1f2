"""urdfkin."""
