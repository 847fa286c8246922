"""drakeloop.diagrams.quadruped: legged robots: the PneuNet soft quadruped."""
