"""The insertion task's gear stage (issue 22's stretch variant): a sun gear on the
flange, to be pushed down onto three free planets.

Pin gears (lantern gears): each gear is a hub with round pins on its pitch circle,
every pin a capsule, so the rounded tips act as the chamfer that guides a pin
landing on a pin aside. The planets turn freely on revolute joints about the
vertical (their model instance, `gear_stage`), so a sun that meets them in any
phase turns them into mesh as it goes down; the sun's hub and pins are rigid
hydroelastic, the planets and the carrier plate compliant (the fixture's
material). Where the hole fixture's fields apply: `hole.position` and the
offsets place the carrier's centre, `hole.fixture_height` is the planets' top
and `hole.depth` their face width (and the sun's), down to the carrier plate.
"""

import math

import numpy as np
from pydrake.geometry import (
    AddContactMaterial,
    AddRigidHydroelasticProperties,
    Box,
    Capsule,
    Cylinder,
    ProximityProperties,
)
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.plant import CoulombFriction
from pydrake.multibody.tree import FixedOffsetFrame, RevoluteJoint, SpatialInertia

from drakeloop.diagrams.contact.contact_station import ROBOTS
from drakeloop.diagrams.insertion.hole_fixture import BelievedTop, CompliantProperties
from drakeloop.diagrams.insertion.insertion_station import (
    SUN_FACE_BOTTOM,
    InsertionStation,
    PlanetPitchRadius,
)

PLANETS = 3
STEEL_DENSITY = 7850.0  # kg/m³, of the planets
PLATE_GAP = 0.001  # m, between the planets' bottom and the carrier plate
PIN_RESOLUTION = 0.5  # of a pin's radius: the hydroelastic meshes' resolution hint
PLANET_COLOUR = np.array([0.35, 0.55, 0.35, 1.0])
SUN_COLOUR = np.array([0.6, 0.62, 0.66, 1.0])


def _Rigid(contact, resolution_hint) -> ProximityProperties:
    props = ProximityProperties()
    AddContactMaterial(friction=CoulombFriction(contact.friction, contact.friction),
                       properties=props)
    AddRigidHydroelasticProperties(resolution_hint=resolution_hint, properties=props)
    return props


def _AddGear(plant, body, X_BC, pitch_radius, pins, scenario, props, colour, name):
    """A hub and `pins` capsule pins on `body`, the gear's bottom face centred at
    `X_BC` (its z up the gear's axis), `hole.depth` tall."""
    gear = scenario.gear
    height = scenario.hole.depth
    hub = Cylinder(pitch_radius - gear.pin_radius - gear.clearance, height)
    X_BH = X_BC @ RigidTransform([0.0, 0.0, height / 2])
    plant.RegisterCollisionGeometry(body, X_BH, hub, f"{name}_hub", props)
    plant.RegisterVisualGeometry(body, X_BH, hub, f"{name}_hub", colour)
    pin = Capsule(gear.pin_radius, height - 2 * gear.pin_radius)
    for i in range(pins):
        angle = 2 * math.pi * i / pins
        X_BP = X_BC @ RigidTransform([pitch_radius * math.cos(angle),
                                      pitch_radius * math.sin(angle), height / 2])
        plant.RegisterCollisionGeometry(body, X_BP, pin, f"{name}_pin_{i}", props)
        plant.RegisterVisualGeometry(body, X_BP, pin, f"{name}_pin_{i}", colour)


def AddGearStage(plant, scenario: InsertionStation) -> np.ndarray:
    """Registers the sun's hub and pins on the arm's tool body (its bottom face
    at the tool frame, pointing down the tool's z), and adds the carrier plate
    (anchored) and the three planets on their joints, their top at
    `hole.fixture_height`, `gear.planet_turn` pin pitches turned (planet k a
    further k/3). Returns the believed carrier centre at the planets' top, m in
    W (where the arm starts above)."""
    hole, gear, contact = scenario.hole, scenario.gear, scenario.fixture
    hint = PIN_RESOLUTION * gear.pin_radius
    tool = plant.GetBodyByName(ROBOTS[scenario.robot].tool_body)
    X_TS = RigidTransform(RotationMatrix.MakeXRotation(math.pi),
                          [0.0, 0.0, SUN_FACE_BOTTOM])
    _AddGear(plant, tool, X_TS, gear.sun_pitch_radius, gear.sun_pins, scenario,
             _Rigid(contact, hint), SUN_COLOUR, "sun")

    stage = plant.AddModelInstance("gear_stage")
    world = plant.world_body()
    compliant = CompliantProperties(contact, hint)
    centre = np.asarray(hole.position) + [hole.offset_x, hole.offset_y]
    planet_radius = PlanetPitchRadius(gear)
    distance = gear.sun_pitch_radius + planet_radius
    floor = hole.fixture_height - hole.depth - PLATE_GAP
    plate = Box(2 * (distance + planet_radius + gear.pin_radius),
                2 * (distance + planet_radius + gear.pin_radius), floor)
    X_WF = RigidTransform([*centre, floor / 2])
    plant.RegisterCollisionGeometry(world, X_WF, plate, "carrier_plate", compliant)
    plant.RegisterVisualGeometry(world, X_WF, plate, "carrier_plate", PLANET_COLOUR)
    outer = planet_radius + gear.pin_radius
    mass = STEEL_DENSITY * math.pi * outer ** 2 * hole.depth
    pitch_angle = 2 * math.pi / gear.planet_pins
    for k in range(PLANETS):
        around = 2 * math.pi * k / PLANETS
        axis = plant.AddFrame(FixedOffsetFrame(
            f"planet_axis_{k}", plant.world_frame(), RigidTransform(
                [centre[0] + distance * math.cos(around),
                 centre[1] + distance * math.sin(around),
                 hole.fixture_height - hole.depth])))
        planet = plant.AddRigidBody(f"planet_{k}", stage, SpatialInertia.SolidCylinderWithMass(
            mass, outer, hole.depth, [0.0, 0.0, 1.0]).Shift([0.0, 0.0, -hole.depth / 2]))
        _AddGear(plant, planet, RigidTransform(), planet_radius, gear.planet_pins,
                 scenario, compliant, PLANET_COLOUR, f"planet_{k}")
        joint = plant.AddJoint(RevoluteJoint(
            f"planet_joint_{k}", axis, planet.body_frame(), [0.0, 0.0, 1.0],
            damping=gear.planet_damping))
        joint.set_default_angle((gear.planet_turn + k / PLANETS) * pitch_angle)
    return BelievedTop(scenario)
