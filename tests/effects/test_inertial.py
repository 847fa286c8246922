"""Physical consistency of inertial parameters, by hand-computed bodies."""

import numpy as np
import pytest

from drakeloop.effects.inertial import PseudoInertia


def _Parameters(mass, com, inertia_about_origin):
    I = inertia_about_origin
    return np.array([mass, *(mass * np.asarray(com)), I[0, 0], I[0, 1], I[1, 1],
                     I[0, 2], I[1, 2], I[2, 2]])


def test_a_box_is_physical_and_its_pseudo_inertia_holds_its_second_moments():
    """A 2 kg box 0.3 × 0.2 × 0.1 m centred at the origin: ∫x² dm = m·a²/12."""
    m, (a, b, c) = 2.0, (0.3, 0.2, 0.1)
    inertia = m / 12 * np.diag([b * b + c * c, a * a + c * c, a * a + b * b])
    J = PseudoInertia(_Parameters(m, [0, 0, 0], inertia))
    np.testing.assert_allclose(np.diag(J)[:3], m / 12 * np.array([a * a, b * b, c * c]))
    assert J[3, 3] == m
    assert np.min(np.linalg.eigvalsh(J)) > 0


def test_inertia_breaking_the_triangle_inequality_is_not_physical():
    """Izz > Ixx + Iyy: no distribution of mass has it (∫z² dm would be < 0)."""
    J = PseudoInertia(_Parameters(1.0, [0, 0, 0], np.diag([0.01, 0.01, 0.03])))
    assert np.min(np.linalg.eigvalsh(J)) < 0


def test_a_centre_of_mass_beyond_the_mass_distribution_is_not_physical():
    """A point mass at 0.2 m has ∫x² dm = m·0.04; less than that with the same
    first moment is impossible (the Schur complement of m goes negative)."""
    m, x = 1.0, 0.2
    point = m * x * x * np.diag([0.0, 1.0, 1.0])  # about the origin
    assert np.min(np.linalg.eigvalsh(PseudoInertia(_Parameters(m, [x, 0, 0], point)))) \
        > -1e-12
    less = 0.5 * point
    assert np.min(np.linalg.eigvalsh(PseudoInertia(_Parameters(m, [x, 0, 0], less)))) < 0


# A 2 kg arm hanging from a joint about y, its centre of mass 0.5 m below the
# axis (z), 0.01 kg·m² about it in every direction.
PENDULUM = """<?xml version="1.0"?>
<robot name="pendulum">
  <link name="base"/>
  <link name="arm">
    <inertial><origin xyz="0 0 -0.5"/><mass value="2.0"/>
      <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="swing" type="revolute">
    <parent link="base"/><child link="arm"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="100" velocity="10"/>
  </joint>
</robot>
"""
G = 9.81


def _PendulumPlant(tmp_path):
    """PENDULUM as a finalised continuous MultibodyPlant, its base welded."""
    from pydrake.multibody.parsing import Parser
    from pydrake.multibody.plant import MultibodyPlant

    urdf = tmp_path / "pendulum.urdf"
    urdf.write_text(PENDULUM)
    plant = MultibodyPlant(0.0)
    Parser(plant).AddModels(str(urdf))
    plant.WeldFrames(plant.world_frame(), plant.GetFrameByName("base"))
    plant.Finalize()
    return plant


def test_gravity_error_columns_are_the_effort_that_holds_a_first_moment(tmp_path):
    """Gravity on a first moment h (body frame) about y at angle q is the weight
    at p = R_y(q)·h/m: holding it takes −g·(cos q·h_x + sin q·h_z), at any
    velocity and acceleration; a mass at the origin (on the axis) takes none."""
    from types import SimpleNamespace

    from drakeloop.effects.inertial import GravityError
    from drakeloop.optimisation.gap.inverse import InverseDynamicsModel, Motion

    urdf = tmp_path / "pendulum.urdf"
    urdf.write_text(PENDULUM)
    problem = SimpleNamespace(model=InverseDynamicsModel(urdf, gravity=(0, 0, -G)))
    q = np.array([[-0.7], [0.2], [1.1]])
    motion = Motion(q, np.array([[0.5], [-2.0], [1.0]]), np.array([[3.0], [0.0], [-4.0]]))
    columns = GravityError("arm").Columns(problem, {}, motion)[:, 0, :]
    expected = np.stack([np.zeros(3), -G * np.cos(q[:, 0]), np.zeros(3),
                         -G * np.sin(q[:, 0])], axis=1)
    np.testing.assert_allclose(columns, expected, atol=1e-12)


def test_gravity_error_moves_mass_and_centre_of_mass_and_keeps_the_central_inertia(
        tmp_path):
    """+0.4 kg and +0.1 kg·m along x: 2.4 kg with its centre of mass at
    (0.1, 0, −1.0)/2.4 m, still 0.01 kg·m² about it; gravity's torque on the
    plant at q changes by g·cos q·0.1, the negative of what the inverse model's
    column says holding it takes."""
    from types import SimpleNamespace

    from drakeloop.effects.inertial import GravityError

    plant = _PendulumPlant(tmp_path)
    context = plant.CreateDefaultContext()
    q = 0.6
    plant.SetPositions(context, [q])
    before = plant.CalcGravityGeneralizedForces(context)[0]
    GravityError("arm").Insert(SimpleNamespace(plant=plant)).Set(
        context, dict(mass=0.4, first_moment_x=0.1, first_moment_y=0.0,
                      first_moment_z=0.0))
    body = plant.GetBodyByName("arm")
    inertia = body.CalcSpatialInertiaInBodyFrame(context)
    assert inertia.get_mass() == pytest.approx(2.4)
    np.testing.assert_allclose(inertia.get_com(), np.array([0.1, 0.0, -1.0]) / 2.4,
                               atol=1e-12)
    central = inertia.Shift(inertia.get_com()).CalcRotationalInertia()
    np.testing.assert_allclose(central.CopyToFullMatrix3(), 0.01 * np.eye(3), atol=1e-12)
    # Gravity's generalized force is what holding it takes, negated.
    after = plant.CalcGravityGeneralizedForces(context)[0]
    assert after - before == pytest.approx(G * np.cos(q) * 0.1, rel=1e-9)


