"""drakeloop.diagrams.crawler: the magnetic crawler: its loop, its logs, and a policy driving it."""
