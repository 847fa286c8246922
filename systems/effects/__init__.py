"""Blocks that put a physical effect into a diagram (used by the effect library)."""
