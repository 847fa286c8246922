"""The arm under the operational-space QP: the contact experiment's physics."""

import numpy as np
import pytest

from drakeloop.diagrams.contact import contact_experiment
from drakeloop.diagrams.contact.contact_station import ContactStation
from drakeloop.diagrams.contact.qp_baseline import EXPORTED_OUTPUTS, MakeQpContactLoop

SHORT = 5.0  # s


@pytest.fixture(scope="module")
def qp_run():
    return contact_experiment.RunContact1d(ContactStation(duration=SHORT), controller="qp")


def test_wiring_by_name():
    diagram = MakeQpContactLoop(ContactStation(duration=SHORT))
    for name in ("plant", "ft_sensor", "motion_generator", "force_filter",
                 "tool_state", "payload_compensator", "force_generator",
                 "qp_controller"):
        assert diagram.HasSubsystemNamed(name), name
    assert not diagram.HasSubsystemNamed("servo")  # torque-controlled
    for name in EXPORTED_OUTPUTS:
        assert diagram.HasOutputPort(name), name


def test_settled_force_is_the_impedance_law_against_the_surface(qp_run):
    """Same law as the impedance loop's test: K (δ_ref − δ) = k δ."""
    scenario = ContactStation()
    tail = qp_run.log[qp_run.log["t"] > SHORT - 0.5]
    assert np.ptp(tail["normal_force"]) < 0.5
    k, K = scenario.contact.stiffness, scenario.impedance.stiffness[2]
    np.testing.assert_allclose(tail["normal_force"].mean(),
                               scenario.reference_depth * K * k / (K + k), rtol=0.02)


def test_every_step_solved_within_its_limits(qp_run):
    log = qp_run.log
    assert log["qp_status"].max() == 0.0  # no fallback
    assert 0.0 < log["qp_solve_time"].median() < 2e-3
    effort = log[[c for c in log.columns if c.startswith("tau_")]].to_numpy()
    assert np.all(np.isfinite(effort))
    assert np.all(np.abs(effort) <= np.array([150, 150, 150, 28, 28, 28]) + 1e-6)


def test_torque_is_smooth_in_free_space(qp_run):
    """No chatter at the controller's period before contact (after the first
    steps take up gravity)."""
    log = qp_run.log
    free = log[(log["t"] > 0.02) & (log["t"] < 1.0)]
    effort = free[[c for c in log.columns if c.startswith("tau_")]].to_numpy()
    assert np.max(np.abs(np.diff(effort, axis=0))) < 2.0  # N·m per 2 ms
