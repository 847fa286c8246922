"""What a gear's compliance may be named: lightly damped, by its damping ratio."""

from types import SimpleNamespace

from drakeloop.effects.transmission import JointElasticity


def test_a_compliance_damped_beyond_critical_is_not_a_gear():
    """k = 100 N·m/rad on 0.05 kg·m²: critical damping 2·√(k·I) = 4.47 N·m·s/rad."""
    problem = SimpleNamespace(joints=["joint"],
                              model=SimpleNamespace(LinkInertia=lambda j: 0.05))
    effect = JointElasticity("joint")
    assert effect.Unresolved(problem, dict(stiffness=100.0, damping=4.4)) is None
    reason = effect.Unresolved(problem, dict(stiffness=100.0, damping=4.6))
    assert reason is not None and "overdamped" in reason
