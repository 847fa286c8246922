"""PPO's learning rate scheduled by the success ratio (cobot thesis, 4.4.2,
eq. 4.5 and figure 4.5): large while the policy fails, falling towards zero as
it succeeds, rising again when it starts failing.

R = (successes among the last `window` ended episodes) / `window` (eq. 4.5: the
thesis divides by the window, 100 episodes, also before that many have ended),
and the learning rate is start · (floor + (1 − floor)·(1 − R)). The thesis draws
its curve (figure 4.5) without a formula; this linear one, and its floor, are
ours. The outcomes are the schedule's state: `ToJson` and `FromJson` carry them
through a checkpoint, so a resumed run goes on with the same learning rate.

Under a curriculum (`learning.curriculum`), an episode's outcome can be a credit
in [0, 1] instead: its success times the factor k it ran at, so R counts a
success on a third of the ranges as a third of one. Without that, every episode
on the curriculum's first, easy ranges succeeds, R reaches 1 and the rate falls
to its floor before the ranges are wide enough to show what the policy has not
learnt (measured: README, the insertion's curriculum row). The credit is ours;
neither the thesis nor the slides combine the two.
"""

from dataclasses import dataclass, field

from drakeloop.errors import InputError


@dataclass
class SuccessRateSchedule:
    start: float = 3e-4  # the learning rate at R = 0
    window: int = 100  # episodes (eq. 4.5's N)
    floor: float = 0.05  # of `start`, at R = 1
    outcomes: list = field(default_factory=list)  # the last `window`, oldest first:
    # true, false or a success's credit in [0, 1]

    def __post_init__(self):
        if not self.start > 0.0:
            raise InputError(f"learning rate start must be > 0, got {self.start}")
        if isinstance(self.window, bool) or not isinstance(self.window, int) \
                or self.window < 1:
            raise InputError(f"success window must be an integer >= 1, got "
                             f"{self.window!r}")
        if not 0.0 <= self.floor <= 1.0:
            raise InputError(f"learning rate floor must be in [0, 1], got {self.floor}")
        if not all(isinstance(x, bool) or (isinstance(x, (int, float))
                                           and 0.0 <= x <= 1.0) for x in self.outcomes):
            raise InputError("success outcomes must be true, false or a credit in "
                             "[0, 1]")
        self.outcomes = list(self.outcomes)[-self.window:]

    def Add(self, success: bool, credit: float = 1.0):
        """One ended episode's outcome; a success counts `credit` in [0, 1] of
        one (the curriculum's factor it ran at; 1: a plain success)."""
        if not 0.0 <= credit <= 1.0:
            raise InputError(f"success credit must be in [0, 1], got {credit}")
        outcome = bool(success) if credit == 1.0 else float(bool(success) * credit)
        self.outcomes = [*self.outcomes, outcome][-self.window:]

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
