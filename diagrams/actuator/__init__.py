"""drakeloop.diagrams.actuator: single-joint actuator test stands and their excitation."""
