"""drakeloop.systems.controllers."""
