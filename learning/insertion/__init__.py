"""drakeloop.learning.insertion: peg-in-hole insertion learned with PPO (the cobot
thesis): its environment, training, evaluation, demonstrations and comparison."""
