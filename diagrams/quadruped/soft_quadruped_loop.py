"""The PneuNet soft quadruped (`assets/soft_quadruped`) behind its eight valves,
as a Drake diagram (MBRL walking seed, sections 2.2–2.3).

    valve (8) ─► chambers (fill/vent lags) ─► play hysteresis ─► MatrixGain ─► plant
                      │ pressure                                (12 torques)   │
    observation ◄─ Multiplexer ◄── [pressure (8), orientation (4), planar (4)] ◄─┘

Each leg has two chambers, a and b (valves 2i and 2i+1 for leg i in `LEGS`).
Both bend the leg down (torque at both bend joints ∝ p_a + p_b); their
difference sweeps it sideways (torque at the root ∝ p_a − p_b), as one inflated
chamber twists the real leg. The joints' torsional springs come from the
scenario; the feet and the torso's pads touch the ground with Coulomb friction.
"""

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from pydrake.geometry import HalfSpace
from pydrake.math import RigidTransform
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import (
    AddMultibodyPlant,
    CoulombFriction,
    MultibodyPlantConfig,
)
from pydrake.multibody.tree import RevoluteSpring
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import MatrixGain, Multiplexer

from drakeloop.assets import FindAsset
from drakeloop.diagrams.scenario_fields import CheckFields, Field
from drakeloop.errors import ScenarioError
from drakeloop.systems.actuators.pneumatic_chambers import PneumaticChambers
from drakeloop.systems.effects.play_hysteresis import PlayHysteresis
from drakeloop.systems.sensors.torso_tracker import TorsoTracker

LEGS = ("front_left", "back_left", "back_right", "front_right")
VALVES = 8
OBSERVATION_SIZE = 16  # pressures (kPa), quaternion [w, x, y, z], [x, y, ẋ, ẏ] (m, m/s)
START_HEIGHT = 0.004  # m: the torso's origin when its pads and feet touch the ground
# The chambers whose sweep moves each leg's foot backwards (a of the left legs, b
# of the right ones: see ChamberTorques), so that a loaded foot pushes the torso
# forwards.
PUSH_CHAMBERS = {"front_left": 0, "back_left": 2, "back_right": 5, "front_right": 7}


def _Pattern(*legs):
    pattern = np.zeros(VALVES)
    pattern[[PUSH_CHAMBERS[leg] for leg in legs]] = 1.0
    return pattern


# The open-loop benchmark gait, ours: the seed re-implemented Stokes et al.'s
# timing-based sequence without printing it, so this is a diagonal one of the
# same kind, one pattern per 0.35 s step: front-left with back-right pushing,
# all released, front-right with back-left, all released.
BENCHMARK_GAIT = np.array([_Pattern("front_left", "back_right"), _Pattern(),
                           _Pattern("front_right", "back_left"), _Pattern()])


@dataclass
class SoftQuadrupedStation:
    """The soft quadruped on flat ground: one kind of scenario
    (`diagrams.scenario`, YAML tag `!SoftQuadrupedStation`). The numbers'
    sources and assumptions are in `assets/soft_quadruped/README.md`."""

    supply_pressure: float = Field(40.0, unit="kPa", positive=True)  # seed 2.2.1
    fill_time_constant: float = Field(0.08, unit="s", positive=True)
    vent_time_constant: float = Field(0.12, unit="s", positive=True)
    pwm_period: float = Field(1.0 / 15.0, unit="s", positive=True)  # seed 2.4.2
    hysteresis: float = Field(4.0, unit="kPa", minimum=0.0)
    bend_torque: float = Field(3e-4, unit="N·m/kPa", minimum=0.0)  # per chamber, per joint
    sweep_torque: float = Field(1.5e-4, unit="N·m/kPa", minimum=0.0)
    bend_stiffness: float = Field(0.04, unit="N·m/rad", positive=True)
    sweep_stiffness: float = Field(0.02, unit="N·m/rad", positive=True)
    friction: float = Field(0.9, minimum=0.0)  # silicone on the floor
    control_period: float = Field(0.35, unit="s", positive=True)  # seed 3.1.1
    # 5 ms: the trot gait walks 83 mm in 14 s against 90 mm at 2 ms, 2.5× faster
    time_step: float = Field(0.005, unit="s", positive=True)


def ValidateSoftQuadrupedStation(params: SoftQuadrupedStation) -> None:
    """Raises `ScenarioError` naming the first bad field."""
    CheckFields(params)
    if params.time_step > params.control_period:
        raise ScenarioError(f"time_step ({params.time_step} s) must be <= "
                            f"control_period ({params.control_period} s)")


