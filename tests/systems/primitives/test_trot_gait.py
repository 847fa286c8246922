import numpy as np
import pytest

from drakeloop.systems.primitives.trot_gait import TrotGait


def test_a_quarter_period_in_one_pair_folds_by_lift_and_the_other_pushes():
    """f = 2 Hz, t = 1/8 s: φ = π/2, sin 1 for the legs of phase 0 (they fold
    by lift per unit of fold), sin −1 for the legs of phase π (they extend by
    push)."""
    fold = [0.0, 1.0, -2.0, 0.0, -1.0, 2.0]
    gait = TrotGait(fold, [0, 0, 0, 1, 1, 1], [0.0, np.pi], frequency=2.0, lift=0.3,
                    push=0.1)
    context = gait.CreateDefaultContext()
    context.SetTime(1 / 8)
    np.testing.assert_allclose(gait.GetOutputPort("offset").Eval(context),
                               [0.0, 0.3, -0.6, 0.0, 0.1, -0.2], atol=1e-12)
    np.testing.assert_allclose(gait.GetOutputPort("phase").Eval(context), [1.0, 0.0],
                               atol=1e-12)
    context.SetTime(1 / 8 + 1 / 4)  # half a period on: the pairs swap
    np.testing.assert_allclose(gait.GetOutputPort("offset").Eval(context),
                               [0.0, -0.1, 0.2, 0.0, -0.3, 0.6], atol=1e-12)


@pytest.mark.parametrize("time", [0.0, 0.25, 0.5])
def test_at_the_pairs_switch_every_leg_is_at_the_standing_pose(time):
    gait = TrotGait([1.0, 2.0], [0, 1], [0.0, np.pi], frequency=2.0, lift=0.3, push=0.3)
    context = gait.CreateDefaultContext()
    context.SetTime(time)
    np.testing.assert_allclose(gait.GetOutputPort("offset").Eval(context), 0.0, atol=1e-12)
