"""Domain randomisation for the project's gymnasium environments: each reset draws
the scenario's `randomise` entries (`diagrams.scenario.DrawSetup`) from the
environment's seeded generator, narrowed by the curriculum factor, and rebuilds
the environment's diagram with the drawn setup."""

from drakeloop.diagrams.scenario import (
    CheckExempt,
    DrawSetup,
    Scenario,
    ValidateScenario,
)


class RandomisedEpisodes:
    """Mixin of a `gym.Env` whose `_Build(setup)` (re)builds its diagram.

    `curriculum`: the factor k in [0, 1] (`learning.common.curriculum`); a reset's
    `options={"curriculum": k}` sets it from then on; `curriculum_exempt`: the
    `randomise` paths it leaves at their full range."""

    def _InitRandomisation(self, setup, randomise: dict, curriculum: float,
                           curriculum_exempt=()):
        self.nominal = ValidateScenario(Scenario(setup, dict(randomise)))
        self.curriculum = float(curriculum)
        self.curriculum_exempt = tuple(curriculum_exempt)
        if self.nominal.randomise:
            CheckExempt(self.nominal, self.curriculum_exempt)

    def _DrawEpisode(self, options: dict) -> dict:
        """Draws and builds this episode's setup; the reset's info entries
        (`randomised`: path → value, `curriculum`), empty without randomisation."""
        self.curriculum = float(options.get("curriculum", self.curriculum))
        if not self.nominal.randomise:
            return {}
        setup, draws = DrawSetup(self.nominal, self.np_random, self.curriculum,
                                 self.curriculum_exempt)
        self._Build(setup)
        return {"randomised": draws, "curriculum": self.curriculum}
