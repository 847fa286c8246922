"""What a gear's compliance and play may be named: lightly damped, by its
damping ratio; a play narrower than the widest of its range."""

from types import SimpleNamespace

import numpy as np
import pytest
from scipy.signal import bilinear

from drakeloop.effects.transmission import GearFilter, JointElasticity


def test_a_compliance_damped_beyond_critical_is_not_a_gear():
    """k = 100 N·m/rad on 0.05 kg·m²: critical damping 2·√(k·I) = 4.47 N·m·s/rad."""
    problem = SimpleNamespace(joints=["joint"], cutoff=20.0,
                              model=SimpleNamespace(LinkInertia=lambda j: 0.05))
    effect = JointElasticity("joint")
    assert effect.Unresolved(problem, dict(stiffness=100.0, damping=4.4)) is None
    reason = effect.Unresolved(problem, dict(stiffness=100.0, damping=4.6))
    assert reason is not None and "overdamped" in reason


def test_a_compliance_at_the_softest_of_its_range_is_not_a_gear():
    """0.05 kg·m² resonating at 2 Hz: k = 0.05·(2π·2)² = 7.90 N·m/rad, the range's
    softest; lightly damped (ζ = 0.1) it is still not named, 2 % stiffer it is."""
    problem = SimpleNamespace(joints=["joint"], cutoff=20.0,
                              model=SimpleNamespace(LinkInertia=lambda j: 0.05))
    effect = JointElasticity("joint")
    softest = 0.05 * (2 * np.pi * 2.0) ** 2
    assert effect.Bounds(problem)["stiffness"][0] == pytest.approx(softest)
    damping = lambda k: 0.2 * np.sqrt(k * 0.05)  # noqa: E731
    reason = effect.Unresolved(problem, dict(stiffness=softest,
                                             damping=damping(softest)))
    assert reason is not None and "softest" in reason
    stiffer = 1.02 * softest
    assert effect.Unresolved(problem, dict(stiffness=stiffer,
                                           damping=damping(stiffer))) is None


def test_a_compliance_at_the_lightest_damping_of_its_range_is_not_a_gear():
    """0.05 kg·m², cutoff 20 Hz: the softest stiffness 7.90 N·m/rad, the lightest
    damping 0.02·√(7.90·0.05) = 0.0126 N·m·s/rad. At k = 4× the softest that
    damping is ζ = 0.0126 / (2·√(31.6·0.05)) = 0.005: not named; 2 % more is."""
    problem = SimpleNamespace(joints=["joint"], cutoff=20.0,
                              model=SimpleNamespace(LinkInertia=lambda j: 0.05))
    effect = JointElasticity("joint")
    softest = 0.05 * (2 * np.pi * 2.0) ** 2
    lightest = 0.02 * np.sqrt(softest * 0.05)
    assert effect.Bounds(problem)["damping"][0] == pytest.approx(lightest)
    reason = effect.Unresolved(problem, dict(stiffness=4 * softest, damping=lightest))
    assert reason is not None and "lightest" in reason and "ζ = 0.005" in reason
    assert effect.Unresolved(problem, dict(stiffness=4 * softest,
                                           damping=1.02 * lightest)) is None


def test_the_gear_filter_is_the_bilinear_transform_of_the_spring_and_damper():
    """Against scipy's general bilinear transform, and at DC the static twist
    1/k: the gain of b/a at z = 1."""
    b, a = GearFilter(0.065, 1.5, 120.0, 1e-3)
    b_ref, a_ref = bilinear([1.0], [0.065, 1.5, 120.0], fs=1e3)
    np.testing.assert_allclose(b, b_ref, rtol=1e-12)
    np.testing.assert_allclose(a, a_ref, rtol=1e-12)
    assert np.sum(b) / np.sum(a) == pytest.approx(1 / 120.0, rel=1e-12)


def test_a_play_at_the_widest_of_its_range_is_not_a_gear():
    """A joint that travels 1 rad: the widest play is 0.2 rad (half its travel
    would be 0.5); one that travels 0.3 rad: half of it, 0.15 rad. A play at the
    widest is not named, 5 % narrower it is."""
    from drakeloop.effects.transmission import Backlash

    effect = Backlash("joint")
    for travel, widest in ((1.0, 0.2), (0.3, 0.15)):
        q = np.linspace(0.0, travel, 50)[:, None]
        problem = SimpleNamespace(joints=["joint"], motion=SimpleNamespace(q=q))
        assert effect.Bounds(problem)["width"][1] == pytest.approx(widest)
        reason = effect.Unresolved(problem, dict(width=widest))
        assert reason is not None and "widest" in reason
        assert effect.Unresolved(problem, dict(width=0.95 * widest)) is None
