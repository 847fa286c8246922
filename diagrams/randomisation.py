"""Domain randomisation as part of the scenario schema: a scenario's `randomise`
maps a dotted field of its setup (as `--set` names it) to a distribution, drawn
afresh for each episode or trial:

    setup: !CrawlerStation
      adhesion: 135.0
    randomise:
      adhesion: !Uniform {low: 114.75, high: 155.25}   # N per wheel, ±15 %
      friction: !LogUniform {low: 0.4, high: 1.2}
      tether_force: !Normal {mean: 10.0, std: 1.0}     # N

`scenario.DrawSetup` samples every entry with a seeded numpy Generator and returns
the new, validated setup and the values drawn (for the episode's log). A curriculum
`factor` k in [0, 1] narrows every distribution about the setup's own value:
value = nominal + k·(draw − nominal), so k = 0 is the nominal scenario and k = 1
the full randomisation.

Our own three distributions rather than `pydrake.common.schema`'s: Drake has a
uniform and a Gaussian but no log-uniform, and the scenario loader reads Python
dataclasses.
"""

import dataclasses
import math
import typing
from dataclasses import dataclass

import numpy as np

from drakeloop.errors import ScenarioError


@dataclass(frozen=True)
class Uniform:
    low: float = 0.0
    high: float = 1.0

    def Check(self):
        if not (math.isfinite(self.low) and math.isfinite(self.high)
                and self.low < self.high):
            return f"needs finite low < high, got low {self.low}, high {self.high}"
        return None

    def Sample(self, rng: np.random.Generator) -> float:
        return float(rng.uniform(self.low, self.high))


@dataclass(frozen=True)
class Normal:
    mean: float = 0.0
    std: float = 1.0

    def Check(self):
        if not (math.isfinite(self.mean) and math.isfinite(self.std) and self.std > 0):
            return f"needs a finite mean and std > 0, got mean {self.mean}, std {self.std}"
        return None

    def Sample(self, rng: np.random.Generator) -> float:
        return float(rng.normal(self.mean, self.std))


@dataclass(frozen=True)
class LogUniform:
    """log(value) uniform in [log(low), log(high)]: a scale parameter (a contact
    stiffness, a friction coefficient) as likely halved as doubled."""

    low: float = 0.1
    high: float = 10.0

    def Check(self):
        if not (math.isfinite(self.low) and math.isfinite(self.high)
                and 0 < self.low < self.high):
            return f"needs 0 < low < high, got low {self.low}, high {self.high}"
        return None

    def Sample(self, rng: np.random.Generator) -> float:
        return float(np.exp(rng.uniform(np.log(self.low), np.log(self.high))))


Distribution = typing.Union[Uniform, Normal, LogUniform]  # typing.Union: the loader reads its tags


def Nominal(setup, path: str) -> float:
    """The setup's own value at the dotted `path`.

    Raises:
        ScenarioError: `path` names no field of the setup, or one that is not a
            number.
    """
    value, where = setup, []
    for name in path.split("."):
        fields = ({f.name for f in dataclasses.fields(value)}
                  if dataclasses.is_dataclass(value) else set())
        if name not in fields:
            at = ".".join(where) or type(setup).__name__
            raise ScenarioError(f"randomise.{path}: {at} has no field '{name}'"
                                + (f"; its fields: {sorted(fields)}" if fields else ""))
        value = getattr(value, name)
        where.append(name)
    if not isinstance(value, float):
        raise ScenarioError(f"randomise.{path}: the field is a "
                            f"{type(value).__name__}, not a real number")
    return float(value)


def CheckRandomisation(setup, randomise: dict) -> None:
    """Every path names a number of `setup`, every distribution is proper."""
    for path, distribution in randomise.items():
        Nominal(setup, path)
        problem = distribution.Check()
        if problem:
            raise ScenarioError(f"randomise.{path}: {type(distribution).__name__} "
                                f"{problem}")
