"""drakeloop.learning.primitives: movement primitives fitted to demonstrations and
improved by trial."""
