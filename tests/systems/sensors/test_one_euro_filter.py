"""The One Euro filter's step response against the filter's equations by hand."""

import numpy as np
from pydrake.autodiffutils import AutoDiffXd

from drakeloop.systems.sensors import one_euro_filter as dut_module


def _Tick(dut, context):
    update = dut.EvalUniquePeriodicDiscreteUpdate(context)
    context.SetDiscreteState(update.get_vector().CopyToVector())
    return dut.GetOutputPort("y").Eval(context)[0]


def _Alpha(period, cutoff):
    return 1.0 / (1.0 + 1.0 / (2 * np.pi * cutoff) / period)


def test_ports():
    dut = dut_module.OneEuroFilter(6, 0.002)
    assert dut.GetInputPort("u").size() == 6
    assert dut.GetOutputPort("y").size() == 6


def test_step_response_matches_hand_computation():
    T, fmin, beta, fd = 0.01, 1.0, 0.1, 1.0
    dut = dut_module.OneEuroFilter(1, T, fmin, beta, fd, bypass=False)
    context = dut.CreateDefaultContext()
    u = dut.GetInputPort("u")
    u.FixValue(context, [0.0])
    assert _Tick(dut, context) == 0.0        # the first sample initialises
    u.FixValue(context, [1.0])
    # Step of 1: ẋ = 1/T, ẋ̂ = a_d ẋ, fc = fmin + β ẋ̂, x̂ = a(fc) · 1.
    a_d = _Alpha(T, fd)
    dx_hat = a_d / T
    x1 = _Alpha(T, fmin + beta * dx_hat)
    np.testing.assert_allclose(_Tick(dut, context), x1, rtol=1e-12)
    dx_hat2 = a_d * (1 - x1) / T + (1 - a_d) * dx_hat
    a2 = _Alpha(T, fmin + beta * dx_hat2)
    np.testing.assert_allclose(
        _Tick(dut, context), a2 + (1 - a2) * x1, rtol=1e-12)
    # It converges to the step and the adaptive cut-off follows faster than a
    # fixed fmin low-pass would.
    y = [_Tick(dut, context) for _ in range(200)]
    fixed = 1 - (1 - _Alpha(T, fmin)) ** 3
    assert x1 > _Alpha(T, fmin) and y[-1] > 0.99 and y[0] > fixed


def test_bypass_passes_the_input_through():
    dut = dut_module.OneEuroFilter(2, 0.002, bypass=True)
    context = dut.CreateDefaultContext()
    dut.GetInputPort("u").FixValue(context, [3.0, -4.0])
    np.testing.assert_array_equal(dut.GetOutputPort("y").Eval(context), [3, -4])


def test_scalar_conversion_to_autodiff():
    dut = dut_module.OneEuroFilter(1, 0.01, bypass=False).ToAutoDiffXd()
    context = dut.CreateDefaultContext()
    dut.GetInputPort("u").FixValue(
        context, np.array([AutoDiffXd(1.0, [1.0])], dtype=object))
    for _ in range(3):
        update = dut.EvalUniquePeriodicDiscreteUpdate(context)
        context.SetDiscreteState(update.get_vector().CopyToVector())
    y = dut.GetOutputPort("y").Eval(context)[0]
    # A constant input is reproduced exactly, derivative included.
    assert y.value() == 1.0 and y.derivatives()[0] == 1.0
