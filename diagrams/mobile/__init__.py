"""drakeloop.diagrams.mobile: mobile bases as the gap workflow knows them."""
