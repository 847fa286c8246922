"""A cost ratio measured in interleaved rounds, and its verdict against a target."""

from dataclasses import dataclass, field

import numpy as np


@dataclass
class CostRatio:
    """`fastest`: the ratio of the fastest rounds (the least disturbed on a
    shared machine); `median`: the median of the per-round ratios. `higher_is_better`
    for speed-ups (the target is a floor), else the target is a ceiling; no
    target, no verdict.
    `profile`: the lines of where the time goes (`tick_profile.TickProfile`)."""

    name: str
    fastest: float
    median: float
    target: float | None = None
    higher_is_better: bool = False
    profile: list[str] = field(default_factory=list)

    @classmethod
    def FromRounds(cls, name, costs, base_costs, target=None, **kwargs):
        """From per-round costs (wall s) of the measured thing and its base."""
        costs, base_costs = np.asarray(costs), np.asarray(base_costs)
        return cls(name, float(costs.min() / base_costs.min()),
                   float(np.median(costs / base_costs)), target, **kwargs)

    def Met(self, value: float) -> bool:
        return value >= self.target if self.higher_is_better else value <= self.target

    def Line(self) -> str:
        ratios = f"{self.name}: {self.fastest:.2f} fastest, {self.median:.2f} median"
        if self.target is None:
            return ratios
        sign = ">=" if self.higher_is_better else "<="
        verdict = ("met" if self.Met(self.fastest) and self.Met(self.median) else
                   "met on the fastest rounds only" if self.Met(self.fastest) else
                   "missed")
        return f"{ratios} (target {sign} {self.target:g}: {verdict})"
