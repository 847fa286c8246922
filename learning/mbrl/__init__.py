"""Model-based RL with a learned dynamics model (MBRL walking seed; Nagabandi et
al. 2018): the soft quadruped's environments, dynamics models, planners, the
MPC policy and data-aggregation training."""
