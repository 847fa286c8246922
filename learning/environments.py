"""Every gymnasium environment of drakeloop, by id, registered without importing
Drake: each entry point is a "module:Class" string that gymnasium imports only
when `gym.make` is called.

`RegisterEnvironments` is the package's `gymnasium.envs` entry point
(pyproject.toml), the plugin hook through which gymnasium 0.29 registers a
package's environments at `import gymnasium`, so that `gym.make("drakeloop/...")`
needs no import. Gymnasium 1.0 removed that hook; there `gym.make` imports the
module named before a colon, and this module registers them when it is imported
(its only work, and it imports no Drake):
`gym.make("drakeloop.learning.environments:drakeloop/PegInsertion-v0")`. No other
module registers anything on import.
"""

import gymnasium as gym

# The crawler seed's six variants (section 4.3) and ours with the wheels' contact
# randomised at each episode; each is assets/scenarios/crawler_<variant>.yaml.
CRAWLER_VARIANTS = ("ideal", "noisy", "wall-noisy", "tether-constant", "tether-impulse",
                    "tether-sinusoidal", "randomised")


def CrawlerEnvId(variant: str) -> str:
    return f"drakeloop/Crawler-{variant}-v0"


# id → (entry point, keyword arguments)
ENVIRONMENTS = {
    **{CrawlerEnvId(v): ("drakeloop.learning.crawler.env:CrawlerEnv", dict(variant=v))
       for v in CRAWLER_VARIANTS},
    "drakeloop/SoftQuadruped-v0": ("drakeloop.learning.mbrl.env:SoftQuadrupedEnv",
                                   dict(continuous=False)),
    "drakeloop/SoftQuadrupedContinuous-v0": ("drakeloop.learning.mbrl.env:SoftQuadrupedEnv",
                                             dict(continuous=True)),
    "drakeloop/PegInsertion-v0": ("drakeloop.learning.insertion.env:InsertionEnv", {}),
    "drakeloop/AnymalLocomotion-v0": ("drakeloop.learning.locomotion.env:AnymalLocomotionEnv",
                                      {}),
}


def RegisterEnvironments() -> list[str]:
    """Registers every environment in ENVIRONMENTS with gymnasium (again is a
    no-op); returns their ids."""
    for env_id, (entry_point, kwargs) in ENVIRONMENTS.items():
        if env_id not in gym.registry:
            gym.register(id=env_id, entry_point=entry_point, kwargs=kwargs)
    return list(ENVIRONMENTS)


RegisterEnvironments()  # see the module's docstring: gymnasium 1.x's form
