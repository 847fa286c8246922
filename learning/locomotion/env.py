"""ANYmal C walking to a velocity command, as a gymnasium environment
(`drakeloop/AnymalLocomotion-v0`), after Hwangbo et al. 2019 (the ANYmal
actuator-net slides, `../shared/seeds/`): a thin wrapper of our own around the
Drake diagram of `diagrams.quadruped.quadruped_station`.

Observation: `LocomotionObservation`'s 108 numbers (base attitude and
velocities, joints, the last three position errors and actions, the command),
and with the station's gait (`trot`, the default) its phase (110).
Action: 12 joint position targets about the standing pose (and the gait's
offsets), in [−1, 1] × `action_scale`, held for the station's control period (5 ms, 200 Hz). It
reaches the drives one plant step (2.5 ms) after the observation it answers,
as it does in `diagrams.quadruped.locomotion_policy_loop`, where the policy's
update and the plant's step at one instant are simultaneous (the policy's
computing time); the two walk alike to round-off.

Reward, per step (each term a rate per second × the control period), clipped
at zero (legged_gym's `only_positive_rewards`: with costs above the tracking
reward, a fall would end a losing episode early, and falling would pay):

    max(0, 1.0·exp(−|v_cmd − v_B,xy|² / 0.25) + 0.5·exp(−(ω_cmd − ω_z)² / 0.25)
           − k_c·[2e-5·|τ|² + 5e-4·|q̇|² + 0.5·Σ_stance |v_foot,xy|
                  + 10·Σ_swing (z_foot − 0.08)²·|v_foot,xy| + 0.01·|a − a_prev|²
                  + 2·v_z² + 0.05·|ω_xy|²])

command tracking of the base's linear and angular velocity (in its frame),
and the slides' costs on torque, joint speed, foot slip (feet within 1 cm of
the ground), foot clearance (the swing feet at 8 cm) and action smoothness,
with two of ours on the base's bounce and roll (legged_gym's), scaled by the
curriculum factor k_c (`curriculum`; set it each iteration from
`learning.common.curriculum.Curriculum`: k₀ 0.3, k_d 0.997, the slides').

Each reset draws a machine (`DrawMachine`: link masses ±15 %, centres of mass
±2 cm, joint origins ±2 cm, the scenario's spreads), a heading, and the first
command (forward speed in [−0.5, 1.5] m/s, lateral in [±0.5] m/s, yaw rate
in [±1] rad/s; a new one every `command_every` steps). A fall (the base below
0.25 m, or tilted past 60°) terminates; a simulator failure too, with the
reason in `info["failure"]`. Truncated after `episode_steps` (2000: 10 s).
`reset(options={"command": [v_x, v_y, ω]})` holds one command (evaluation).

`meshcat`: a Meshcat the robot is drawn in (`MakeQuadrupedLoop`).

Not `pydrake.gym.DrakeGymEnv`: it never calls `info_handler` and reports a
solver failure as truncation (DESIGN.md).
"""

import dataclasses
import math

import gymnasium as gym
import numpy as np
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.systems.analysis import Simulator

from drakeloop.diagrams.quadruped.quadruped_station import (
    FOOT_CENTRE,
    FOOT_RADIUS,
    DrawMachine,
    MakeQuadrupedLoop,
    QuadrupedStation,
    StartSensing,
)
from drakeloop.diagrams.scenario import LoadScenario
from drakeloop.errors import InputError
from drakeloop.systems.sensors.locomotion_observation import ObservationSize

