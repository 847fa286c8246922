"""PPO's learning rate scheduled by the success ratio (cobot thesis, 4.4.2,
eq. 4.5 and figure 4.5): large while the policy fails, falling towards zero as
it succeeds, rising again when it starts failing.

R = (successes among the last `window` ended episodes) / `window` (eq. 4.5: the
thesis divides by the window, 100 episodes, also before that many have ended),
and the learning rate is start · (floor + (1 − floor)·(1 − R)). The thesis draws
its curve (figure 4.5) without a formula; this linear one, and its floor, are
ours. The outcomes are the schedule's state: `ToJson` and `FromJson` carry them
through a checkpoint, so a resumed run goes on with the same learning rate.
"""

from dataclasses import dataclass, field

from drakeloop.errors import InputError


@dataclass
class SuccessRateSchedule:
    start: float = 3e-4  # the learning rate at R = 0
    window: int = 100  # episodes (eq. 4.5's N)
    floor: float = 0.05  # of `start`, at R = 1
    outcomes: list = field(default_factory=list)  # the last `window`, oldest first

    def __post_init__(self):
        if not self.start > 0.0:
            raise InputError(f"learning rate start must be > 0, got {self.start}")
        if isinstance(self.window, bool) or not isinstance(self.window, int) \
                or self.window < 1:
            raise InputError(f"success window must be an integer >= 1, got "
                             f"{self.window!r}")
        if not 0.0 <= self.floor <= 1.0:
            raise InputError(f"learning rate floor must be in [0, 1], got {self.floor}")
        if not all(isinstance(x, bool) for x in self.outcomes):
            raise InputError("success outcomes must be true or false")
        self.outcomes = list(self.outcomes)[-self.window:]

    def Add(self, success: bool):
        """One ended episode's outcome."""
        self.outcomes = [*self.outcomes, bool(success)][-self.window:]

    @property
    def ratio(self) -> float:
        return sum(self.outcomes) / self.window

    @property
    def learning_rate(self) -> float:
        return self.start * (self.floor + (1.0 - self.floor) * (1.0 - self.ratio))

    def __call__(self, progress_remaining: float) -> float:
        """SB3's schedule: called before each update; the progress is unused."""
        return self.learning_rate

    def ToJson(self) -> dict:
        return dict(start=self.start, window=self.window, floor=self.floor,
                    outcomes=list(self.outcomes))

    @classmethod
    def FromJson(cls, doc, where: str = "learning rate schedule") -> "SuccessRateSchedule":
        """Reads `ToJson`'s output; a bad document is an InputError naming `where`."""
        if not isinstance(doc, dict) or set(doc) != {"start", "window", "floor",
                                                     "outcomes"}:
            raise InputError(f"{where}: expected the keys start, window, floor, "
                             f"outcomes; got {doc!r:.80}")
        try:
            return cls(**doc)
        except (InputError, TypeError) as e:
            raise InputError(f"{where}: {e}") from None
