"""drakeloop: model-based control, learning and optimisation of robots, built on Drake."""
