"""The soft quadruped's walking task as gymnasium environments (MBRL walking
seed, section 2.5.1), a thin wrapper of our own around the Drake diagram.

Observation: the 16 sensor values of the seed (`OBSERVATION_SIZE`: eight
chamber pressures in kPa, the torso's quaternion, its planar position in m and
velocity in m/s). Action: the eight valves, binary (`MultiBinary(8)`,
`drakeloop/SoftQuadruped-v0`) or duty cycles in [0, 1] (`Box`,
`drakeloop/SoftQuadrupedContinuous-v0`), held for one 0.35 s control step.
Reward: the forward velocity over the step, eq. 8, in mm/s (so an episode's
return is the mean forward speed in mm/s times the number of steps). Episodes
have a fixed length (300 steps, 105 s, the seed's table 4), truncated, never
terminated, except when the simulator fails (the reason in `info["failure"]`).
At reset the torso's heading is drawn within ±`heading_spread` rad, from the
seed given to `reset`; so is the setup, where the scenario (or `randomise=`)
randomises it (`learning.common.randomised_episodes`: a chamber's fill time, a leg's
stiffness, the ground's friction), `info["randomised"]` holding the values.
"""

import gymnasium as gym
import numpy as np
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.systems.analysis import Simulator

from drakeloop.diagrams.quadruped.soft_quadruped_loop import (
    OBSERVATION_SIZE,
    START_HEIGHT,
    VALVES,
    MakeSoftQuadrupedLoop,
)
from drakeloop.diagrams.scenario import LoadScenario
from drakeloop.errors import InputError
from drakeloop.learning.common.randomised_episodes import RandomisedEpisodes

X = 12  # the forward position's index in the observation
ENV_IDS = {"drakeloop/SoftQuadruped-v0": False,
           "drakeloop/SoftQuadrupedContinuous-v0": True}  # id → continuous actions


def ForwardVelocity(observation, next_observation, control_period):
    """Eq. 8: the forward speed over a step, mm/s; works on batches (last axis)."""
    return 1000.0 * (next_observation[..., X] - observation[..., X]) / control_period


def _ObservationHigh(supply):
    return np.array([1.2 * supply] * VALVES + [1.0] * 4 + [100.0, 100.0, 5.0, 5.0],
                    np.float32)


class SoftQuadrupedEnv(RandomisedEpisodes, gym.Env):
    metadata = {"render_modes": []}

    def __init__(self, continuous=False, episode_steps=300, heading_spread=0.05,
                 params=None, randomise=None, curriculum=1.0):
        if episode_steps < 1:
            raise InputError(f"episode_steps must be >= 1, got {episode_steps}")
        self.continuous, self.episode_steps = continuous, int(episode_steps)
        self._heading_spread = heading_spread
        # The scenario file's randomisation goes with its own setup only.
        default = {}
        if params is None:
            scenario = LoadScenario("soft_quadruped")
            params, default = scenario.setup, scenario.randomise
        self._InitRandomisation(params, default if randomise is None else randomise,
                                curriculum)
        self._Build(self.nominal.setup)
        high = _ObservationHigh(self.params.supply_pressure)
        low = -high
        low[:VALVES] = -0.2 * self.params.supply_pressure
        self.observation_space = gym.spaces.Box(low, high, dtype=np.float32)
        self.action_space = (gym.spaces.Box(0.0, 1.0, (VALVES,), dtype=np.float32)
                             if continuous else gym.spaces.MultiBinary(VALVES))
        assert OBSERVATION_SIZE == len(high)

    def _Build(self, params):
        self.params = params
        self._loop = MakeSoftQuadrupedLoop(params)
        self._simulator = Simulator(self._loop.diagram)
        self._valve = self._loop.diagram.GetInputPort("valve")
        self._observation = self._loop.diagram.GetOutputPort("observation")

    @property
    def control_period(self) -> float:
        return self.params.control_period

    def _Observe(self):
        value = self._observation.Eval(self._simulator.get_context())
        return np.clip(value, self.observation_space.low,
                       self.observation_space.high).astype(np.float32)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        randomised = self._DrawEpisode(options or {})
        diagram, plant = self._loop.diagram, self._loop.plant
        context = diagram.CreateDefaultContext()
        heading = float(self.np_random.uniform(-self._heading_spread,
                                               self._heading_spread))
        plant.SetFreeBodyPose(plant.GetMyMutableContextFromRoot(context), self._loop.torso,
                              RigidTransform(RollPitchYaw(0.0, 0.0, heading),
                                             [0.0, 0.0, START_HEIGHT]))
        self._valve.FixValue(context, np.zeros(VALVES))
        self._simulator.reset_context(context)
        self._simulator.Initialize()
        self._steps = 0
        self._last = self._Observe()
        return self._last.copy(), {"heading": heading} | randomised

    def step(self, action):
        valve = np.clip(np.asarray(action, float).reshape(VALVES), 0.0, 1.0)
        if not self.continuous:
            valve = np.round(valve)
        context = self._simulator.get_mutable_context()
        self._valve.FixValue(context, valve)
        try:
            self._simulator.AdvanceTo(context.get_time() + self.control_period)
        except RuntimeError as e:
            return (self._last.copy(), 0.0, True, False,
                    {"failure": f"simulator failed at t = {context.get_time():.3f} s: {e}"})
        observation = self._Observe()
        reward = float(ForwardVelocity(self._last, observation, self.control_period))
        self._last, self._steps = observation, self._steps + 1
        return observation.copy(), reward, False, self._steps >= self.episode_steps, {}


def MakeEnv(env_id: str, **kwargs) -> SoftQuadrupedEnv:
    """The environment of `env_id` (one of ENV_IDS), with SoftQuadrupedEnv's
    keyword arguments; InputError names the known ids."""
    if env_id not in ENV_IDS:
        raise InputError(f"--env '{env_id}': known are {sorted(ENV_IDS)}")
    return SoftQuadrupedEnv(continuous=ENV_IDS[env_id], **kwargs)
