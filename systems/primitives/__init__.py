"""Movement primitives: dynamic movement primitives and their Drake sources."""
