"""The strike diagram: wired by name, and the ball flies as a projectile from
where the paddle left it to where the rollout says it landed."""

import numpy as np
from pydrake.systems.analysis import Simulator

from drakeloop.diagrams.scenario import LoadScenario
from drakeloop.diagrams.strike.strike import Strike

GRAVITY = 9.81


def test_the_demonstrated_swing_launches_the_ball_on_a_ballistic_flight():
    station = LoadScenario("arm6_strike").setup
    strike = Strike(station)
    names = {strike.diagram.GetSystems()[i].get_name()
             for i in range(len(strike.diagram.GetSystems()))}
    assert {"primitive", "controller", "plant"} <= names
    landing = strike.Landing()
    assert landing.hit and 0.6 < landing.time < station.flight_limit
    # Mid-flight state, then the landing by hand: z(t) = z₀ + v_z t − g t²/2 = r.
    simulator = Simulator(strike.diagram, strike.Context())
    simulator.AdvanceTo(landing.time - 0.12)
    plant_context = strike.plant.GetMyContextFromRoot(simulator.get_context())
    ball = strike.plant.GetBodyByName("ball")
    p = strike.plant.EvalBodyPoseInWorld(plant_context, ball).translation()
    v = strike.plant.EvalBodySpatialVelocityInWorld(plant_context, ball).translational()
    a, b, c = -GRAVITY / 2, v[2], p[2] - station.ball_radius
    t = (-b - np.sqrt(b * b - 4 * a * c)) / (2 * a)
    np.testing.assert_allclose(t, 0.12, atol=2e-3)
    np.testing.assert_allclose(landing.point, p[:2] + v[:2] * t, atol=5e-3)
    q = strike.plant.GetPositions(plant_context, strike.plant.GetModelInstanceByName("arm6"))
    assert q[0] > 0.3  # the pan has swung through the ball (at 0.2 rad) from -0.7
