"""drakeloop.assets."""
