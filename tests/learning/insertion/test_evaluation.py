"""The draws of an insertion evaluation: episode i drawn with seed + i, the
stiffness scaled over the draw and the friction set over it, as episodes.csv
records them."""

import numpy as np
import pytest

from drakeloop.diagrams.scenario import LoadScenario
from drakeloop.learning.insertion.evaluation import EvaluationSetups


def test_episode_i_is_drawn_with_seed_plus_i_and_overridden_over_the_draw():
    scenario = LoadScenario("insertion")
    setups = EvaluationSetups(scenario, 3, 40, stiffness_scale=0.5, friction=0.15)
    alone = EvaluationSetups(scenario, 1, 42)  # the third episode's draw, unscaled
    (setup, columns), (drawn_setup, drawn) = setups[2], alone[0]
    assert columns["hole.offset_x"] == drawn["hole.offset_x"]
    assert setup.hole.offset_x == drawn_setup.hole.offset_x
    # the drawn modulus in [0.7, 1.3] GPa, halved; the drawn friction replaced
    modulus = drawn["fixture.hydroelastic_modulus"]
    assert 0.7e9 <= modulus <= 1.3e9 and drawn["fixture.friction"] != 0.15
    assert setup.fixture.hydroelastic_modulus == columns[
        "fixture.hydroelastic_modulus"] == pytest.approx(0.5 * modulus)
    assert setup.fixture.friction == columns["fixture.friction"] == 0.15
    # each draw its own
    assert len({c["hole.offset_x"] for _, c in setups}) == 3


def test_without_randomising_every_episode_is_the_scenario_itself():
    scenario = LoadScenario("insertion")
    setups = EvaluationSetups(scenario, 2, 0, randomise=False)
    for setup, columns in setups:
        assert columns == {"fixture.hydroelastic_modulus":
                           scenario.setup.fixture.hydroelastic_modulus}
        assert setup.hole.offset_x == scenario.setup.hole.offset_x
        assert setup.fixture.friction == scenario.setup.fixture.friction
    assert np.isclose(setups[0][0].fixture.hydroelastic_modulus, 1.0e9)


def test_the_record_of_a_policy_changes_with_its_weights(tmp_path):
    """A policy trained again in the same folder is another policy: a resume
    must not mix its episodes with the first one's."""
    from drakeloop.learning.insertion.evaluation import POLICY_FILES, EvaluationRecord
    scenario = LoadScenario("insertion")
    for name in POLICY_FILES:
        (tmp_path / name).write_bytes(b"weights")
    first = EvaluationRecord(scenario, str(tmp_path), 0, True, 1.0, None)
    (tmp_path / "policy.pt").write_bytes(b"other weights")
    second = EvaluationRecord(scenario, str(tmp_path), 0, True, 1.0, None)
    assert first["policy_sha256"] != second["policy_sha256"]
    assert {k: v for k, v in first.items() if k != "policy_sha256"} == {
        k: v for k, v in second.items() if k != "policy_sha256"}
    nominal = EvaluationRecord(scenario, "nominal", 0, True, 1.0, 0.15)
    assert nominal["policy_sha256"] is None and nominal["friction"] == 0.15
    assert nominal["scenario"]["setup"]["hole"]["clearance"] == 0.0005
