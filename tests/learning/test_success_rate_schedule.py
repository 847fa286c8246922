"""The success-ratio learning-rate schedule of the cobot thesis (4.4.2)."""

import pytest

from drakeloop.errors import InputError
from drakeloop.learning.common.success_rate_schedule import SuccessRateSchedule


def test_the_rate_follows_the_last_window_of_outcomes():
    schedule = SuccessRateSchedule(start=1e-3, window=4, floor=0.25)
    assert schedule(1.0) == pytest.approx(1e-3)  # nothing ended: R = 0
    for success in (True, False, True):
        schedule.Add(success)
    # R = 2 / 4 (eq. 4.5 divides by the window), lr = 1e-3 · (0.25 + 0.75 · 0.5)
    assert schedule.ratio == 0.5
    assert schedule(0.3) == pytest.approx(6.25e-4)
    for success in (True, True):
        schedule.Add(success)
    assert schedule.outcomes == [False, True, True, True]  # the oldest dropped
    assert schedule(0.0) == pytest.approx(1e-3 * (0.25 + 0.75 * 0.25))
    for _ in range(4):
        schedule.Add(True)
    assert schedule(0.0) == pytest.approx(2.5e-4)  # all succeed: the floor


def test_its_state_goes_through_json_and_bad_state_is_named():
    schedule = SuccessRateSchedule(window=3)
    for success in (True, True, False, True):
        schedule.Add(success)
    again = SuccessRateSchedule.FromJson(schedule.ToJson())
    assert again.outcomes == [True, False, True] and again(1.0) == schedule(1.0)
    with pytest.raises(InputError, match="checkpoint x: expected the keys"):
        SuccessRateSchedule.FromJson({"start": 1e-3}, "checkpoint x")
    with pytest.raises(InputError, match="checkpoint x: success outcomes"):
        SuccessRateSchedule.FromJson(dict(schedule.ToJson(), outcomes=[1, 0]),
                                     "checkpoint x")
    with pytest.raises(InputError, match="floor must be in"):
        SuccessRateSchedule(floor=1.5)
