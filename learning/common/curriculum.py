"""A training curriculum: a factor k in (0, 1] that widens the domain
randomisation (`diagrams.scenario.DrawSetup`) and scales penalties as training
goes on (the insertion's force penalty, `learning.insertion.env`).

The default is the rule of Hwangbo et al.'s ANYmal slides: k starts at 0.3 and
each iteration k ← k^0.997, so k_i = 0.3^(0.997^i), rising towards 1 (0.5 after
about 180 iterations, 0.9 after about 800). The factor depends on the iteration
only, so a run that stores its iteration with its checkpoints (`ToJson`)
continues the curriculum where it stopped.
"""

import math
from dataclasses import asdict, dataclass

from drakeloop.errors import InputError


@dataclass(frozen=True)
class Curriculum:
    start: float = 0.3  # k at iteration 0
    rate: float = 0.997  # k ← k^rate each iteration
    iteration: int = 0

    def __post_init__(self):
        if not 0.0 < self.start <= 1.0:
            raise InputError(f"curriculum start must be in (0, 1], got {self.start}")
        if not 0.0 < self.rate <= 1.0:
            raise InputError(f"curriculum rate must be in (0, 1], got {self.rate}")
        if isinstance(self.iteration, bool) or not isinstance(self.iteration, int) \
                or self.iteration < 0:
            raise InputError(f"curriculum iteration must be an integer >= 0, got "
                             f"{self.iteration!r}")

    @property
    def factor(self) -> float:
        return math.exp(math.log(self.start) * self.rate ** self.iteration)

    def Next(self) -> "Curriculum":
        """The curriculum one iteration on."""
        return Curriculum(self.start, self.rate, self.iteration + 1)

    def ToJson(self) -> dict:
        return asdict(self) | {"factor": self.factor}

    @classmethod
    def FromJson(cls, doc: dict, where: str = "curriculum") -> "Curriculum":
        """Reads `ToJson`'s output; a bad document is an InputError naming `where`."""
        if not isinstance(doc, dict):
            raise InputError(f"{where}: expected a mapping, got {type(doc).__name__}")
        unknown = set(doc) - {"start", "rate", "iteration", "factor"}
        if unknown:
            raise InputError(f"{where}: unknown key(s) {sorted(unknown)}")
        try:
            return cls(**{k: doc[k] for k in ("start", "rate", "iteration") if k in doc})
        except InputError as e:
            raise InputError(f"{where}: {e}") from None
