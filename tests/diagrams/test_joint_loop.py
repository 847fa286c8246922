"""The joint loop: wiring by name, then physics worked out by hand."""

import dataclasses
import math

import numpy as np
import pytest
from pydrake.trajectories import PiecewisePolynomial

from drakeloop.assets import FindAsset
from drakeloop.diagrams.effects_overlay import WriteEffectsOverlay
from drakeloop.diagrams.joint import joint_loop as dut
from drakeloop.diagrams.joint.joint_station import (
    EffectConfig,
    WithEffects,
)
from drakeloop.diagrams.scenario import LoadSetup


def _Stand():
    return LoadSetup(FindAsset("scenarios/test_stand.yaml"))


def _Hold(scenario, q, duration=3.0):
    hold = PiecewisePolynomial.ZeroOrderHold([0.0, 10.0], np.array([[q, q]]))
    loop = dut.MakeJointLoop(scenario, reference=hold)
    context = dut.CreateLoopContext(loop, initial_position=[q])
    table, _ = dut.SimulateJointLoop(loop, context, duration)
    return loop, table


def test_wiring_by_name():
    loop = dut.MakeJointLoop(WithEffects(_Stand(), [
        EffectConfig("coulomb_friction", "stand_joint", {"force": 0.5}),
        EffectConfig("actuator_delay", "stand_joint", {"delay": 0.01})]))
    names = {s.get_name() for s in loop.diagram.GetSystems()}
    assert {"plant", "controller", "reference", "measured_state",
            "friction_stand_joint", "actuator_delay_stand_joint"} <= names
    assert loop.joints == ["stand_joint"]
    assert set(loop.handles) == {"coulomb_friction@stand_joint",
                                 "actuator_delay@stand_joint"}


def test_holding_effort_is_the_gravity_torque():
    # Arm: 2 kg, centre of mass 0.15 m from a horizontal axis (+y). At q the
    # arm points along (cos q, 0, −sin q): gravity pulls it on with m·g·l·cos q,
    # the joint holds it with the opposite.
    _, table = _Hold(_Stand(), 0.4)
    q = table["stand_joint/position"].to_numpy()[-1]  # 0.4 less the P droop
    effort = table["stand_joint/effort"].to_numpy()[-1]
    assert effort == pytest.approx(-2.0 * 9.81 * 0.15 * math.cos(q), rel=1e-4)


def test_effort_offset_and_payload_add_their_hand_computed_load():
    table = _Hold(WithEffects(_Stand(), [
        EffectConfig("effort_offset", "stand_joint", {"offset": 0.3}),
        EffectConfig("payload_mass", "tool", {"mass": 0.5})]), 0.4)[1]
    q = table["stand_joint/position"].to_numpy()[-1]
    # Arm (2 kg at 0.15 m) and payload (0.5 kg at the tool, 0.3 m), plus 0.3 N·m.
    expected = -9.81 * math.cos(q) * (2.0 * 0.15 + 0.5 * 0.3) + 0.3
    assert table["stand_joint/effort"].to_numpy()[-1] == pytest.approx(
        expected, rel=1e-4)


def test_sensor_bias_shifts_the_measured_position():
    loop, table = _Hold(WithEffects(_Stand(), [
        EffectConfig("sensor_bias", "stand_joint/position", {"bias": 0.05})]), 0.4)
    # The arm is 0.05 rad short of what its sensor says.
    q = table["stand_joint/position"].to_numpy()[-1]
    effort = table["stand_joint/effort"].to_numpy()[-1]
    assert effort == pytest.approx(-2.0 * 9.81 * 0.15 * math.cos(q - 0.05),
                                   rel=1e-4)


def test_an_overlay_loads_into_the_scenario(tmp_path):
    overlay = WriteEffectsOverlay(
        [EffectConfig("viscous_friction", "stand_joint", {"coefficient": 0.7})],
        tmp_path / "effects.yaml")
    scenario = LoadSetup(FindAsset("scenarios/test_stand.yaml"),
                                 overlay=overlay)
    assert [(e.name, e.target, e.parameters) for e in scenario.effects] == [
        ("viscous_friction", "stand_joint", {"coefficient": 0.7})]
    loop = dut.MakeJointLoop(scenario)
    context = dut.CreateLoopContext(loop)
    plant_context = loop.plant.GetMyContextFromRoot(context)
    assert loop.plant.GetJointByName("stand_joint").GetDamping(plant_context) == 0.7


def test_divergence_stops_with_time_and_signal(tmp_path):
    # A stand without joint limits (continuous joint) under positive feedback.
    urdf = tmp_path / "stand.urdf"
    text = open(FindAsset("test_stand/test_stand.urdf")).read()
    urdf.write_text(text.replace('type="revolute"', 'type="continuous"')
                    .replace('lower="-3.2" upper="3.2" ', ''))
    stand = _Stand()
    scenario = dataclasses.replace(stand, robot=str(urdf), controller=dataclasses.replace(
        stand.controller, velocity_gain=[-50.0]))
    loop = dut.MakeJointLoop(scenario)
    context = dut.CreateLoopContext(loop, initial_position=[0.3])
    from drakeloop.errors import SimulationDiverged
    with pytest.raises(SimulationDiverged) as error:
        dut.SimulateJointLoop(loop, context, 10.0)
    assert "measured_state" in str(error.value)
    assert 0.0 < error.value.time < 10.0
