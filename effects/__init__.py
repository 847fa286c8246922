"""The library of candidate effects the gap workflow tries (DESIGN.md rule 4).

`EFFECTS` maps each name to its class. A new effect (the crawler's
`tether_force`, `wheel_slip`) is a subclass of `Effect` passed to `RegisterEffect`;
the workflow then tries it with the others without changes.
"""

from drakeloop.effects.actuator import (
    ActuatorDelay,
    ActuatorLag,
    EffortSaturation,
)
from drakeloop.effects.base import Effect, Parameter, Unit
from drakeloop.effects.friction import (
    CoulombFriction,
    StribeckFriction,
    ViscousFriction,
)
from drakeloop.effects.inertial import PayloadMass
from drakeloop.effects.mobile import MOBILE_EFFECTS
from drakeloop.effects.offsets import EffortOffset, SensorBias
from drakeloop.effects.transmission import Backlash, JointElasticity
from drakeloop.errors import InputError

EFFECTS: dict[str, type[Effect]] = {}


def RegisterEffect(cls: type[Effect]) -> type[Effect]:
    if cls.name in EFFECTS and EFFECTS[cls.name] is not cls:
        raise InputError(f"an effect named '{cls.name}' is already registered")
    EFFECTS[cls.name] = cls
    return cls


for _cls in (CoulombFriction, ViscousFriction, StribeckFriction, EffortOffset,
             Backlash, ActuatorDelay, ActuatorLag, EffortSaturation, PayloadMass,
             SensorBias, JointElasticity, *MOBILE_EFFECTS):
    RegisterEffect(_cls)


def MakeEffect(name: str, target: str) -> Effect:
    if name not in EFFECTS:
        raise InputError(f"unknown effect '{name}'; known: {sorted(EFFECTS)}")
    return EFFECTS[name](target)


__all__ = ["EFFECTS", "Effect", "MakeEffect", "Parameter", "RegisterEffect", "Unit"]
