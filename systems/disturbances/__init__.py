"""drakeloop.systems.disturbances: forces from the outside world."""
