"""The rhythmic primitive: a limit cycle with the demonstrated period, reproduced
from one period, whose frequency and amplitude change the tempo and size only."""

import numpy as np
import pytest

from drakeloop.errors import InputError
from drakeloop.systems.primitives import rhythmic_dmp as dut

PERIOD = 0.8
T = np.arange(0.0, PERIOD, 0.001)
DEMONSTRATION = np.stack([np.sin(2 * np.pi * T / PERIOD)
                          + 0.3 * np.sin(4 * np.pi * T / PERIOD + 0.4),
                          0.5 + np.cos(2 * np.pi * T / PERIOD)], 1)


def test_one_period_is_reproduced_over_several():
    dmp = dut.ImitatePeriod(T, DEMONSTRATION, 40)
    np.testing.assert_allclose(dmp.anchor, [0.0, 0.5], atol=1e-12)
    times = np.arange(3 * len(T)) * 0.001
    rollout = dmp.Rollout(times)
    assert np.abs(rollout.position - np.tile(DEMONSTRATION, (3, 1))).max() < 2e-3


def test_from_any_start_the_motion_settles_on_a_cycle_of_the_demonstrated_period():
    dmp = dut.ImitatePeriod(T, DEMONSTRATION, 30)
    times = np.arange(6 * len(T)) * 0.001
    rollout = dmp.Rollout(times, initial=[[3.0, -2.0], [10.0, 4.0]])
    last, before = rollout.position[-len(T):], rollout.position[-2 * len(T):-len(T)]
    np.testing.assert_allclose(last, before, atol=1e-9)
    assert np.abs(last - rollout.position[:len(T)]).max() > 1.0  # it did start elsewhere


def test_frequency_changes_the_tempo_and_amplitude_the_size_about_the_anchor():
    dmp = dut.ImitatePeriod(T, DEMONSTRATION, 40)
    nominal = dmp.Rollout(np.arange(len(T)) * 0.001)
    slow = dmp.Rollout(np.arange(2 * len(T)) * 0.001, period=2 * PERIOD)
    np.testing.assert_allclose(slow.position[::2], nominal.position, atol=5e-5)
    np.testing.assert_allclose(slow.velocity[::2], nominal.velocity / 2, rtol=1e-3, atol=1e-3)
    large = dmp.Rollout(np.arange(len(T)) * 0.001, amplitude=2.5)
    np.testing.assert_allclose(large.position - dmp.anchor,
                               2.5 * (nominal.position - dmp.anchor), atol=1e-9)


def test_a_period_that_is_not_uniformly_sampled_is_refused():
    with pytest.raises(InputError, match="uniformly spaced"):
        dut.ImitatePeriod(np.append(T[:-1], T[-1] + 0.01), DEMONSTRATION, 10)
