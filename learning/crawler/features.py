"""The crawler policies' observation scaling, as an SB3 features extractor (so
the trained network, and its ONNX export, take raw observations)."""

import torch
from stable_baselines3.common.torch_layers import BaseFeaturesExtractor

# The observation in the units of its range (v in 0.2 m/s, ω in 1 rad/s): the
# speeds are 5 times smaller than the O(1) inputs the network's initialisation
# expects. A fixed scale, not running statistics. A residual policy's
# correction r, appended, is in [−1, 1] already.
OBSERVATION_UNITS = (0.2, 1.0, 0.2, 1.0)


class ScaledObservation(BaseFeaturesExtractor):
    """observation / OBSERVATION_UNITS (units of 1 past its first four)."""

    def __init__(self, observation_space):
        n = observation_space.shape[0]
        super().__init__(observation_space, n)
        units = OBSERVATION_UNITS + (1.0,) * (n - len(OBSERVATION_UNITS))
        self.register_buffer("scale", 1.0 / torch.tensor(units))

    def forward(self, observations):
        return observations * self.scale