def test_a_gravity_error_that_leaves_no_mass_is_refused_by_its_field(tmp_path):
    from types import SimpleNamespace

    from drakeloop.effects.inertial import GravityError
    from drakeloop.errors import ScenarioError

    plant = _PendulumPlant(tmp_path)
    handle = GravityError("arm").Insert(SimpleNamespace(plant=plant))
    with pytest.raises(ScenarioError, match="parameters.mass -2.5 kg"):
        handle.Set(plant.CreateDefaultContext(), dict(
            mass=-2.5, first_moment_x=0.0, first_moment_y=0.0, first_moment_z=0.0))


def test_mass_model_error_sets_each_body_it_names(tmp_path):
    """On the pendulum's one body, the change a 0.5 kg point mass at its centre
    of mass (0, 0, −0.5) m makes: +0.5 kg, −0.25 kg·m along z and
    0.5·0.5² = +0.125 kg·m² about x and y (about the body origin). The body is
    then 2.5 kg, its centre of mass where it was, 0.01 kg·m² about it."""
    from types import SimpleNamespace

    from drakeloop.effects.inertial import INERTIAL_NAMES, MassModelError

    plant = _PendulumPlant(tmp_path)
    context = plant.CreateDefaultContext()
    change = dict.fromkeys(INERTIAL_NAMES, 0.0) | dict(
        mass=0.5, first_moment_z=-0.25, inertia_xx=0.125, inertia_yy=0.125)
    effect = MassModelError("arm")
    assert [p.name for p in effect.parameters] == [f"arm.{n}" for n in INERTIAL_NAMES]
    effect.Insert(SimpleNamespace(plant=plant)).Set(
        context, {f"arm.{n}": v for n, v in change.items()})
    inertia = plant.GetBodyByName("arm").CalcSpatialInertiaInBodyFrame(context)
    assert inertia.get_mass() == pytest.approx(2.5)
    np.testing.assert_allclose(inertia.get_com(), [0.0, 0.0, -0.5], atol=1e-12)
    central = inertia.Shift(inertia.get_com()).CalcRotationalInertia()
    np.testing.assert_allclose(central.CopyToFullMatrix3(), 0.01 * np.eye(3), atol=1e-12)


def test_mass_model_error_values_are_checked_against_its_bodies():
    """Its parameters are per body of its target: one of another body is named."""
    from drakeloop.effects import CheckEffectValues
    from drakeloop.effects.inertial import INERTIAL_NAMES
    from drakeloop.errors import InputError

    values = {f"{b}.{n}": 0.0 for b in ("link1", "link2") for n in INERTIAL_NAMES}
    CheckEffectValues("mass_model_error", values, "link1,link2")
    with pytest.raises(InputError, match="'link2.mass' is not a parameter"):
        CheckEffectValues("mass_model_error", values, "link1")
    with pytest.raises(InputError, match="needs 'link3.mass'"):
        CheckEffectValues("mass_model_error", values, "link1,link2,link3")


@pytest.mark.parametrize("name, key", [("inertial_error", "{n}"),
                                       ("mass_model_error", "arm.{n}")])
def test_an_inertial_correction_no_body_has_is_refused_naming_effect_and_body(
        tmp_path, name, key):
    """The pendulum's 2 kg arm (0.01 kg·m² about its centre of mass on each axis)
    given 0.05 kg·m² more about x only: its central moments 0.06, 0.01, 0.01
    break the triangle inequality (0.06 > 0.01 + 0.01), which Drake's
    IsPhysicallyValid refuses; so does a mass taken below zero. The refusal is
    one user error, never Drake's traceback."""
    from types import SimpleNamespace

    from drakeloop.effects import MakeEffect
    from drakeloop.effects.inertial import INERTIAL_NAMES, IsBody
    from drakeloop.errors import ScenarioError

    plant = _PendulumPlant(tmp_path)
    handle = MakeEffect(name, "arm").Insert(SimpleNamespace(plant=plant))
    change = dict.fromkeys(INERTIAL_NAMES, 0.0) | dict(inertia_xx=0.05)
    with pytest.raises(ScenarioError, match=rf"effects: {name} on arm leaves it a body "
                       r"that cannot exist: mass 2 kg with principal moments .*0\.06 "
                       r"kg·m², which no body has"):
        handle.Set(plant.CreateDefaultContext(),
                   {key.format(n=n): v for n, v in change.items()})
    with pytest.raises(ScenarioError, match=r"a mass of -0\.5 kg"):
        handle.Set(plant.CreateDefaultContext(), {key.format(n=n): v for n, v in (
            dict.fromkeys(INERTIAL_NAMES, 0.0) | dict(mass=-2.5)).items()})
    nominal = np.array([2.0, 0.0, 0.0, -1.0, 0.51, 0.0, 0.51, 0.0, 0.0, 0.01])
    assert IsBody(nominal)  # the arm itself, about its joint
    assert not IsBody(nominal + np.array([0, 0, 0, 0, 0.05, 0, 0, 0, 0, 0]))
