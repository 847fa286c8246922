"""The primitives as Drake systems: ports, their match with the models'
rollouts, goal and tempo changed while they run, AutoDiff."""

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, LogVectorOutput

from drakeloop.systems.primitives.discrete_dmp import Imitate
from drakeloop.systems.primitives.dmp_source import DmpSource
from drakeloop.systems.primitives.rhythmic_dmp import ImitatePeriod
from drakeloop.systems.primitives.rhythmic_dmp_source import RhythmicDmpSource

T = np.arange(0.0, 1.0005, 0.001)
MINIMUM_JERK = 10 * T ** 3 - 15 * T ** 4 + 6 * T ** 5
DEMONSTRATION = np.stack([MINIMUM_JERK, 1 - np.cos(np.pi * T) + 0.2 * np.sin(np.pi * T) ** 2], 1)


def _Run(system, duration, goal=None, accuracy=1e-7):
    builder = DiagramBuilder()
    builder.AddSystem(system)
    if goal is not None:
        source = builder.AddSystem(ConstantVectorSource(goal))
        builder.Connect(source.get_output_port(), system.GetInputPort("goal"))
    log = LogVectorOutput(system.GetOutputPort("desired_state"), builder, 0.001)
    simulator = Simulator(builder.Build())
    simulator.get_mutable_integrator().set_target_accuracy(accuracy)
    simulator.AdvanceTo(duration)
    return simulator, log.FindLog(simulator.get_context()).data().T


def test_dmp_source_ports():
    source = DmpSource(Imitate(T, DEMONSTRATION, 12))
    assert [source.get_input_port(i).get_name() for i in range(2)] == ["goal", "duration"]
    assert source.GetInputPort("goal").size() == 2
    sizes = {source.get_output_port(i).get_name(): source.get_output_port(i).size()
             for i in range(source.num_output_ports())}
    assert sizes == dict(desired_position=2, desired_state=4, desired_acceleration=2,
                         phase=1)


def test_dmp_source_integrates_what_the_rollout_computes():
    dmp = Imitate(T, DEMONSTRATION, 12)
    _, logged = _Run(DmpSource(dmp), 1.0)
    rollout = dmp.Rollout(T)
    np.testing.assert_allclose(logged[:, :2], rollout.position, atol=1e-5)
    np.testing.assert_allclose(logged[:, 2:], rollout.velocity, atol=5e-4)


def test_a_goal_on_the_port_overrides_the_parameter_and_is_reached():
    dmp = Imitate(T, DEMONSTRATION, 12)
    _, logged = _Run(DmpSource(dmp), 3.0, goal=[-1.0, 0.5])
    np.testing.assert_allclose(logged[-1, :2], [-1.0, 0.5], atol=1e-4)
    rollout = dmp.Rollout(T, goal=[-1.0, 0.5])
    np.testing.assert_allclose(logged[:1001, :2], rollout.position, atol=1e-5)


def test_a_goal_and_tempo_changed_mid_movement_keep_the_position_and_retime_the_velocity():
    dmp = Imitate(T, DEMONSTRATION, 12)
    source = DmpSource(dmp)
    simulator, _ = _Run(source, 0.4)
    context = source.GetMyMutableContextFromRoot(simulator.get_mutable_context())
    before = source.GetOutputPort("desired_state").Eval(context).copy()
    source.SetGoal(context, [0.3, 1.5])
    source.SetDuration(context, 2.0)
    after = source.GetOutputPort("desired_state").Eval(context)
    np.testing.assert_array_equal(after[:2], before[:2])
    np.testing.assert_allclose(after[2:], before[2:] / 2.0)  # ẏ = z/τ: the tempo halves
    simulator.AdvanceTo(10.0)
    np.testing.assert_allclose(source.GetOutputPort("desired_position").Eval(context),
                               [0.3, 1.5], atol=1e-4)


def test_rhythmic_source_follows_the_rollout_and_retimes_without_a_jump():
    period = 0.8
    t = np.arange(0.0, period, 0.001)
    dmp = ImitatePeriod(t, np.stack([np.sin(2 * np.pi * t / period),
                                     np.cos(4 * np.pi * t / period)], 1), 30)
    source = RhythmicDmpSource(dmp, smoothing=0.1)
    builder = DiagramBuilder()
    builder.AddSystem(source)
    log = LogVectorOutput(source.GetOutputPort("desired_state"), builder, 0.001)
    simulator = Simulator(builder.Build())
    simulator.get_mutable_integrator().set_target_accuracy(1e-5)
    simulator.AdvanceTo(1.6)
    logged = log.FindLog(simulator.get_context()).data().T
    rollout = dmp.Rollout(np.arange(len(logged)) * 0.001)
    np.testing.assert_allclose(logged[:, :2], rollout.position, atol=2e-4)
    context = source.GetMyMutableContextFromRoot(simulator.get_mutable_context())
    source.SetFrequency(context, 2.5)
    source.SetAmplitude(context, 0.5)
    simulator.AdvanceTo(4.0)
    logged = log.FindLog(simulator.get_context()).data().T
    steps = np.abs(np.diff(logged, axis=0))
    switch = 1600
    # Across the switch, position and velocity move no more than they do anyway.
    assert np.all(steps[switch - 2:switch + 2].max(0) <= 1.05 * steps.max(0))
    # After it the cycle has the new period and half the size.
    late = logged[-2000:, 0]
    crossings = np.flatnonzero((late[:-1] < 0) & (late[1:] >= 0))
    np.testing.assert_allclose(np.diff(crossings) * 0.001, 0.4, atol=2e-3)
    np.testing.assert_allclose(late.max(), 0.5 * np.sin(np.pi / 2), atol=2e-2)


def test_both_sources_convert_to_autodiff():
    DmpSource(Imitate(T, DEMONSTRATION, 6)).ToAutoDiffXd()
    t = np.arange(0.0, 1.0, 0.01)
    RhythmicDmpSource(ImitatePeriod(t, np.sin(2 * np.pi * t), 8)).ToAutoDiffXd()


def test_a_source_of_a_cut_demonstration_starts_moving_as_the_rollout_does():
    t = np.arange(0.0, 1.0005, 0.001)
    demo = np.stack([0.3 * t + 0.2 * np.sin(3 * t), MINIMUM_JERK], 1)  # 0.9 rad/s, rest
    dmp = Imitate(t, demo, 20)
    _, logged = _Run(DmpSource(dmp), 1.0)
    rollout = dmp.Rollout(t)
    np.testing.assert_allclose(logged[0, 2:], [0.9, 0.0], atol=1e-4)  # ẏ(0)
    np.testing.assert_allclose(logged[:, :2], rollout.position, atol=1e-5)
