"""drakeloop.learning.crawler: the magnetic crawler's velocity-control learning."""
