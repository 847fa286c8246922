"""drakeloop.diagrams.joint: a robot from a URDF under a joint-level controller:
the station, its loop, synthetic logs, the gap demo and toppra's timing."""
