"""Fields of the scenario's dataclasses with their unit and range, and the walk
that checks them (`CheckFields`), naming the field: ``impedance.stiffness[2]
must be >= 0, got -5``."""

import dataclasses
import math
from dataclasses import field

from drakeloop.errors import ScenarioError


def Field(default, *, unit="", minimum=None, length=None, positive=False,
          unbounded=False):
    """A dataclass field whose numbers must be finite (or +inf if `unbounded`:
    "no limit"), >= `minimum` (or > 0 if `positive`), and, for a list, `length`
    long."""
    metadata = dict(unit=unit, minimum=minimum, length=length, positive=positive,
                    unbounded=unbounded)
    if isinstance(default, list):
        return field(default_factory=lambda: list(default), metadata=metadata)
    return field(default=default, metadata=metadata)


def _Check(value, name, metadata):
    if isinstance(value, bool):
        return
    if isinstance(value, (list, tuple)):
        length = metadata.get("length")
        if length is not None and len(value) != length:
            raise ScenarioError(
                f"{name} must have {length} entries, got {len(value)}")
        for i, item in enumerate(value):
            if dataclasses.is_dataclass(item):
                CheckFields(item, f"{name}[{i}].")
            else:
                _Check(item, f"{name}[{i}]", metadata)
        return
    if isinstance(value, dict):
        for key, item in value.items():
            _Check(item, f"{name}.{key}", metadata)
        return
    if not isinstance(value, (int, float)):
        return
    if not math.isfinite(value) and not (metadata.get("unbounded") and value == math.inf):
        raise ScenarioError(f"{name} must be a finite number, got {value}")
    minimum = metadata.get("minimum")
    if minimum is not None and value < minimum:
        raise ScenarioError(f"{name} must be >= {minimum:g}, got {value:g}")
    if metadata.get("positive") and value <= 0:
        raise ScenarioError(f"{name} must be > 0, got {value:g}")


def CheckFields(obj, prefix=""):
    """Checks every number of the dataclass `obj` and of those inside it."""
    for f in dataclasses.fields(obj):
        value = getattr(obj, f.name)
        if dataclasses.is_dataclass(value):
            CheckFields(value, f"{prefix}{f.name}.")
        else:
            _Check(value, f"{prefix}{f.name}", f.metadata)
