"""The plotting backend for the whole suite, chosen here as the CLI chooses it at
its entry point: files only, no display; and the suite's own helpers
(`independent_stands`) importable from every test folder."""

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
sys.path.insert(0, str(Path(__file__).parent))

# The suite's longest modules (one to four minutes each on 2 cores, from CI's
# --durations) go first, so that the two workers of `-n 2 --dist loadscope` finish
# together instead of one starting a long module when the other runs out of work.
_LONG_FIRST = ("learning/test_crawler_ppo.py",
               "systems/controllers/test_operational_space_qp_controller.py",
               "optimisation/gap/test_hidden_effects.py",
               "optimisation/gap/test_real_machines.py",
               "optimisation/gap/test_panda.py",
               "optimisation/test_contact_tuning.py",
               "learning/test_actuator_fidelity.py",
               "learning/test_actuator_net.py")


def pytest_collection_modifyitems(items):
    rank = {name: i for i, name in enumerate(_LONG_FIRST)}
    root = Path(__file__).parent
    items.sort(key=lambda item: rank.get(item.path.relative_to(root).as_posix(),
                                         len(rank)))  # stable: the rest keep their order
