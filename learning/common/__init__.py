"""drakeloop.learning.common: what the learners share: the curriculum, the
success-rate schedule, randomised episodes and the Ray vector environment."""
