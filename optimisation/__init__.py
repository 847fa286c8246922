"""drakeloop.optimisation."""
