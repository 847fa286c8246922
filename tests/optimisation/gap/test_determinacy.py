"""A parameter the log does not determine is reported so, though the fit's
standard deviation claims otherwise (issue 17, honest values): on the
independent generator's noise-free pendulum the default multisine passes the
Stribeck regime in a few samples per reversal."""

import independent_stands as stands
import pytest

from drakeloop.diagrams.scenario import LoadSetup
from drakeloop.errors import InputError
from drakeloop.logs import ReadLog
from drakeloop.optimisation.gap.workflow import GapSettings, RunGap

STRIBECK = dict(coulomb=0.8, static_excess=1.0, stribeck_velocity=0.08)


def test_a_stribeck_velocity_off_by_a_third_is_reported_undetermined(tmp_path):
    scenario, log = stands.WriteStand(
        tmp_path, "pendulum", [stands.Hidden("stribeck_friction", 0, STRIBECK)],
        noise="none", seed=1)
    result = RunGap(LoadSetup(scenario), ReadLog(log))
    effect, = result.report["effects"]
    assert effect["name"] == "stribeck_friction", result.Format()
    found = effect["parameters"]["stribeck_velocity"]
    # The truth is far from the fit, and the Jacobian's deviation does not say so.
    assert abs(found["value"] / STRIBECK["stribeck_velocity"] - 1) > 0.2
    assert found["std"] < 0.05 * found["value"]
    assert effect["undetermined"] == ["stribeck_velocity"], result.Format()
    assert effect["undetermined_why"] == {"stribeck_velocity": "flat_profile"}
    assert "stribeck_velocity (moved 10% either way without a significant change" \
        in result.Format()
    # The Coulomb level, which the log does determine, is right.
    assert effect["parameters"]["coulomb"]["value"] == pytest.approx(0.8, rel=0.01)


def test_the_determinacy_step_is_checked():
    with pytest.raises(InputError, match="determinacy_step"):
        GapSettings(determinacy_step=0.0)
