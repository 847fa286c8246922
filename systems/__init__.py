"""drakeloop.systems."""
