"""A differential-drive base as the gap workflow's diff-drive mode knows it: one
kind of scenario (`diagrams.scenario`, YAML tag `!DiffDriveBase`).

Positions and headings are in the surface's plane, axes (e1, e2): on a floor x
and y; on the crawler's wall e1 is up (+z) and e2 is −y, so heading 0 climbs.
"""

import math
from dataclasses import dataclass, field

from drakeloop.errors import ScenarioError


@dataclass(frozen=True)
class DiffDriveBase:
    name: str = ""
    track: float = 0.0  # m, between the wheels' contact points
    wheel_radius: float = 0.0  # m; 0 when the logs give ground speeds (m/s)
    mass: float = 0.0  # kg, the base's (for the drive force; 0 without one)
    gravity: list[float] = field(default_factory=lambda: [0.0, 0.0])  # m/s², (e1, e2)
    # m/s, a wheel's top ground speed; 0: unknown. Logged speeds far above it are
    # spikes of mis-stamped encoder readings (`optimisation.gap.diff_drive`).
    max_wheel_speed: float = 0.0


def ValidateDiffDriveBase(base: DiffDriveBase) -> None:
    """Raises `ScenarioError` naming the first bad field."""
    if not (math.isfinite(base.track) and base.track > 0):
        raise ScenarioError(f"track must be > 0 (m), got {base.track}")
    for name in ("wheel_radius", "mass", "max_wheel_speed"):
        value = getattr(base, name)
        if not (math.isfinite(value) and value >= 0):
            raise ScenarioError(f"{name} must be >= 0, got {value}")
    if len(base.gravity) != 2 or not all(map(math.isfinite, base.gravity)):
        raise ScenarioError(f"gravity must be 2 finite numbers (m/s², in the "
                            f"surface plane), got {base.gravity}")
