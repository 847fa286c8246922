"""Differential-drive scenarios: what the gap workflow's diff-drive mode knows of
a wheeled base (`kind: diff_drive`), loaded from YAML with `yaml_load_typed` (`LoadTyped`).

Positions and headings are in the surface's plane, axes (e1, e2): on a floor x
and y; on the crawler's wall e1 is up (+z) and e2 is −y, so heading 0 climbs.
"""

import math
from dataclasses import dataclass, field
from pathlib import Path

from drakeloop.diagrams.scenario import LoadTyped
from drakeloop.errors import ScenarioError


@dataclass
class DiffDriveScenario:
    kind: str = "diff_drive"
    name: str = ""
    track: float = 0.0  # m, between the wheels' contact points
    wheel_radius: float = 0.0  # m; 0 when the logs give ground speeds (m/s)
    mass: float = 0.0  # kg, the base's (for the drive force; 0 without one)
    gravity: list[float] = field(default_factory=lambda: [0.0, 0.0])  # m/s², (e1, e2)
    # m/s, a wheel's top ground speed; 0: unknown. Logged speeds far above it are
    # spikes of mis-stamped encoder readings (`optimisation.gap.diff_drive`).
    max_wheel_speed: float = 0.0


def LoadDiffDriveScenario(source) -> DiffDriveScenario:
    path = Path(source)
    scenario = LoadTyped(path, DiffDriveScenario, DiffDriveScenario())
    if scenario.kind != "diff_drive":
        raise ScenarioError(f"{path}: kind must be 'diff_drive', got '{scenario.kind}'")
    if not (math.isfinite(scenario.track) and scenario.track > 0):
        raise ScenarioError(f"{path}: track must be > 0 (m), got {scenario.track}")
    for name in ("wheel_radius", "mass", "max_wheel_speed"):
        value = getattr(scenario, name)
        if not (math.isfinite(value) and value >= 0):
            raise ScenarioError(f"{path}: {name} must be >= 0, got {value}")
    if len(scenario.gravity) != 2 or not all(map(math.isfinite, scenario.gravity)):
        raise ScenarioError(f"{path}: gravity must be 2 finite numbers (m/s², in "
                            f"the surface plane), got {scenario.gravity}")
    return scenario


def IsDiffDriveScenario(path) -> bool:
    """Whether the YAML file at `path` says `kind: diff_drive`."""
    import yaml
    try:
        doc = yaml.safe_load(Path(path).read_text())
    except (OSError, yaml.YAMLError):
        return False
    return isinstance(doc, dict) and doc.get("kind") == "diff_drive"
