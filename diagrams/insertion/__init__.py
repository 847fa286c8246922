"""drakeloop.diagrams.insertion: peg-in-hole insertion: the station, its loop,
the hole fixture and the gear stage."""
