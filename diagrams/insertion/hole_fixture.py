"""The insertion task's fixture: a block with a round hole, compliant hydroelastic."""

import math

import numpy as np
from pydrake.geometry import (
    AddCompliantHydroelasticProperties,
    AddContactMaterial,
    Box,
    ProximityProperties,
)
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.plant import CoulombFriction

from drakeloop.diagrams.insertion.insertion_station import PEG_RADIUS, InsertionStation

FIXTURE_COLOUR = np.array([0.35, 0.55, 0.35, 1.0])


def CompliantProperties(contact, resolution_hint=0.01) -> ProximityProperties:
    """The fixture's material (`FixtureContact`), compliant hydroelastic, its
    meshes at `resolution_hint` (m)."""
    props = ProximityProperties()
    AddContactMaterial(dissipation=contact.dissipation, point_stiffness=1.0e6,
                       friction=CoulombFriction(contact.friction, contact.friction),
                       properties=props)
    props.AddProperty("material", "relaxation_time", contact.relaxation_time)
    AddCompliantHydroelasticProperties(
        resolution_hint=resolution_hint, hydroelastic_modulus=contact.hydroelastic_modulus,
        properties=props)
    return props


def AddHoleFixture(plant, scenario: InsertionStation) -> np.ndarray:
    """Registers the fixture on the world body (anchored), standing on z = 0 with
    its hole at the believed position plus the offset: `hole.sides` wall boxes
    around the hole (the inner faces a regular polygon whose inscribed circle is
    the peg's radius plus the clearance; each box runs past its polygon corners
    into its neighbours), and a floor under the hole. Returns the believed hole
    centre on the fixture's top face, m in W (where the arm starts above)."""
    hole, contact = scenario.hole, scenario.fixture
    props = CompliantProperties(contact)
    world = plant.world_body()
    H, T = hole.fixture_height, hole.wall_thickness
    R = PEG_RADIUS + hole.clearance
    centre = np.asarray(hole.position) + [hole.offset_x, hole.offset_y]
    half_angle = math.pi / hole.sides
    width = 2 * (R + T) * math.tan(half_angle)
    for k in range(hole.sides):
        angle = 2 * half_angle * k
        X_WB = RigidTransform(RotationMatrix.MakeZRotation(angle), [
            centre[0] + (R + T / 2) * math.cos(angle),
            centre[1] + (R + T / 2) * math.sin(angle), H / 2])
        box = Box(T, width, H)
        name = f"fixture_wall_{k}"
        plant.RegisterCollisionGeometry(world, X_WB, box, name, props)
        plant.RegisterVisualGeometry(world, X_WB, box, name, FIXTURE_COLOUR)
    floor = H - hole.depth
    X_WF = RigidTransform([*centre, floor / 2])
    box = Box(2 * (R + T), 2 * (R + T), floor)
    plant.RegisterCollisionGeometry(world, X_WF, box, "fixture_floor", props)
    plant.RegisterVisualGeometry(world, X_WF, box, "fixture_floor", FIXTURE_COLOUR)
    return BelievedTop(scenario)


def BelievedTop(scenario: InsertionStation) -> np.ndarray:
    """(3,) m in W: the believed hole centre on the fixture's top face."""
    return np.array([*scenario.hole.position, scenario.hole.fixture_height])
