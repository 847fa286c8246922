"""Traced functions: the casadi Function equals the same numpy code on floats,
through both sides of every branch."""

import numpy as np
import pytest

from drakeloop.systems.controllers._traced import (
    Largest,
    Maximum,
    Minimum,
    Select,
    Solve,
    TracedFunction,
)


def _Step(x, A, limit):
    """A little of everything a controller's step does."""
    y = Solve(A, x) * Select(x[0] > 0, 2.0, -1.0)
    scale = Select(Largest(np.abs(y)) > limit[0], Largest(np.abs(y)) / limit[0], 1.0)
    bounded = Minimum(Maximum(y / scale, -0.5 * limit), 0.5 * limit)
    return bounded, np.array([np.sqrt(x[1] * x[1] + 1.0),
                              np.arccos(x[2] / (1.0 + abs(x[2])))])


@pytest.mark.parametrize("x0", [1.5, -1.5])
@pytest.mark.parametrize("limit", [0.1, 100.0])
def test_traced_equals_numpy_on_floats(x0, limit):
    traced = TracedFunction("step", _Step, dict(x=(3,), A=(3, 3), limit=(3,)))
    rng = np.random.default_rng(3)
    x = np.array([x0, *rng.standard_normal(2)])
    A = rng.standard_normal((3, 3)) + 3 * np.eye(3)
    limits = np.full(3, limit)
    traced.arguments["x"][:] = x
    traced.arguments["A"][:] = A
    traced.arguments["limit"][:] = limits
    traced()
    for got, want in zip(traced.results, _Step(x, A, limits)):
        np.testing.assert_allclose(got, want, rtol=1e-13, atol=1e-14)


def test_results_of_the_wrong_shape_are_refused():
    with pytest.raises(ValueError, match="result 1 must be a C-contiguous"):
        TracedFunction("step", _Step, dict(x=(3,), A=(3, 3), limit=(3,)),
                       results=[np.zeros(3), np.zeros(3)])
