"""The compiled MLP step against the torch step it replaces, and against the
network itself (normalise, layers, denormalise, add) written out here."""

import numpy as np
import pytest
import torch

from drakeloop.learning.mbrl.dynamics import TORCH_STEP_ROWS, MlpDynamics
from drakeloop.systems.compiled_function import Compiler

pytestmark = pytest.mark.skipif(Compiler() is None, reason="no C++ compiler")


def _Fitted(observations, actions, hidden, seed=0):
    """A model with non-trivial normalisers: one epoch on random data of several
    scales and offsets."""
    rng = np.random.default_rng(seed)
    o = rng.normal(3.0, 2.0, (400, observations)) * rng.uniform(0.1, 10, observations)
    a = rng.uniform(0, 1, (400, actions))
    following = o + rng.normal(0.5, 0.1, o.shape)
    model = MlpDynamics(observations, actions, hidden, seed=seed)
    model.Fit(o.astype(np.float32), a.astype(np.float32), following.astype(np.float32),
              epochs=1)
    return model


def _ByHand(model, o, a):
    """o + σ_t · net((x − μ) / σ) + μ_t in float64."""
    x = np.concatenate([o, a], axis=1).astype(float)
    x = (x - model.inputs.mean) / model.inputs.std
    for layer in model.nets[0]:
        if isinstance(layer, torch.nn.Linear):
            weight, bias = (t.detach().double().numpy() for t in (layer.weight, layer.bias))
            x = x @ weight.T + bias
        else:
            x = np.maximum(x, 0.0)
    return o + x * model.targets.std + model.targets.mean


@pytest.mark.parametrize("observations, actions, hidden, rows", [
    (16, 8, 300, 1023),  # the quadruped: 0/1 valves start from the pattern table
    (5, 3, 17, 6),  # sizes that are no multiple of the blocks
    (12, 10, 40, 9),  # more actions than the table takes: summed like observations
])
def test_the_compiled_step_is_the_torch_step_to_round_off(observations, actions,
                                                          hidden, rows):
    model = _Fitted(observations, actions, (hidden,))
    rng = np.random.default_rng(1)
    o = torch.from_numpy(rng.normal(3.0, 2.0, (rows, observations)).astype(np.float32))
    valves = (rng.uniform(size=(rows, actions)) < 0.5).astype(np.float32)
    duty_cycles = rng.uniform(size=(rows, actions)).astype(np.float32)
    for a in (torch.from_numpy(valves), torch.from_numpy(duty_cycles)):
        compiled = model.Step(o, a)
        assert model._compiled is not None and model.step_rows > TORCH_STEP_ROWS
        reference = model.TorchStep(o, a)
        exact = _ByHand(model, o.numpy(), a.numpy())
        scale = np.abs(exact).max()
        assert np.abs(compiled.numpy() - exact).max() < 2e-6 * scale
        assert np.abs(compiled.numpy() - reference.numpy()).max() < 2e-6 * scale


def test_a_row_of_duty_cycles_among_valves_is_not_read_as_a_pattern():
    model = _Fitted(16, 8, (64,))
    o = torch.zeros(8, 16)
    a = torch.zeros(8, 8)
    a[:, 0] = 1.0
    a[5, 3] = 0.5  # the second block of four holds one continuous row
    exact = _ByHand(model, o.numpy(), a.numpy())
    assert np.abs(model.Step(o, a).numpy() - exact).max() < 2e-6 * np.abs(exact).max()


def test_deeper_networks_keep_the_torch_step():
    model = MlpDynamics(16, 8, (32, 32))
    o, a = torch.randn(7, 16), torch.rand(7, 8)
    step = model.Step(o, a)
    assert model._compiled is None and model.step_rows == TORCH_STEP_ROWS
    np.testing.assert_allclose(step.numpy(), _ByHand(model, o.numpy(), a.numpy()),
                               rtol=1e-5, atol=1e-5)