class SoftQuadrupedLoop(NamedTuple):
    diagram: Diagram
    plant: object
    torso: object  # the torso body


def ChamberTorques(plant, model, params) -> np.ndarray:
    """The (actuators × 8) map from the chambers' pressures (kPa) to the joints'
    torques (N·m), in the order of the plant's actuation input."""
    B = np.zeros((plant.num_actuated_dofs(), VALVES))
    for leg_index, leg in enumerate(LEGS):
        a, b = 2 * leg_index, 2 * leg_index + 1
        for joint, gains in ((f"{leg}_sweep", (params.sweep_torque, -params.sweep_torque)),
                             (f"{leg}_bend_inner", (params.bend_torque,) * 2),
                             (f"{leg}_bend_outer", (params.bend_torque,) * 2)):
            actuator = plant.GetJointActuatorByName(f"{joint}_chambers", model)
            row = actuator.input_start()
            B[row, a], B[row, b] = gains
    return B


def MakeSoftQuadrupedLoop(params: SoftQuadrupedStation = SoftQuadrupedStation()
                          ) -> SoftQuadrupedLoop:
    """Input `valve` (8 duty cycles in [0, 1]; 0/1 for the binary valves);
    outputs `observation` (16: see OBSERVATION_SIZE), `pressure` (8, kPa),
    `state` (the plant's)."""
    ValidateSoftQuadrupedStation(params)
    builder = DiagramBuilder()
    plant, _ = AddMultibodyPlant(MultibodyPlantConfig(
        time_step=params.time_step, contact_model="point",
        discrete_contact_approximation="sap"), builder)
    (model,) = Parser(plant).AddModels(str(FindAsset("soft_quadruped/soft_quadruped.urdf")))
    plant.RegisterCollisionGeometry(plant.world_body(), RigidTransform(), HalfSpace(),
                                    "ground", CoulombFriction(params.friction,
                                                              params.friction))
    for leg in LEGS:
        plant.AddForceElement(RevoluteSpring(plant.GetJointByName(f"{leg}_sweep", model),
                                             0.0, params.sweep_stiffness))
        for segment in ("inner", "outer"):
            plant.AddForceElement(RevoluteSpring(
                plant.GetJointByName(f"{leg}_bend_{segment}", model), 0.0,
                params.bend_stiffness))
    plant.Finalize()
    torso = plant.GetBodyByName("torso", model)
    plant.SetDefaultFloatingBaseBodyPose(torso, RigidTransform([0.0, 0.0, START_HEIGHT]))

    chambers = builder.AddNamedSystem("chambers", PneumaticChambers(
        VALVES, params.supply_pressure, params.fill_time_constant,
        params.vent_time_constant, params.pwm_period, params.time_step))
    hysteresis = builder.AddNamedSystem("hysteresis", PlayHysteresis(
        VALVES, params.hysteresis, params.time_step))
    torques = builder.AddNamedSystem("chamber_torques",
                                     MatrixGain(ChamberTorques(plant, model, params)))
    builder.Connect(chambers.GetOutputPort("pressure"), hysteresis.GetInputPort("u"))
    builder.Connect(hysteresis.GetOutputPort("y"), torques.get_input_port())
    builder.Connect(torques.get_output_port(), plant.get_actuation_input_port(model))
    builder.ExportInput(chambers.GetInputPort("valve"), "valve")

    tracker = builder.AddNamedSystem("tracker", TorsoTracker(plant, torso.index()))
    builder.Connect(plant.get_body_poses_output_port(), tracker.GetInputPort("body_poses"))
    builder.Connect(plant.get_body_spatial_velocities_output_port(),
                    tracker.GetInputPort("body_spatial_velocities"))
    observation = builder.AddNamedSystem("observation", Multiplexer([VALVES, 4, 4]))
    builder.Connect(chambers.GetOutputPort("pressure"), observation.get_input_port(0))
    builder.Connect(tracker.GetOutputPort("orientation"), observation.get_input_port(1))
    builder.Connect(tracker.GetOutputPort("planar"), observation.get_input_port(2))
    builder.ExportOutput(observation.get_output_port(), "observation")
    builder.ExportOutput(chambers.GetOutputPort("pressure"), "pressure")
    builder.ExportOutput(plant.get_state_output_port(), "state")
    diagram = builder.Build()
    diagram.set_name("soft_quadruped_loop")
    return SoftQuadrupedLoop(diagram, plant, torso)
