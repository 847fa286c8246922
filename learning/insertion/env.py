"""Peg-in-hole insertion as a gymnasium environment: a residual policy corrects
the nominal insertion's reference (cobot thesis, chapter 4: a policy shapes the
reference the impedance controller tracks), on `diagrams.insertion.insertion_loop`.

Every `CONTROL_PERIOD` (0.1 s, 10 Hz) the action a ∈ [−1, 1]³ moves the
correction of the reference position (the thesis' actions are velocities:
"the integral nature of the action") by a·`CORRECTION_SPEED`·period, the
correction held within ±`CORRECTION_LIMIT` per axis. Observation (12,), each in
[−1, 1] (float32, clipped): the tip's and the reference's position about
the believed hole's top (cm), the interaction force (per 20 N), the correction
(per its limit); `systems.controllers.insertion_observation`, which the policy
in a diagram shares. With `variable_impedance` (variable-impedance actions,
as robosuite's OSC has them) a ∈ [−1, 1]⁶: its last three move the exponent
of the translational stiffness' factor (×½ to ×2, the damping ratio kept),
which the observation (15,) ends with.

Reward, from the thesis' eq. 4.2–4.4 and Table 4.1 (its rotation-reference
term has no counterpart: the policy does not turn the peg): −1 per step; −5 per
step without contact (interaction force under `impedance.contact_on_force`);
+1·r_goal + 1·r_xy, r = 1 − distance / its largest (the tip to the true goal,
the hole's axis `success_depth` below the top: against the start's distance;
in the plane, against `XY_SCALE`), at least 0; at the end +500 on success or
−500 on failure, less the episode's mean interaction force (N) times
`force_penalty` (the thesis' "penalty proportional to the average force", weight
1 in its eq. 4.4) and its peak (N, the largest mean over the scenario's
`force_window`, as `insertion eval` reports it) times `peak_force_penalty`
(ours, 0 by default: the mean barely sees the landing's short peak); with
`scale_penalties` both weights are also multiplied by the curriculum factor k
of the episode's reset, as the ANYmal slides' curriculum
keeps the constraints small early on ("constraints on torque and joint speed
are initially small, increasing in the second half"): the force is the task's
constraint, the other terms are the task. Success as `RunInsertion`'s (at
depth, force under `force_limit`); failure: the tip `FAIL_RADIUS` from the goal
(terminated) or the scenario's duration (truncated, with the −500).

Domain randomisation: the scenario's `randomise` (insertion.yaml: the hole
±2 mm, the fixture's stiffness ±30 %, its friction, the peg's mass ±15 % and
centre of mass ±2 cm) drawn at each reset, the
loop rebuilt (0.3 s); `info["randomised"]` holds the values. A step's info:
`success`, the tip's position `tip` (m), the interaction force's norm `force`,
the episode's peak so far `peak_force` (N, the largest mean over the scenario's
`force_window`) and `step_peak_force` (N, the largest at one plant step;
`insertion_loop.PeakForce`), `time`, and with variable impedance
`stiffness_scale` (3,), the factor on x, y, z.
"""

import gymnasium as gym
import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import EventStatus

from drakeloop.assets import FindAsset
from drakeloop.diagrams.contact.contact_station import ROBOTS
from drakeloop.diagrams.contact.impedance_loop import ApplyEffects
from drakeloop.diagrams.insertion.hole_fixture import BelievedTop
from drakeloop.diagrams.insertion.insertion_loop import Inserted, MakeInsertionLoop, PeakForce
from drakeloop.diagrams.scenario import LoadScenario
from drakeloop.errors import InputError
from drakeloop.learning.common.randomised_episodes import RandomisedEpisodes
from drakeloop.systems.arm_kinematics import ArmKinematics
from drakeloop.systems.controllers.insertion_observation import (
    CONTROL_PERIOD,
    CORRECTION_LIMIT,
    CORRECTION_SPEED,
    STIFFNESS_INCREMENT,
    Observe,
    StiffnessScale,
)

ENV_ID = "drakeloop/PegInsertion-v0"
XY_SCALE = 0.005  # m
FAIL_RADIUS = 0.05  # m
REWARD = dict(step=-1.0, no_contact=-5.0, goal=1.0, xy=1.0, success=500.0,
              fail=-500.0, force=1.0, peak_force=0.0)  # per N of the mean, the peak


def PenaltyWeight(name: str, weight) -> float:
    """`weight` as a float, else an InputError naming `name`: a penalty's weight
    (per N) is a finite number >= 0."""
    if not (np.isfinite(weight) and weight >= 0.0):
        raise InputError(f"{name} must be a finite number >= 0, got {weight!r}")
    return float(weight)


