"""drakeloop.systems.sensors."""
