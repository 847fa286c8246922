"""drakeloop.diagrams.strike: the strike task: arm6 swinging a paddle under a movement primitive."""