COMMAND_LOW = np.array([-0.5, -0.5, -1.0])  # m/s, m/s, rad/s
COMMAND_HIGH = np.array([1.5, 0.5, 1.0])
OBSERVATION_BOUND = 100.0  # every entry is O(1) (LocomotionObservation's scales)
FALL_HEIGHT = 0.25  # m, the base's origin
FALL_TILT = 0.5  # the base's z axis's upward component below this (60°)
CLEARANCE = 0.08  # m, the swing feet's target height
STANCE = 0.01  # m above its radius: a foot within this of the ground stands
# Each cost's weight, per second (see the module's docstring).
# The smoothness weight is per step change of the action at 200 Hz: 1.0 / T
# (the slides' form with a weight of 0.005) cost 0.97 a step at the initial
# exploration, 60 times the tracking rewards, and PPO only shrank its noise.
COSTS = dict(torque=2e-5, joint_speed=5e-4, foot_slip=0.5, foot_clearance=10.0,
             smoothness=0.01, bounce=2.0, roll=0.05)


class AnymalLocomotionEnv(gym.Env):
    metadata = {"render_modes": []}

    def __init__(self, setup: QuadrupedStation | None = None, actuator: str | None = None,
                 actuator_model: str | None = None, episode_steps=2000,
                 command_every=1000, curriculum=1.0, randomise=True, meshcat=None):
        setup = LoadScenario("anymal").setup if setup is None else setup
        if actuator is not None:
            setup = dataclasses.replace(setup, actuator=actuator)
        if actuator_model is not None:
            setup = dataclasses.replace(setup, actuator_model=str(actuator_model))
        if episode_steps < 1 or command_every < 1:
            raise InputError(f"episode_steps ({episode_steps}) and command_every "
                             f"({command_every}) must be >= 1")
        self.setup, self.curriculum, self.randomise = setup, float(curriculum), randomise
        self._episode_steps, self._command_every = episode_steps, command_every
        self._loop = loop = MakeQuadrupedLoop(setup, meshcat)
        self._simulator = Simulator(loop.diagram)
        self._dt = setup.control_period
        self._plant_steps = round(setup.control_period / setup.time_step)  # per step
        n = len(loop.joints)
        self._q = np.array([j.position_start() for j in loop.joints])
        self._v_index = np.array([j.velocity_start() for j in loop.joints])
        self.observation_space = gym.spaces.Box(-OBSERVATION_BOUND, OBSERVATION_BOUND,
                                                (ObservationSize(n, setup.gait != "none"),),
                                                dtype=np.float32)
        self.action_space = gym.spaces.Box(-1.0, 1.0, (n,), dtype=np.float32)
        diagram = loop.diagram
        self._action_port, self._command_port = (diagram.GetInputPort("action"),
                                                 diagram.GetInputPort("command"))
        self._observation_port = diagram.GetOutputPort("observation")
        self._effort_port = diagram.GetOutputPort("effort")

    @property
    def loop(self):
        return self._loop

    def _Context(self):
        return self._simulator.get_mutable_context()

    def _PlantContext(self):
        return self._loop.plant.GetMyMutableContextFromRoot(self._Context())

    def _NewCommand(self):
        self.command = self.np_random.uniform(COMMAND_LOW, COMMAND_HIGH)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        options = options or {}
        self.curriculum = float(options.get("curriculum", self.curriculum))
        loop, plant = self._loop, self._loop.plant
        context = loop.diagram.CreateDefaultContext()
        plant_context = plant.GetMyMutableContextFromRoot(context)
        machine = (DrawMachine(loop, self.setup, plant_context, self.np_random)
                   if self.randomise else {})
        heading = float(self.np_random.uniform(-np.pi, np.pi))
        plant.SetFreeBodyPose(plant_context, loop.base, RigidTransform(
            RollPitchYaw(0.0, 0.0, heading), [0.0, 0.0, self.setup.start_height]))
        q = plant.GetPositions(plant_context)
        q[self._q] += self.np_random.uniform(-0.05, 0.05, len(self._q))
        plant.SetPositions(plant_context, q)
        StartSensing(loop, context)
        self._fixed = "command" in options
        if self._fixed:
            self.command = np.asarray(options["command"], float)
            if self.command.shape != (3,):
                raise InputError(f"reset command: 3 numbers [v_x, v_y, ω], got "
                                 f"{options['command']!r}")
        else:
            self._NewCommand()
        self._action = np.zeros(len(self._q))
        self._action_port.FixValue(context, self._action)
        self._command_port.FixValue(context, self.command)
        self._simulator.reset_context(context)
        self._simulator.Initialize()
        self._steps = 0
        return self._Observation(), {"heading": heading, "machine": machine}

    def _Observation(self):
        return np.clip(self._observation_port.Eval(self._simulator.get_context()),
                       -OBSERVATION_BOUND, OBSERVATION_BOUND).astype(np.float32)

    def step(self, action):
        action = np.clip(np.asarray(action, float), -1.0, 1.0)
        context = self._Context()
        # The times as Drake computes the plant's steps (a whole number × the
        # step), not sums: the action must change just before the step it
        # drives, to the bit.
        h, r = self.setup.time_step, self._plant_steps
        try:
            self._simulator.AdvanceTo((self._steps * r + 1) * h)
            self._action_port.FixValue(context, action)
            self._simulator.AdvanceTo((self._steps + 1) * r * h)
        except RuntimeError as e:
            return (np.zeros(self.observation_space.shape, np.float32), 0.0, True, False,
                    {"failure": f"simulator failed at t = {context.get_time():.3f} s: {e}"})
        reward, terms, fallen = self._Reward(action)
        self._action = action
        self._steps += 1
        if not self._fixed and self._steps % self._command_every == 0:
            self._NewCommand()
            self._command_port.FixValue(context, self.command)
        info = terms
        truncated = self._steps >= self._episode_steps and not fallen
        return self._Observation(), reward, fallen, truncated, info

    def _Reward(self, action):
        plant, plant_context = self._loop.plant, self._PlantContext()
        X = plant.EvalBodyPoseInWorld(plant_context, self._loop.base)
        V = plant.EvalBodySpatialVelocityInWorld(plant_context, self._loop.base)
        R = X.rotation().matrix()
        v_B, w_B = R.T @ V.translational(), R.T @ V.rotational()
        fallen = bool(X.translation()[2] < FALL_HEIGHT or R[2, 2] < FALL_TILT)
        tau = self._effort_port.Eval(self._simulator.get_context())
        qdot = plant.GetVelocities(plant_context)[self._v_index]
        slip = clearance = 0.0
        for foot in self._loop.feet:
            # The sphere's lowest point (its centre is 2.25 cm off the frame's).
            X_WF = plant.EvalBodyPoseInWorld(plant_context, foot).GetAsMatrix34()
            z = X_WF[2, 3] + X_WF[2, :3] @ FOOT_CENTRE - FOOT_RADIUS
            v_x, v_y, _ = plant.EvalBodySpatialVelocityInWorld(
                plant_context, foot).translational()
            speed = math.hypot(v_x, v_y)
            if z < STANCE:
                slip += speed
            else:
                clearance += (z - CLEARANCE) ** 2 * speed
        tracking = np.exp(-np.sum((self.command[:2] - v_B[:2]) ** 2) / 0.25)
        turning = np.exp(-(self.command[2] - w_B[2]) ** 2 / 0.25)
        costs = dict(torque=tau @ tau, joint_speed=qdot @ qdot, foot_slip=slip,
                     foot_clearance=clearance,
                     smoothness=np.sum((action - self._action) ** 2),
                     bounce=v_B[2] ** 2, roll=w_B[0] ** 2 + w_B[1] ** 2)
        cost = sum(COSTS[k] * value for k, value in costs.items())
        # Clipped at zero (legged_gym's only_positive_rewards): a step that costs
        # more than it tracks would make ending the episode, by falling, pay.
        reward = self._dt * max(tracking + 0.5 * turning - self.curriculum * cost, 0.0)
        terms = dict(velocity=np.array([v_B[0], v_B[1], w_B[2]]), command=self.command.copy(),
                     torque=tau.copy(), power=float(np.sum(np.maximum(tau * qdot, 0.0))),
                     fallen=fallen)
        return float(reward), terms, fallen
