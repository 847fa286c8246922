"""Primitives drive the arm's controllers in a diagram. A rhythmic primitive on
arm6's joint servos: the arm drums at the demonstrated period, and at a new tempo
and size after they change online. A Cartesian primitive on the impedance loop:
the tool follows a taught move and turn in free space and ends at its goal."""

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator

from drakeloop.diagrams.contact.contact_station import ROBOTS
from drakeloop.diagrams.contact.impedance_loop import MakeImpedanceLoop, StartGeometry
from drakeloop.diagrams.joint.joint_loop import MakeJointLoop
from drakeloop.diagrams.scenario import LoadScenario
from drakeloop.errors import InputError
from drakeloop.systems.primitives import cartesian_dmp as cartesian
from drakeloop.systems.primitives.cartesian_dmp_source import CartesianDmpSource
from drakeloop.systems.primitives.rhythmic_dmp import ImitatePeriod
from drakeloop.systems.primitives.rhythmic_dmp_source import RhythmicDmpSource

PERIOD = 0.5  # s, of the demonstrated drumming
SWITCH, END = 2.5, 5.0  # s


def _Drumming():
    t = np.arange(0.0, PERIOD, 0.001)
    phase = 2 * np.pi * t / PERIOD
    pose = np.array([0.0, -1.2, 1.5, -1.5, -1.57, 0.0])
    swing = np.stack([0 * t, 0.10 * np.sin(phase), -0.15 * np.sin(phase + 0.4),
                      0.35 * np.sin(phase + 0.8) + 0.05 * np.sin(2 * phase), 0 * t, 0 * t], 1)
    return t, pose + swing


def _Crossings(signal, dt):
    centred = signal - signal.mean()
    up = np.flatnonzero((centred[:-1] < 0) & (centred[1:] >= 0))
    return np.diff(up) * dt


def test_the_arm_drums_at_the_primitive_tempo_and_follows_a_new_one_without_a_jump():
    t, drumming = _Drumming()
    dmp = ImitatePeriod(t, drumming, 20)
    source = RhythmicDmpSource(dmp, smoothing=0.1)
    loop = MakeJointLoop(LoadScenario("arm6_joints").setup, reference=source)
    assert loop.diagram.GetSubsystemByName("reference") is source
    simulator = Simulator(loop.diagram)
    context = simulator.get_mutable_context()
    loop.plant.SetPositions(loop.plant.GetMyMutableContextFromRoot(context),
                            dmp.LimitCycle()[0])
    loop.controller.SetGains(loop.controller.GetMyMutableContextFromRoot(context),
                             **{k: getattr(loop.scenario.controller, k) for k in (
                                 "position_gain", "velocity_gain", "effort_gain",
                                 "output_limit")})
    simulator.AdvanceTo(SWITCH)
    source_context = source.GetMyMutableContextFromRoot(context)
    source.SetFrequency(source_context, 3.0)
    source.SetAmplitude(source_context, 0.6)
    simulator.AdvanceTo(END)
    dt = loop.scenario.time_step
    measured = loop.sinks["state"].FindLog(context).data().T
    reference = loop.sinks["reference"].FindLog(context).data().T
    k = int(SWITCH / dt)
    wrist = measured[:, 3]
    # Before: the demonstrated period, and a swing the soft servo follows (it
    # sags under gravity, which shifts the swing and not its size much).
    np.testing.assert_allclose(_Crossings(wrist[1000:k], dt), PERIOD, atol=3e-3)
    assert np.ptp(wrist[k - 500:k]) > 0.8 * np.ptp(reference[k - 500:k, 3])  # 0.92
    # After: 3 Hz, the reference's swing 0.6 of the demonstrated.
    np.testing.assert_allclose(_Crossings(wrist[k + 1500:], dt), 1 / 3, atol=3e-3)
    before = np.ptp(reference[k - 500:k, 3])
    after = np.ptp(reference[-500:, 3])
    np.testing.assert_allclose(after / before, 0.6, rtol=0.02)
    # No jump: across the switch the joint velocity changes no faster than elsewhere.
    acceleration = np.abs(np.diff(measured[:, 6 + 3])) / dt
    assert acceleration[k - 5:k + 5].max() <= acceleration[500:].max()


def _Angle(p, q):
    return np.linalg.norm(cartesian.RotationVector(
        cartesian.Multiply(p, cartesian.Conjugate(q))), axis=-1)


def _Quaternion(X):
    q = X.rotation().ToQuaternion()
    return np.array([q.w(), q.x(), q.y(), q.z()])


def test_a_cartesian_primitive_drives_the_impedance_loop_to_its_goal():
    scenario = LoadScenario("contact_1d").setup  # the tool 5 cm above the block
    X_WT0 = StartGeometry(scenario).X_WT0
    # taught: 5 cm along x, 4 cm back along y, 2 cm up, 20° about z, in 1.5 s
    t = np.arange(0.0, 1.5005, 0.002)
    s = 10 * (t / 1.5) ** 3 - 15 * (t / 1.5) ** 4 + 6 * (t / 1.5) ** 5
    move = np.array([0.05, -0.04, 0.02])
    positions = X_WT0.translation() + np.outer(s, move)
    orientations = cartesian.Multiply(cartesian.FromRotationVector(
        np.outer(s, [0.0, 0.0, np.radians(20)])), _Quaternion(X_WT0))
    dmp = cartesian.ImitatePose(t, positions, orientations, 30)
    loop = MakeImpedanceLoop(scenario, motion=CartesianDmpSource(
        dmp, scenario.controller_period))
    simulator = Simulator(loop)
    context = simulator.get_mutable_context()
    plant = loop.GetSubsystemByName("plant")
    tool = plant.GetFrameByName(ROBOTS[scenario.robot].tool_frame)
    position_error, angle_error = [], []
    for time in np.arange(0.1, 3.0001, 0.1):
        simulator.AdvanceTo(time)
        X = tool.CalcPoseInWorld(plant.GetMyContextFromRoot(context))
        desired = loop.GetOutputPort("desired_pose").Eval(context)
        position_error.append(np.linalg.norm(X.translation() - desired[:3]))
        angle_error.append(_Angle(_Quaternion(X), desired[3:]))
    # compliant, so it lags the reference (by at most 1.6 mm and 0.76°, measured)
    # and then settles onto the goal, 6.7 cm and 20° from where it started
    assert max(position_error) < 3e-3 and max(angle_error) < np.radians(1.5)
    assert np.linalg.norm(X.translation() - positions[-1]) < 5e-4
    assert _Angle(_Quaternion(X), orientations[-1]) < np.radians(0.05)
    assert np.linalg.norm(X.translation() - X_WT0.translation()) > 0.06


def test_the_impedance_loop_refuses_a_primitive_that_starts_away_from_the_tool():
    scenario = LoadScenario("contact_1d").setup
    X_WT0 = StartGeometry(scenario).X_WT0
    t = np.arange(0.0, 1.0005, 0.01)
    positions = X_WT0.translation() + np.outer(t, [0.0, 0.0, 0.1]) + [0.0, 0.01, 0.0]
    dmp = cartesian.ImitatePose(t, positions, np.tile(_Quaternion(X_WT0), (len(t), 1)),
                                10)
    with pytest.raises(InputError, match="the motion starts 10.0 mm and 0.00° from"):
        MakeImpedanceLoop(scenario, motion=CartesianDmpSource(dmp, 0.002))
