"""The crawler's velocity-tracking task as a gymnasium environment (crawler
seed, section 4.3), a thin wrapper of our own around the Drake diagram.

Observation [v̂, ω̂, v_cmd, ω_cmd] (the measured base velocity and the command);
action the two wheel speeds in [−1, 1], scaled to ±8 rad/s; 20 Hz control; a new
command, v ∈ [−0.2, 0.2] m/s and ω ∈ [−1, 1] rad/s, every 250 steps; a random
heading and caster angle at reset; the Gaussian-mixture reward of eq. 4.3 on the
measured velocity, as the seed computes it; truncated after 3000 steps (150 s at
20 Hz; the seed's "3000 steps, 50 s" disagree at 20 Hz). A simulator failure
ends the episode as terminated, with the reason in `info["failure"]`; otherwise
`info["velocity"]` is the true [v, ω]. `reset(options={"command": [v, ω]})`
holds one command for the episode (evaluation).

Domain randomisation: the scenario's `randomise` (or the one given) is drawn at
each reset from the environment's seeded generator, narrowed by the curriculum
factor (`curriculum=`, or `reset(options={"curriculum": k})`), and the loop is
rebuilt with the drawn setup (about 10 ms); `info["randomised"]` holds the values.

Not `pydrake.gym.DrakeGymEnv`: it never calls `info_handler` and reports a
solver failure as truncation (DESIGN.md). The diagram is built once; `reset`
makes a fresh Context (the sensor noise seeded from `reset`'s seed).
"""

import gymnasium as gym
import numpy as np
from pydrake.common import RandomGenerator
from pydrake.systems.analysis import Simulator

from drakeloop.diagrams.crawler.crawler_loop import MakeCrawlerLoop, StartPose
from drakeloop.diagrams.scenario import LoadScenario
from drakeloop.errors import InputError
from drakeloop.learning.common.randomised_episodes import RandomisedEpisodes
from drakeloop.learning.crawler.reward import GaussianMixtureReward
from drakeloop.learning.environments import CRAWLER_VARIANTS
from drakeloop.systems.controllers.residual_step import OBSERVATION_HIGH, WHEEL_SPEED

SCENARIOS = {v: LoadScenario(f"crawler_{v.replace('-', '_')}") for v in CRAWLER_VARIANTS}
VARIANTS = {v: scenario.setup for v, scenario in SCENARIOS.items()}




class CrawlerEnv(RandomisedEpisodes, gym.Env):
    metadata = {"render_modes": []}

    def __init__(self, variant="ideal", episode_steps=3000, command_every=250,
                 randomise=None, curriculum=1.0):
        if variant not in VARIANTS:
            raise InputError(f"variant '{variant}': known are {sorted(VARIANTS)}")
        self.variant = variant
        self._InitRandomisation(VARIANTS[variant], SCENARIOS[variant].randomise
                                if randomise is None else randomise, curriculum)
        self._episode_steps, self._command_every = episode_steps, command_every
        self._Build(VARIANTS[variant])
        high = OBSERVATION_HIGH.astype(np.float32)
        self.observation_space = gym.spaces.Box(-high, high, dtype=np.float32)
        self.action_space = gym.spaces.Box(-1.0, 1.0, (2,), dtype=np.float32)

    def _Build(self, params):
        self.params = params
        self._loop = MakeCrawlerLoop(params, wheel_speed_input=True)
        self._simulator = Simulator(self._loop.diagram)
        self._input = self._loop.diagram.GetInputPort("wheel_speed_command")
        self._measured = self._loop.diagram.GetOutputPort("measured_velocity")

    def _NewCommand(self):
        self._command = np.array([self.np_random.uniform(-0.2, 0.2),
                                  self.np_random.uniform(-1.0, 1.0)])

    def _Observation(self):
        measured = self._measured.Eval(self._simulator.get_context())
        return np.clip(np.concatenate([measured, self._command]),
                       self.observation_space.low,
                       self.observation_space.high).astype(np.float32)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        options = options or {}
        randomised = self._DrawEpisode(options)
        diagram, plant = self._loop.diagram, self._loop.plant
        context = diagram.CreateDefaultContext()
        diagram.SetRandomContext(context, RandomGenerator(
            int(self.np_random.integers(0, 2 ** 31 - 1))))
        plant_context = plant.GetMyMutableContextFromRoot(context)
        heading = self.np_random.uniform(-np.pi, np.pi)
        plant.SetFreeBodyPose(plant_context, self._loop.base,
                              StartPose(self.params, heading))
        caster = self.np_random.uniform(-np.pi, np.pi)
        plant.GetJointByName("caster_swivel_joint").set_angle(plant_context, caster)
        self._input.FixValue(context, np.zeros(2))
        self._simulator.reset_context(context)
        self._simulator.Initialize()
        self._steps = 0
        self._fixed = "command" in options
        if self._fixed:  # an evaluation: one command, held
            self._command = np.asarray(options["command"], float)
        else:
            self._NewCommand()
        return self._Observation(), {"heading": heading, "caster": caster} | randomised

    def step(self, action):
        context = self._simulator.get_mutable_context()
        wheel_speeds = WHEEL_SPEED * np.clip(np.asarray(action, float), -1.0, 1.0)
        self._input.FixValue(context, wheel_speeds)
        try:
            self._simulator.AdvanceTo(context.get_time() + self.params.control_period)
        except RuntimeError as e:
            return (np.zeros(4, np.float32), 0.0, True, False,
                    {"failure": f"simulator failed at t = {context.get_time():.3f} s: "
                                f"{e}"})
        observation = self._Observation()
        reward = float(GaussianMixtureReward(observation[0] - self._command[0],
                                             observation[1] - self._command[1]))
        self._steps += 1
        if not self._fixed and self._steps % self._command_every == 0:
            self._NewCommand()
            observation = self._Observation()
        truncated = self._steps >= self._episode_steps
        true = self._loop.diagram.GetOutputPort("velocity").Eval(
            self._simulator.get_context())
        return observation, reward, False, truncated, {"velocity": true.copy()}
