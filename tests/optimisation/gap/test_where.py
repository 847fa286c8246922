"""Where a residual lives, on signals built by hand: a residual only at the
velocity reversals of a sine is found there, with the share and lift counted."""

import numpy as np
import pytest

from drakeloop.optimisation.gap import where as dut


def _Sine(rate=1000.0, duration=4.0):
    t = np.arange(0.0, duration, 1.0 / rate)
    q = np.sin(2 * np.pi * 0.5 * t)  # v reverses at t = 0.5, 1.5, 2.5, 3.5 s (q = ±1)
    v = np.pi * np.cos(2 * np.pi * 0.5 * t)
    a = -np.pi ** 2 * np.sin(2 * np.pi * 0.5 * t)
    return t, q, v, a


def test_reversal_mask_holds_the_window_either_side_of_each_reversal():
    t, q, v, a = _Sine()
    masks = dut.Conditions(t, q, v, a, effort=v)
    reversal = masks["near_velocity_reversal"]
    # v changes sign at t = 0.5, 1.5, 2.5, 3.5 s; ±0.05 s around each: 4 × 0.1 s
    assert reversal.mean() == pytest.approx(4 * 0.1 / 4.0, abs=2e-3)
    assert reversal[np.searchsorted(t, 1.5)] and not reversal[np.searchsorted(t, 1.0)]
    assert masks["moving_positive"].mean() == pytest.approx(0.5, abs=0.03)
    assert masks["high_speed"].mean() == pytest.approx(0.25, abs=0.01)


def test_a_residual_at_the_reversals_is_located_there_with_its_share_and_lift():
    t, q, v, a = _Sine()
    masks = dut.Conditions(t, q, v, a, effort=v)
    residual = np.where(masks["near_velocity_reversal"], 1.0, 0.0)[:, None]
    found = dut.Localise(t, residual, ["j/effort"], [masks])
    assert found[-1].condition == "all" and found[-1].share == 1.0
    (reversal,) = [x for x in found if x.condition == "near_velocity_reversal"]
    # all the energy in a mask that holds 10 % of the time: share 1, lift 10
    assert reversal.share == 1.0
    assert reversal.lift == pytest.approx(1.0 / reversal.fraction)
    assert reversal.lift == pytest.approx(10.0, rel=0.03)
    ranked = [x.condition for x in found[:-1]]
    assert ranked[0] == "near_velocity_reversal"
    # high speed holds none of it: never listed
    assert "high_speed" not in ranked
