"""The library of candidate effects the gap workflow tries (DESIGN.md rule 4).

`EFFECTS` maps each name to its class. A new effect (the crawler's
`tether_force`, `wheel_slip`) is a subclass of `Effect` passed to `RegisterEffect`;
the workflow then tries it with the others without changes.
"""

import math

from drakeloop.effects.actuator import (
    ActuatorDelay,
    ActuatorLag,
    EffortSaturation,
)
from drakeloop.effects.base import Effect, Parameter, Unit
from drakeloop.effects.drive import (
    EffortScale,
    LoadDependentFriction,
    RotorInertia,
    TorqueRipple,
)
from drakeloop.effects.friction import (
    CoulombFriction,
    StribeckFriction,
    ViscousFriction,
)
from drakeloop.effects.inertial import (
    GravityError,
    InertialError,
    MassModelError,
    MassScale,
    PayloadMass,
)
from drakeloop.effects.mobile import MOBILE_EFFECTS
from drakeloop.effects.offsets import EffortOffset, SensorBias
from drakeloop.effects.transmission import Backlash, JointElasticity
from drakeloop.errors import DidYouMean, InputError

EFFECTS: dict[str, type[Effect]] = {}


def RegisterEffect(cls: type[Effect]) -> type[Effect]:
    if cls.name in EFFECTS and EFFECTS[cls.name] is not cls:
        raise InputError(f"an effect named '{cls.name}' is already registered")
    EFFECTS[cls.name] = cls
    return cls


for _cls in (CoulombFriction, ViscousFriction, StribeckFriction, EffortOffset,
             Backlash, ActuatorDelay, ActuatorLag, EffortSaturation, PayloadMass,
             SensorBias, JointElasticity, GravityError, InertialError, MassModelError,
             RotorInertia, EffortScale, MassScale, LoadDependentFriction, TorqueRipple,
             *MOBILE_EFFECTS):
    RegisterEffect(_cls)


def EffectClass(name: str) -> type[Effect]:
    if name not in EFFECTS:
        raise InputError(f"unknown effect '{name}'{DidYouMean(name, EFFECTS)}; "
                         f"known: {sorted(EFFECTS)}")
    return EFFECTS[name]


def MakeEffect(name: str, target: str) -> Effect:
    return EffectClass(name)(target)


def CheckEffectValues(name: str, values: dict, target: str = "") -> None:
    """Refuses values of the effect `name` on `target` that it cannot take: an
    unknown effect, a parameter missing (one without a default), unknown, not finite, or
    negative where the parameter cannot be (its lower bound is >= 0). Messages
    name the parameter."""
    cls = EffectClass(name)
    parameters = cls.ParametersOf(target)
    names = [p.name for p in parameters]
    for key in values:
        if key not in names:
            raise InputError(f"parameters: '{key}' is not a parameter of {name}"
                             f"{DidYouMean(key, names)}; its parameters: {names}")
    for p in parameters:
        if p.name not in values and p.default is not None:
            continue
        if p.name not in values:
            raise InputError(f"parameters: {name} needs '{p.name}' ({p.unit})")
        value = values[p.name]
        if not isinstance(value, (int, float)) or isinstance(value, bool) or \
                not math.isfinite(value):
            raise InputError(f"parameters.{p.name} must be a finite number, got "
                             f"{value!r}")
        if p.lower >= 0 and value < 0:
            raise InputError(f"parameters.{p.name} of {name} must be >= 0, got "
                             f"{value:g}")


__all__ = ["EFFECTS", "CheckEffectValues", "Effect", "EffectClass", "MakeEffect",
           "Parameter", "RegisterEffect", "Unit"]
