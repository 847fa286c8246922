"""drakeloop.learning."""
