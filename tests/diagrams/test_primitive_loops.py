"""A rhythmic primitive drives arm6's joint servos: the arm drums at the
demonstrated period, and at a new tempo and size after they change online."""

import numpy as np
from pydrake.systems.analysis import Simulator

from drakeloop.diagrams.joint_loop import MakeJointLoop
from drakeloop.diagrams.scenario import LoadScenario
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
