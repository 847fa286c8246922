"""The builder state effects are added through (shared by the diagrams that take
effects)."""

from pydrake.multibody.tree import JointActuatorIndex

from drakeloop.errors import ScenarioError


class EffectParts:
    """What an effect's `ModifyPlant` and `Insert` hooks see while a diagram is
    built: the builder, the plant and where to connect what they add."""

    def __init__(self, builder, plant, model_instance, period):
        self.builder = builder
        self.plant = plant
        self.model_instance = model_instance
        self.period = period
        self.rotors: dict[str, tuple[str, str]] = {}  # joint → (body, rotor joint)
        self.payloads: set[str] = set()  # bodies effects add as payloads (not the robot's)
        self.forces = []
        self.offsets = []
        self.stages: dict[str, list] = {}

    def TakeRotorInertia(self, joint_name: str) -> float:
        """The joint's reflected rotor inertia (kg·m²), which it then loses: a
        rotor body added by a transmission effect carries it instead."""
        for i in range(self.plant.num_actuators()):
            actuator = self.plant.get_joint_actuator(JointActuatorIndex(i))
            if actuator.joint().name() == joint_name:
                armature = (actuator.default_rotor_inertia()
                            * actuator.default_gear_ratio() ** 2)
                actuator.set_default_rotor_inertia(0.0)
                if armature > 0:
                    return armature
        raise ScenarioError(
            f"effects: joint '{joint_name}' has no rotor inertia in its URDF "
            "(drake:rotor_inertia, drake:gear_ratio); a transmission effect "
            "needs it")

    def AddGeneralizedForce(self, port):
        self.forces.append(port)

    def AddMeasurementOffset(self, port):
        self.offsets.append(port)

    def AddActuatorStage(self, joint, input_port, output_port):
        self.stages.setdefault(joint, []).append((input_port, output_port))
