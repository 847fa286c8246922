"""PI^BB against problems whose answer is known."""

import numpy as np
import pytest

from drakeloop.errors import InputError
from drakeloop.learning.primitives import pibb as dut


def test_the_weights_follow_the_exponentiated_normalised_cost_by_hand():
    search = dut.Pibb(np.zeros(2), 1.0, batch=3, eliteness=np.log(4.0))
    p = search.Weights([1.0, 2.0, 3.0])  # exp(−h·{0, ½, 1}) = {1, ½, ¼}
    np.testing.assert_allclose(p, np.array([1.0, 0.5, 0.25]) / 1.75)
    np.testing.assert_allclose(search.Weights([2.0, 2.0, 2.0]), 1 / 3)


def test_it_finds_the_minimum_of_a_quadratic_over_perturbed_weights():
    """J(θ) = (θ − θ*)ᵀ A (θ − θ*), θ ∈ ℝ¹⁶ as a strike's weights are; from
    θ = 0, 40 updates of 10 bring J below 2 % of its start (measured over
    seeds 0–4: 0.5–1.3 %; with the exploration's floor at 5 % of σ₀ instead of
    20 %, it freezes at 0.1–5.5 %)."""
    rng = np.random.default_rng(1)
    optimum = rng.normal(0.0, 0.3, 16)
    A = np.diag(np.linspace(1.0, 10.0, 16))

    def Cost(theta):
        e = theta - optimum
        return np.einsum("...i,ij,...j->...", e, A, e)
    search = dut.Pibb(np.zeros(16), 0.1, batch=10, seed=3)
    start = Cost(search.mean)
    for _ in range(40):
        samples = search.Ask()
        search.Tell(samples, Cost(samples))
    assert Cost(search.mean) < 2e-2 * start
    assert np.all(search.sigma < 0.1)  # the exploration shrank as it converged


def test_the_same_seed_gives_the_same_run_and_bad_settings_are_refused():
    runs = []
    for _ in range(2):
        search = dut.Pibb(np.ones(3), 0.2, batch=4, seed=7)
        for _ in range(3):
            samples = search.Ask()
            search.Tell(samples, np.sum(samples ** 2, axis=1))
        runs.append(search.mean)
    np.testing.assert_array_equal(*runs)
    with pytest.raises(InputError, match="sigma"):
        dut.Pibb(np.zeros(2), [0.1, 0.0])
    with pytest.raises(InputError, match="batch"):
        dut.Pibb(np.zeros(2), 0.1, batch=1)
