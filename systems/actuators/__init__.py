"""drakeloop.systems.actuators."""
