"""Shared tolerances and sizes, each named with its reason (filled in by the kinematics-core change)."""
