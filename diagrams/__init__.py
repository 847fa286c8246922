"""drakeloop.diagrams."""
