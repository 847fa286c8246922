"""Domain randomisation in the scenario schema: each distribution draws what it
states, a seed repeats the draws, the curriculum factor narrows them about the
nominal value (except the paths exempt from it), and every bad entry is named."""

import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from drakeloop.diagrams.randomisation import LogUniform, Normal, Uniform
from drakeloop.diagrams.scenario import DrawSetup, LoadScenario
from drakeloop.errors import ScenarioError
from drakeloop.learning.crawler.env import CrawlerEnv

N = 20000


def _Scenario(tmp_path, randomise, setup="friction: 0.8\n  adhesion: 135.0"):
    path = tmp_path / "randomised.yaml"
    path.write_text(f"setup: !CrawlerStation\n  {setup}\nrandomise:\n{randomise}")
    return LoadScenario(path)


@pytest.mark.parametrize("distribution, mean, std", [
    (Uniform(2.0, 5.0), 3.5, 3.0 / np.sqrt(12)),
    (Normal(1.5, 0.25), 1.5, 0.25),
    # log-uniform on [1, e²]: log uniform on [0, 2]; E = (e² − 1)/2,
    # E[x²] = (e⁴ − 1)/4
    (LogUniform(1.0, np.exp(2.0)), (np.exp(2) - 1) / 2,
     np.sqrt((np.exp(4) - 1) / 4 - ((np.exp(2) - 1) / 2) ** 2)),
])
def test_each_distribution_draws_its_stated_moments(distribution, mean, std):
    rng = np.random.default_rng(0)
    x = np.array([distribution.Sample(rng) for _ in range(N)])
    assert x.mean() == pytest.approx(mean, abs=4 * std / np.sqrt(N))
    assert x.std() == pytest.approx(std, rel=0.03)
    if not isinstance(distribution, Normal):
        assert distribution.low <= x.min() and x.max() <= distribution.high


def test_log_uniform_is_uniform_in_the_logarithm():
    rng = np.random.default_rng(1)
    x = np.log([LogUniform(0.5, 2.0).Sample(rng) for _ in range(N)])
    counts, _ = np.histogram(x, bins=4, range=(np.log(0.5), np.log(2.0)))
    assert np.all(np.abs(counts - N / 4) < 4 * np.sqrt(N / 4))


def test_a_seed_repeats_the_draws_whatever_the_files_order(tmp_path):
    a = _Scenario(tmp_path, "  friction: !LogUniform {low: 0.4, high: 1.2}\n"
                            "  adhesion: !Uniform {low: 115.0, high: 155.0}\n")
    b = _Scenario(tmp_path, "  adhesion: !Uniform {low: 115.0, high: 155.0}\n"
                            "  friction: !LogUniform {low: 0.4, high: 1.2}\n")
    setup, draws = DrawSetup(a, np.random.default_rng(7))
    assert DrawSetup(b, np.random.default_rng(7))[1] == draws
    assert DrawSetup(a, np.random.default_rng(8))[1] != draws
    assert (setup.friction, setup.adhesion) == (draws["friction"], draws["adhesion"])
    assert a.setup.friction == 0.8  # the scenario itself is unchanged


def test_the_curriculum_factor_narrows_each_draw_about_the_nominal(tmp_path):
    scenario = _Scenario(tmp_path, "  adhesion: !Uniform {low: 115.0, high: 175.0}\n")
    full = DrawSetup(scenario, np.random.default_rng(3))[1]["adhesion"]
    half = DrawSetup(scenario, np.random.default_rng(3), factor=0.5)[1]["adhesion"]
    assert half - 135.0 == pytest.approx(0.5 * (full - 135.0), rel=1e-12)
    assert DrawSetup(scenario, np.random.default_rng(3), factor=0.0)[1] == {
        "adhesion": 135.0}
    with pytest.raises(ScenarioError, match=r"factor must be in \[0, 1\]"):
        DrawSetup(scenario, np.random.default_rng(3), factor=1.5)