class InsertionEnv(RandomisedEpisodes, gym.Env):
    metadata = {"render_modes": []}

    def __init__(self, scenario="insertion", randomise=None, curriculum=1.0, *,
                 curriculum_exempt=(), variable_impedance=False,
                 force_penalty=REWARD["force"], peak_force_penalty=REWARD["peak_force"],
                 scale_penalties=False, setup=None, meshcat=None):
        """`scenario`: a name or file; `setup`: instead of its setup (e.g. one
        episode's draw, to run again); `randomise`: instead of its randomisation
        ({}: none); `curriculum_exempt`: randomise paths the curriculum leaves at
        their full range; `variable_impedance`: the action moves the
        stiffness too; `force_penalty`, `peak_force_penalty`: the end's weights
        on the mean and the peak force (per N); `scale_penalties`: those weights
        times the curriculum factor;
        `meshcat`: the scene drawn there."""
        self.force_penalty = PenaltyWeight("force_penalty", force_penalty)
        self.peak_force_penalty = PenaltyWeight("peak_force_penalty", peak_force_penalty)
        self.scale_penalties = bool(scale_penalties)
        loaded = LoadScenario(scenario)
        setup = loaded.setup if setup is None else setup
        self._InitRandomisation(setup, loaded.randomise if randomise is None
                                else randomise, curriculum, curriculum_exempt)
        robot = ROBOTS[setup.robot]
        self._kinematics = ArmKinematics(FindAsset(robot.urdf), robot.tool_frame)
        self._meshcat = meshcat
        self.variable_impedance = bool(variable_impedance)
        self._Build(setup)
        self.observation_space, self.action_space = self.Spaces(variable_impedance)

    @staticmethod
    def Spaces(variable_impedance=False):
        """(observation, action) spaces, without building an environment."""
        extra = 3 if variable_impedance else 0
        return (gym.spaces.Box(-1.0, 1.0, (12 + extra,), dtype=np.float32),
                gym.spaces.Box(-1.0, 1.0, (3 + extra,), dtype=np.float32))

    def _Build(self, setup):
        self.setup = setup
        self._loop = MakeInsertionLoop(setup, residual=True, meshcat=self._meshcat,
                                       variable_impedance=self.variable_impedance)
        self._simulator = Simulator(self._loop)
        self._simulator.set_monitor(self._TrackPeakForce)
        self._correction_port = self._loop.GetInputPort("pose_correction")
        self._stiffness_port = (self._loop.GetInputPort("stiffness_scale")
                                if self.variable_impedance else None)
        self._state = self._loop.GetOutputPort("state")
        self._force = self._loop.GetOutputPort("interaction_wrench")
        self._reference = self._loop.GetOutputPort("desired_pose")
        hole = setup.hole
        self._top = BelievedTop(setup)
        self._goal = np.array([self._top[0] + hole.offset_x, self._top[1] + hole.offset_y,
                               self._top[2] - setup.success_depth])

    def _TrackPeakForce(self, context):
        """The episode's peak interaction force, fed at every plant step."""
        self._peak.Add(context.get_time(), float(np.linalg.norm(
            self._force.Eval(context)[:3])))
        return EventStatus.Succeeded()

    def _Measure(self):
        context = self._simulator.get_context()
        n = self._kinematics.n
        x = self._state.Eval(context)
        tip = self._kinematics.ToolState(x[:n], x[n:]).p_WF
        force = self._force.Eval(context)[:3]
        return tip, force, self._reference.Eval(context)[:3]

    def _Observation(self, tip, force, reference):
        return Observe(tip, reference, force, self._correction, self._top,
                       self._exponent if self.variable_impedance else None)

    def _SetCommand(self, context):
        """The correction (and the stiffness' factor) into the loop's inputs."""
        self._correction_port.FixValue(context, self._correction)
        if self.variable_impedance:
            self._stiffness_port.FixValue(context, StiffnessScale(self._exponent))

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        randomised = self._DrawEpisode(options or {})
        self._penalty_scale = self.curriculum if self.scale_penalties else 1.0
        context = self._loop.CreateDefaultContext()
        ApplyEffects(self._loop, context)
        self._correction, self._exponent = np.zeros(3), np.zeros(3)
        self._SetCommand(context)
        self._force_sum, self._steps, self._peak = 0.0, 0, PeakForce(self.setup)
        self._simulator.reset_context(context)
        self._simulator.Initialize()
        tip, force, reference = self._Measure()
        self._start_distance = np.linalg.norm(tip - self._goal)
        return self._Observation(tip, force, reference), randomised

    def step(self, action):
        context = self._simulator.get_mutable_context()
        action = np.clip(np.asarray(action, float), -1.0, 1.0)
        self._correction = np.clip(
            self._correction + action[:3] * (CORRECTION_SPEED * CONTROL_PERIOD),
            -CORRECTION_LIMIT, CORRECTION_LIMIT)
        if self.variable_impedance:
            self._exponent = np.clip(
                self._exponent + STIFFNESS_INCREMENT * action[3:], -1.0, 1.0)
        self._SetCommand(context)
        self._simulator.AdvanceTo(context.get_time() + CONTROL_PERIOD)
        tip, force, reference = self._Measure()
        magnitude = float(np.linalg.norm(force))
        self._force_sum += magnitude
        self._steps += 1
        setup = self.setup
        distance = np.linalg.norm(tip - self._goal)
        reward = (REWARD["step"]
                  + (REWARD["no_contact"] if magnitude < setup.impedance.contact_on_force
                     else 0.0)
                  + REWARD["goal"] * max(0.0, 1.0 - distance / self._start_distance)
                  + REWARD["xy"] * max(0.0, 1.0 - np.linalg.norm(
                      (tip - self._goal)[:2]) / XY_SCALE))
        success = Inserted(setup, self._top[2], tip, magnitude)
        failed = distance > FAIL_RADIUS
        truncated = not (success or failed) and (
            context.get_time() >= setup.duration - 1e-9)
        if success or failed or truncated:
            reward += (REWARD["success"] if success else REWARD["fail"]) \
                - self._penalty_scale * (self.force_penalty * self._force_sum / self._steps
                                         + self.peak_force_penalty * self._peak.peak)
        info = dict(success=success, tip=tip, force=magnitude, peak_force=self._peak.peak,
                    step_peak_force=self._peak.step_peak, time=context.get_time())
        if self.variable_impedance:
            info["stiffness_scale"] = StiffnessScale(self._exponent)[:3]
        return (self._Observation(tip, force, reference), float(reward),
                bool(success or failed), bool(truncated), info)
