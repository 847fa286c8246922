"""The environments are found the ecosystem's way: through the package's
`gymnasium.envs` entry point, and by gymnasium 1.x's "module:id" form, in fresh
interpreters that imported nothing of ours, and neither imports Drake."""

import subprocess
import sys
from importlib import metadata

from drakeloop.learning import environments as dut


def _Fresh(code: str) -> str:
    return subprocess.run([sys.executable, "-c", code], check=True, capture_output=True,
                          text=True).stdout.strip()


def test_the_entry_point_registers_every_id_without_drake():
    points = [p for p in metadata.entry_points(group="gymnasium.envs")
              if p.name == "drakeloop"]
    assert [p.value for p in points] == [
        "drakeloop.learning.environments:RegisterEnvironments"]
    # what gymnasium 0.29's plugin loader does with it: load, call
    printed = _Fresh(
        "import sys, gymnasium as gym\n"
        "from importlib import metadata\n"
        "[p] = [p for p in metadata.entry_points(group='gymnasium.envs')"
        " if p.name == 'drakeloop']\n"
        "p.load()()\n"
        "print(sorted(i for i in gym.registry if i.startswith('drakeloop/')),"
        " 'pydrake' in sys.modules)")
    assert printed == f"{sorted(dut.ENVIRONMENTS)} False"
    assert len(dut.ENVIRONMENTS) == 11  # 7 crawler variants, 2 soft quadrupeds, insertion,
    # ANYmal C


def test_gym_make_with_the_module_form_makes_the_crawler():
    printed = _Fresh(
        "import gymnasium as gym\n"
        "env = gym.make('drakeloop.learning.environments:drakeloop/Crawler-noisy-v0')\n"
        "obs, _ = env.reset(seed=0)\n"
        "print(type(env.unwrapped).__name__, obs.shape)")
    assert printed == "CrawlerEnv (4,)"


def test_registering_again_is_a_no_op():
    assert dut.RegisterEnvironments() == dut.RegisterEnvironments() == list(dut.ENVIRONMENTS)
