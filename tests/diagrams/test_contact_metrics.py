"""Contact metrics on synthetic force signals with known answers, and eq. 3.1."""

import numpy as np
import pytest

from drakeloop.diagrams.contact import contact_metrics as dut

DT = 0.002


def test_table_3_2_iteration_109_gives_its_cost():
    # PF 125.98 N, ST 2432.10 ms, LCT 822.03 ms, QC 358.74 N², QS 0.013 N².
    metrics = dut.ContactMetrics(125.98, 2.43210, 0.82203, 358.74, 0.013)
    assert dut.ContactCost(metrics) == pytest.approx(2138.83, abs=0.01)


def test_no_contact_costs_the_whole_run():
    t = np.arange(0, 2, DT)
    m = dut.ComputeContactMetrics(t, np.zeros_like(t))
    assert m.peak_force == 0
    assert m.settling_time == pytest.approx(2.0)
    assert m.contact_loss_time == pytest.approx(2.0)


def test_step_then_bounce_then_steady():
    # Air until 1 s, a 0.2 s contact with a 40 N square wave of ±10 N, 0.1 s in
    # the air, then a constant 30 N to 5 s.
    t = np.arange(0, 5, DT)
    f = np.zeros_like(t)
    contact = (t >= 1.0) & (t < 1.2)
    f[contact] = 40 + 10 * np.sign(np.sin(2 * np.pi * 25 * t[contact]))
    f[t >= 1.3] = 30.0
    m = dut.ComputeContactMetrics(t, -f)   # the sign of the force is irrelevant
    assert m.peak_force == pytest.approx(50.0)
    assert m.contact_loss_time == pytest.approx(0.1, abs=DT)
    # The last unstable window ends one window (0.1 s) after the step to 30 N.
    assert m.settling_time == pytest.approx(0.4, abs=2 * DT)
    assert m.settling_quality == pytest.approx(0.0, abs=1e-9)
    assert m.transient_quality > 10.0


def test_a_signal_that_never_settles():
    t = np.arange(0, 3, DT)
    f = 20 + 5 * np.sin(2 * np.pi * 3 * t)     # variance 12.5 N² in any window
    m = dut.ComputeContactMetrics(t, f, dut.MetricSettings(window=1 / 3))
    assert m.settling_time == pytest.approx(3.0)
    assert m.settling_quality == pytest.approx(12.5, rel=0.02)
    assert m.contact_loss_time == 0


def test_bad_inputs_are_refused():
    with pytest.raises(ValueError, match="finite"):
        dut.ComputeContactMetrics([0, DT, 2 * DT], [0, np.nan, 1])
    with pytest.raises(ValueError, match="w_peak_force"):
        dut.CostWeights(w_peak_force=-1)
