"""The plotting backend for the whole suite, chosen here as the CLI chooses it at
its entry point: files only, no display; one thread of BLAS, OpenMP and torch per
test process; and the suite's own helpers (`independent_stands`) importable from
every test folder."""

import os
import sys
from pathlib import Path

# `-n 2` runs two workers on two cores: a worker's BLAS or torch spreading over
# both cores as well only makes the two wait on each other. Set before torch is
# imported (it reads OMP_NUM_THREADS then), inherited by the CLI subprocesses;
# numpy's BLAS, loaded already, is limited by threadpoolctl.
for _name in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_name, "1")

import matplotlib  # noqa: E402
import pytest  # noqa: E402
from threadpoolctl import threadpool_limits  # noqa: E402

matplotlib.use("Agg")
_ONE_THREAD = threadpool_limits(limits=1)
sys.path.insert(0, str(Path(__file__).parent))

# The suite's longest modules (one to four minutes each on 2 cores, from CI's
# --durations) go first, so that the two workers of `-n 2 --dist loadscope` finish
# together instead of one starting a long module when the other runs out of work.
_LONG_FIRST = ("test_docs.py", "test_parsers_never_crash.py", "learning/test_crawler_ppo.py",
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


@pytest.fixture(scope="module")
def browser():
    """The path of headless Chromium; a skip without it, a failure under CI=true."""
    import shutil

    from chromium import BROWSERS
    found = next((path for path in map(shutil.which, BROWSERS) if path), None)
    if found is None:
        message = "no Chromium: apt-get install chromium (.ci/venv does)"
        if os.environ.get("CI"):
            pytest.fail(message)
        pytest.skip(message)
    return found
