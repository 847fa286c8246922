"""The impedance loop: wiring by name, then physics of a short contact run."""

import dataclasses

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator

from drakeloop.diagrams.contact import contact_experiment
from drakeloop.diagrams.contact import impedance_loop as dut
from drakeloop.diagrams.contact.contact_station import ContactStation
from drakeloop.diagrams.scenario import WithOverrides
from drakeloop.errors import ScenarioError

SHORT = 5.0  # s: contact happens near 1.2 s and settles by about 3 s


def _Scenario(**kwargs):
    return ContactStation(duration=SHORT, **kwargs)


@pytest.fixture(scope="module")
def braking_run():
    return contact_experiment.RunContact1d(_Scenario())


@pytest.fixture(scope="module")
def vanilla_run():
    scenario = WithOverrides(_Scenario(), {"impedance.use_braking": False})
    return contact_experiment.RunContact1d(scenario)


def test_wiring_by_name():
    diagram = dut.MakeImpedanceLoop(_Scenario())
    for name in ("plant", "scene_graph", "servo", "ft_sensor",
                 "motion_generator", "controller"):
        assert diagram.HasSubsystemNamed(name), name
    for name in dut.EXPORTED_OUTPUTS:
        assert diagram.HasOutputPort(name), name
    assert diagram.GetOutputPort("state").size() == 12
    assert diagram.GetOutputPort("wrench").size() == 6

    wired = dut.MakeImpedanceLoop(_Scenario(fused_controller=False))
    for name in ("force_filter", "tool_state", "payload_compensator",
                 "force_generator", "force_regulator", "acceleration_integrator",
                 "cartesian_to_joint_velocity", "command_hold"):
        assert wired.HasSubsystemNamed(name), name


def test_sensor_reads_the_tool_weight_at_rest():
    # no pull: the arm stays put
    scenario = WithOverrides(_Scenario(), {"impedance.stiffness": [0.0] * 6})
    diagram = dut.MakeImpedanceLoop(scenario)
    simulator = Simulator(diagram)
    simulator.AdvanceTo(0.5)
    context = simulator.get_context()
    plant = diagram.GetSubsystemByName("plant")
    tool_mass = plant.GetBodyByName("probe").default_mass()
    wrench = diagram.GetOutputPort("wrench").Eval(context)
    # Tool pointing down: the flange holds the tool up (+z of W = −z of S).
    np.testing.assert_allclose(wrench[2], -tool_mass * 9.81, rtol=1e-3)
    # Free space: the compensated interaction force is zero.
    interaction = diagram.GetOutputPort("interaction_wrench").Eval(context)
    assert np.linalg.norm(interaction[:3]) < 1e-3 * tool_mass * 9.81


def test_settled_force_is_what_the_impedance_law_predicts(braking_run):
    log = braking_run.log
    scenario = _Scenario()
    tail = log[log["t"] > SHORT - 0.5]
    # Settled: force steady within 0.5 N over the last half second.
    assert np.ptp(tail["normal_force"]) < 0.5
    # The reference is held 2 cm inside the surface (the start height 5 cm above
    # it), so the impedance law asks for K_z (z − z_ref) with z the tool height.
    z_start = log["tcp_z"].iloc[0]
    surface = z_start - scenario.start_height
    z_ref = surface - scenario.reference_depth
    predicted = scenario.impedance.stiffness[2] * (tail["tcp_z"] - z_ref)
    np.testing.assert_allclose(tail["normal_force"], predicted, rtol=0.01)
    # And with a surface of stiffness k the penetration settles where
    # K (δ_ref − δ) = k δ (within 2 %, the sphere tip and the lateral gains).
    k, K = scenario.contact.stiffness, scenario.impedance.stiffness[2]
    np.testing.assert_allclose(tail["normal_force"].mean(),
                               0.02 * K * k / (K + k), rtol=0.02)


def test_physically_sensible_metrics(braking_run):
    m = braking_run.metrics
    assert 10 < m.peak_force < 1000
    assert 0 < m.settling_time < SHORT
    assert m.settling_quality < 1.0


def test_braking_improves_the_transient_over_the_vanilla_regulator(
        braking_run, vanilla_run):
    b, v = braking_run.metrics, vanilla_run.metrics
    assert (b.peak_force < v.peak_force
            or b.contact_loss_time < v.contact_loss_time)
    assert b.transient_quality < v.transient_quality
    assert braking_run.log["brake_factor"].max() == 1.0
    assert vanilla_run.log["brake_factor"].max() == 0.0


def test_fused_controller_matches_the_wired_up_blocks():
    runs = {}
    for fused in (True, False):
        diagram = dut.MakeImpedanceLoop(_Scenario(fused_controller=fused))
        simulator = Simulator(diagram)
        simulator.AdvanceTo(1.6)  # through the first contact
        context = simulator.get_context()
        runs[fused] = np.concatenate([
            diagram.GetOutputPort(name).Eval(context) for name in (
                "state", "interaction_wrench", "cartesian_velocity_command",
                "joint_velocity_command", "brake_factor")])
    # The fused tick (casadi, traced from the same functions) differs from the
    # blocks' numpy in the last bits (a QR solve for LU, another order of
    # operations); 800 ticks through the impact grow that to ~2e-8 N.
    np.testing.assert_allclose(runs[True], runs[False], rtol=1e-9, atol=1e-7)


def test_diverging_gains_stop_with_time_and_signal():
    # 600× the default
    scenario = WithOverrides(_Scenario(), {"impedance.force_gain": [5.0] * 6})
    with pytest.raises(contact_experiment.SimulationDiverged) as error:
        contact_experiment.RunContact1d(scenario)
    assert error.value.signal in ("cartesian_velocity_command", "wrench")
    assert 0 < error.value.time < SHORT
    assert "diverged at t =" in str(error.value)


def test_an_unknown_payload_effect_shifts_the_settled_force_by_hand():
    """A 1 kg payload the controller does not know hangs below the sensor: the
    sensor reads the contact force less its weight. With the impedance K = 5000 N/m
    in series with the block k = 1e5 N/m, the settled reading drops by
    m·g·K/(K + k) = 0.467 N."""
    from drakeloop.diagrams.effects_overlay import EffectConfig
    base = WithOverrides(_Scenario(), {"duration": 6.0})
    loaded = dataclasses.replace(base, effects=[
        EffectConfig("payload_mass", "probe", {"mass": 1.0})])
    a = contact_experiment.RunContact1d(base).log["normal_force"].iloc[-1]
    b = contact_experiment.RunContact1d(loaded).log["normal_force"].iloc[-1]
    assert b - a == pytest.approx(-1.0 * 9.81 * 5000 / 105000, rel=0.03)


def test_an_effect_the_arm_loop_cannot_take_is_refused():
    from drakeloop.diagrams.effects_overlay import EffectConfig
    scenario = dataclasses.replace(_Scenario(), effects=[
        EffectConfig("actuator_delay", "elbow_joint", {"delay": 0.01})])
    with pytest.raises(ScenarioError, match=r"effects\[0\]: actuator_delay cannot"):
        dut.MakeImpedanceLoop(scenario)
