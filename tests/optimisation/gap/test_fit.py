"""The gap workflow's fit helpers against values worked out by hand."""

import numpy as np

from drakeloop.diagrams.effects_overlay import EffectConfig
from drakeloop.effects import MakeEffect
from drakeloop.optimisation.gap import fit as dut


def test_folds_are_contiguous_blocks_with_a_guard_left_out_of_training():
    folds = dut.Folds(count=3, size=10, guard=1)
    # np.array_split of 0..9 in 3: [0..3], [4..6], [7..9]
    tests = [list(test) for _, test in folds]
    assert tests == [[0, 1, 2, 3], [4, 5, 6], [7, 8, 9]]
    # the middle block's training set drops it and one row either side (3 and 7)
    assert list(folds[1][0]) == [0, 1, 2, 8, 9]
    assert list(folds[0][0]) == [5, 6, 7, 8, 9]
    assert list(folds[2][0]) == [0, 1, 2, 3, 4, 5]


def _Terms(lower, upper, pull=None, cones=()):
    lower = np.array(lower, float)
    return dut.LinearTerms(lower, np.array(upper, float), np.zeros(len(lower)),
                           np.full(len(lower), np.inf) if pull is None else
                           np.array(pull, float), tuple(cones))


def test_bounded_linear_fit_recovers_known_coefficients():
    """effort = 2·sign(v) + 0.5·v, sampled without noise, in columns (N, n=1, k=2)."""
    v = np.linspace(-1.0, 1.0, 41)
    phi = np.stack([np.sign(v), v], axis=1)[:, None, :]
    target = (2.0 * np.sign(v) + 0.5 * v)[:, None]
    beta = dut._SolveLinear(target, phi, _Terms([0.0, 0.0], [10.0, 10.0]))
    np.testing.assert_allclose(beta, [2.0, 0.5], atol=1e-9)
    # a bound that excludes the truth holds the fit at the bound
    beta = dut._SolveLinear(target, phi, _Terms([0.0, 0.0], [1.0, 10.0]))
    assert abs(beta[0] - 1.0) < 1e-9


def test_a_pull_shrinks_the_fit_as_its_normal_equations_say():
    """min Σ(x·β − y)² + N·(β/σ)²: β = Σxy / (Σx² + N/σ²)."""
    x = np.linspace(0.5, 2.0, 30)
    target, phi = (3.0 * x)[:, None], x[:, None, None]
    sigma = 0.2
    beta = dut._SolveLinear(target, phi, _Terms([-np.inf], [np.inf], pull=[sigma]))
    expected = np.sum(x * 3.0 * x) / (np.sum(x * x) + len(x) / sigma ** 2)
    np.testing.assert_allclose(beta, [expected], rtol=1e-9)


def test_a_cone_holds_the_fit_inside_it():
    """y = 3·a + 0.5·b with the cone [[1, β_a], [β_a, 1]] ⪰ 0 (|β_a| ≤ 1): the
    columns are orthogonal, so β_a stops at 1 and β_b is still 0.5."""
    a = np.tile([1.0, -1.0], 20)
    b = np.repeat([1.0, -1.0], 20)
    phi = np.stack([a, b], axis=1)[:, None, :]
    target = (3.0 * a + 0.5 * b)[:, None]
    cone = (np.eye(2), {0: np.array([[0.0, 1.0], [1.0, 0.0]])})
    beta = dut._SolveLinear(target, phi, _Terms([-np.inf] * 2, [np.inf] * 2,
                                                cones=[cone]))
    np.testing.assert_allclose(beta, [1.0, 0.5], atol=1e-6)
    # the cone with a bound inside it: the bound holds
    beta = dut._SolveLinear(target, phi, _Terms([-np.inf, -np.inf], [0.25, np.inf],
                                                cones=[cone]))
    np.testing.assert_allclose(beta, [0.25, 0.5], atol=1e-6)


def test_overlay_entries_carry_the_fitted_values():
    structure = dut.StructureFit([MakeEffect("coulomb_friction", "j")],
                                 [{"force": np.float64(3.5)}])
    (entry,) = dut.Overlay(structure)
    assert entry == EffectConfig("coulomb_friction", "j", {"force": 3.5})
    assert type(entry.parameters["force"]) is float


class _Speed:
    """A problem's speed scale (rad/s) and joints, all `AtBounds` reads."""

    joints = ["j"]

    def SpeedScale(self, j):
        return 2.0


def test_a_nonlinear_parameter_at_the_end_of_its_range_is_undetermined():
    from drakeloop.effects import MakeEffect
    from drakeloop.optimisation.gap.summary import AtBounds

    effect = MakeEffect("stribeck_friction", "j")
    # vs in [0.02, 1.0] rad/s (0.01 and 0.5 of the speed), ε/vs in [0.01, 0.5].
    values = dict(coulomb=1.0, static_excess=1.0, stribeck_velocity=0.1,
                  smoothing_ratio=0.5)
    assert AtBounds(_Speed(), effect, values) == ["smoothing_ratio"]
    assert AtBounds(_Speed(), effect, values | dict(smoothing_ratio=0.49)) == []
    assert AtBounds(_Speed(), effect, values | dict(stribeck_velocity=0.02)) == [
        "stribeck_velocity", "smoothing_ratio"]
    # A peak under 2 % of the Coulomb level is no peak.
    assert effect.Unresolved(_Speed(), values | dict(static_excess=0.019))
    assert effect.Unresolved(_Speed(), values | dict(static_excess=0.021)) is None