def test_an_exempt_path_keeps_its_full_range_under_the_curriculum(tmp_path):
    scenario = _Scenario(tmp_path, "  friction: !Uniform {low: 0.4, high: 1.2}\n"
                                   "  adhesion: !Uniform {low: 115.0, high: 175.0}\n")
    full = DrawSetup(scenario, np.random.default_rng(4))[1]
    none = DrawSetup(scenario, np.random.default_rng(4), factor=0.0,
                     exempt=("adhesion",))[1]
    # the exempt entry draws the same value as at k = 1, the other its nominal
    assert none == {"adhesion": full["adhesion"], "friction": 0.8}
    assert full["adhesion"] != 135.0
    with pytest.raises(ScenarioError, match="curriculum exempt 'grip': not a "
                                            "randomise entry"):
        DrawSetup(scenario, np.random.default_rng(4), factor=0.5, exempt=("grip",))


@pytest.mark.parametrize("entry, message", [
    ("  fricton: !Uniform {low: 0.1, high: 0.2}\n",
     r"randomise.fricton: CrawlerStation has no field 'fricton'"),
    ("  surface: !Uniform {low: 0.1, high: 0.2}\n",
     r"randomise.surface: the field is a str, not a real number"),
    ("  friction: !Uniform {low: 0.9, high: 0.2}\n",
     r"randomise.friction: Uniform needs finite low < high"),
    ("  friction: !LogUniform {low: 0.0, high: 0.2}\n",
     r"randomise.friction: LogUniform needs 0 < low < high"),
    ("  friction: !Normal {mean: 0.8, std: -1.0}\n",
     r"randomise.friction: Normal needs a finite mean and std > 0"),
    ("  friction: !Beta {a: 1.0}\n", r"randomised.yaml"),
])
def test_bad_entries_are_named(tmp_path, entry, message):
    with pytest.raises(ScenarioError, match=message):
        _Scenario(tmp_path, entry)


def test_a_draw_the_setup_refuses_names_the_path_and_value(tmp_path):
    scenario = _Scenario(tmp_path, "  friction: !Normal {mean: -5.0, std: 0.1}\n")
    with pytest.raises(ScenarioError, match=(
            r"randomise drew \{'friction': -[45]\.\d+\}, "
            r"which the setup refuses: friction must be >= 0")):
        DrawSetup(scenario, np.random.default_rng(0))


def test_the_crawler_environment_draws_its_setup_at_each_reset():
    randomise = {"friction": Uniform(0.5, 1.0), "adhesion": LogUniform(100.0, 170.0)}
    env = CrawlerEnv("ideal", episode_steps=20, randomise=randomise)
    check_env(env, skip_render_check=True)
    _, first = env.reset(seed=11)
    assert env.params.friction == first["randomised"]["friction"]
    assert 0.5 <= env.params.friction <= 1.0
    _, second = env.reset()
    assert second["randomised"] != first["randomised"]
    _, again = env.reset(seed=11)
    assert again["randomised"] == first["randomised"]
    _, nominal = env.reset(seed=11, options={"curriculum": 0.0})
    assert nominal["randomised"] == {"adhesion": 135.0, "friction": 0.8}
    assert CrawlerEnv("ideal").reset(seed=0)[1].keys() == {"heading", "caster"}


def test_the_soft_quadruped_draws_its_chambers_and_ground_at_each_reset():
    from drakeloop.learning.mbrl.env import SoftQuadrupedEnv
    env = SoftQuadrupedEnv(episode_steps=2, randomise={
        "fill_time_constant": LogUniform(0.06, 0.12), "friction": Uniform(0.6, 1.0)})
    _, info = env.reset(seed=5)
    assert env.params.fill_time_constant == info["randomised"]["fill_time_constant"]
    assert 0.6 <= env.params.friction <= 1.0
    first = env.step(np.ones(8))[0]
    env.reset(seed=5)
    np.testing.assert_array_equal(env.step(np.ones(8))[0], first)  # same draws
    env.reset(seed=6)
    assert not np.array_equal(env.step(np.ones(8))[0], first)
