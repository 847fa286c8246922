"""Robot descriptions in the forms they ship: where `package://` URIs point, and
MJCF (MuJoCo) and SDFormat models written out as the equivalent URDF.

The rest of drakeloop reads URDF (`drakeloop.urdf`, pinocchio's parser, Drake's);
an MJCF or SDFormat file is parsed once by Drake's own parser and written as a
URDF copy with the same bodies, inertias, joints (in the file's order), limits,
damping, rotor inertias and visual shapes, so that every verb that takes a
robot takes these too, and pinocchio's inverse dynamics of the copy is Drake's
of the original to round-off (tests). Our own code, not a library's: neither
Drake nor pinocchio writes URDF.
"""

import math
import os
import tempfile
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

from drakeloop.errors import ScenarioError

# What Drake's parser reads each as (by the file's extension).
MJCF_SUFFIXES = (".xml", ".mjcf")
SDFORMAT_SUFFIXES = (".sdf",)
DRAKE_NAMESPACE = "http://drake.mit.edu"


def PopulatePackages(package_map, robot_file: Path, packages: dict | None = None) -> None:
    """Tells Drake's `package_map` where the `package://` URIs of `robot_file`
    point, from (first to last, the first naming a package wins) `packages`
    (name → folder, the scenario's `robot_packages`), the `package.xml` files
    in the folders above the file, and `ROS_PACKAGE_PATH`.

    Raises:
        ScenarioError: a folder of `packages` that does not exist.
    """
    for name, folder in (packages or {}).items():
        if not Path(folder).is_dir():
            raise ScenarioError(f"robot_packages.{name}: '{folder}' is not a folder")
        package_map.Add(str(name), str(Path(folder).resolve()))
    for folder in Path(robot_file).resolve().parents:  # Drake 1.51 has no crawler
        manifest = folder / "package.xml"
        if manifest.is_file():
            name = _PackageName(manifest)
            if name and not package_map.Contains(name):
                package_map.AddPackageXml(str(manifest))
    if os.environ.get("ROS_PACKAGE_PATH"):
        package_map.PopulateFromRosPackagePath()


def _PackageName(manifest: Path) -> str | None:
    try:
        element = ET.parse(manifest).getroot().find("name")
    except (ET.ParseError, OSError):
        return None  # not ours to judge: Drake reads the ones it needs
    return element.text.strip() if element is not None and element.text else None


def UnknownPackageHint(message: str) -> str:
    """Drake's parser's words, and where a package it did not find can be given."""
    words = " ".join(message.split())
    if "unknown package" not in words:
        return words
    return (f"{words} (give it in robot_packages: {{name: folder}}, put its package.xml "
            "in a folder above the file, or set ROS_PACKAGE_PATH)")


def IsUrdfConvertible(path: Path) -> bool:
    return Path(path).suffix.lower() in MJCF_SUFFIXES + SDFORMAT_SUFFIXES


def AsUrdf(path: Path, packages: dict | None = None) -> Path:
    """The URDF equivalent of the MJCF or SDFormat model at `path`, written to a
    temporary folder (the file itself is never modified).

    Written: every body as a link (its mass, centre of mass and rotational
    inertia re-expressed in its joint's frame, as a URDF link frame must be),
    every revolute, prismatic and weld joint (origin, axis, position and velocity
    limits, the actuator's effort limit, damping; a limit not given as 0), each
    actuator's rotor inertia and gear ratio (a `<transmission>` with Drake's
    tags; MJCF's `armature` is Drake's rotor inertia), and the bodies' visual
    boxes, spheres, cylinders, capsules (a cylinder and two spheres) and meshes.
    Collision shapes are not written: a joint loop has no contact, and shapes
    that overlap in the original would otherwise touch.

    Raises:
        ScenarioError: Drake cannot parse the file; a joint of another type (a
            floating base, a ball joint, ...); two bodies of one name.
    """
    from pydrake.multibody.parsing import Parser
    from pydrake.multibody.plant import AddMultibodyPlantSceneGraph
    from pydrake.systems.framework import DiagramBuilder
    path = Path(path)
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlantSceneGraph(builder, 0.0)
    parser = Parser(plant)
    PopulatePackages(parser.package_map(), path, packages)
    try:
        parser.AddModels(str(path))
        plant.Finalize()
    except RuntimeError as e:
        raise ScenarioError(f"robot: Drake cannot load {path}: "
                            f"{UnknownPackageHint(str(e))}") from None
    robot = ET.Element("robot", name=path.stem)
    robot.set("xmlns:drake", DRAKE_NAMESPACE)
    _Links(robot, plant, scene_graph.model_inspector(), path)
    _Joints(robot, plant, path)
    out = Path(tempfile.mkdtemp(prefix="drakeloop_urdf_")) / f"{path.stem}.urdf"
    ET.ElementTree(robot).write(out)
    return out


def _Bodies(plant):
    from pydrake.multibody.tree import BodyIndex
    return [plant.get_body(BodyIndex(i)) for i in range(1, plant.num_bodies())]


def _JointsInOrder(plant):
    from pydrake.multibody.tree import JointIndex
    return [plant.get_joint(JointIndex(i)) for i in range(plant.num_joints())]


def _LinkFrames(plant, path) -> dict:
    """X_BL per body B: its URDF link frame L, the frame its inbound joint moves
    (the body frame where no joint is inbound)."""
    frames = {}
    for joint in _JointsInOrder(plant):
        child = joint.child_body()
        if child.index() in frames:
            raise ScenarioError(f"robot: {path}: body '{child.name()}' is the child of "
                                "two joints (a closed chain URDF cannot hold)")
        frames[child.index()] = joint.frame_on_child().GetFixedPoseInBodyFrame()
    return frames


def _Links(robot, plant, inspector, path):
    from pydrake.math import RigidTransform
    names = set()
    frames = _LinkFrames(plant, path)
    ET.SubElement(robot, "link", name=plant.world_body().name())
    for body in _Bodies(plant):
        if body.name() in names:
            raise ScenarioError(f"robot: {path}: two bodies named '{body.name()}' (a URDF "
                                "link's name is unique)")
        names.add(body.name())
        link = ET.SubElement(robot, "link", name=body.name())
        X_LB = frames.get(body.index(), RigidTransform()).inverse()
        M = body.default_spatial_inertia()
        mass = M.get_mass()
        if mass > 0:
            com = M.get_com()
            I_cm = M.CalcRotationalInertia().ShiftToCenterOfMass(mass, com)
            I = I_cm.ReExpress(X_LB.rotation()).CopyToFullMatrix3()
            inertial = ET.SubElement(link, "inertial")
            ET.SubElement(inertial, "origin", xyz=_Numbers(X_LB @ com), rpy="0 0 0")
            ET.SubElement(inertial, "mass", value=repr(float(mass)))
            ET.SubElement(inertial, "inertia", **{
                f"i{a}{b}": repr(float(I[i, j])) for (a, i), (b, j) in
                ((("x", 0), ("x", 0)), (("x", 0), ("y", 1)), (("x", 0), ("z", 2)),
                 (("y", 1), ("y", 1)), (("y", 1), ("z", 2)), (("z", 2), ("z", 2)))})
        for k, geometry in enumerate(plant.GetVisualGeometriesForBody(body)):
            X_LG = X_LB @ inspector.GetPoseInFrame(geometry)
            colour = _Colour(inspector, geometry)
            for X, shape in _UrdfShapes(inspector.GetShape(geometry)):
                visual = ET.SubElement(link, "visual")
                _Origin(visual, X_LG @ X)
                shape_element = ET.SubElement(visual, "geometry")
                shape_element.append(shape)
                if colour is not None:
                    material = ET.SubElement(visual, "material", name=f"{body.name()}_{k}")
                    ET.SubElement(material, "color", rgba=_Numbers(colour))


def _UrdfShapes(shape):
    """[(X_GS, <shape> element)]: one URDF shape per Drake shape, a capsule as a
    cylinder and its two end spheres; none for a shape URDF has no word for."""
    from pydrake.geometry import Box, Capsule, Convex, Cylinder, Mesh, Sphere
    from pydrake.math import RigidTransform
    here = RigidTransform()
    if isinstance(shape, Box):
        return [(here, ET.Element("box", size=_Numbers(shape.size())))]
    if isinstance(shape, Sphere):
        return [(here, ET.Element("sphere", radius=repr(shape.radius())))]
    if isinstance(shape, Cylinder):
        return [(here, ET.Element("cylinder", radius=repr(shape.radius()),
                                  length=repr(shape.length())))]
    if isinstance(shape, Capsule):
        r, h = shape.radius(), shape.length()
        return [(here, ET.Element("cylinder", radius=repr(r), length=repr(h))),
                (RigidTransform([0, 0, h / 2]), ET.Element("sphere", radius=repr(r))),
                (RigidTransform([0, 0, -h / 2]), ET.Element("sphere", radius=repr(r)))]
    if isinstance(shape, Mesh | Convex):
        return [(here, ET.Element("mesh", filename=shape.source().path().as_posix(),
                                  scale=_Numbers(shape.scale3())))]
    return []


def _Colour(inspector, geometry):
    properties = inspector.GetIllustrationProperties(geometry)
    if properties is None or not properties.HasProperty("phong", "diffuse"):
        return None
    rgba = properties.GetProperty("phong", "diffuse")
    return [rgba.r(), rgba.g(), rgba.b(), rgba.a()]


def _Joints(robot, plant, path):
    from pydrake.math import RigidTransform
    from pydrake.multibody.tree import PrismaticJoint, RevoluteJoint, WeldJoint
    frames = _LinkFrames(plant, path)
    actuators = {}
    for index in plant.GetJointActuatorIndices():
        actuator = plant.get_joint_actuator(index)
        actuators[actuator.joint().index()] = actuator
    for joint in _JointsInOrder(plant):
        if not isinstance(joint, RevoluteJoint | PrismaticJoint | WeldJoint):
            raise ScenarioError(f"robot: {path}: joint '{joint.name()}' is a "
                                f"{joint.type_name()} joint; revolute, prismatic and "
                                "fixed ones are written as URDF")
        parent = joint.parent_body()
        X_LpP = frames.get(parent.index(), RigidTransform()).inverse()
        X_LpJ = X_LpP @ joint.frame_on_parent().GetFixedPoseInBodyFrame()
        kind = {RevoluteJoint: "revolute", PrismaticJoint: "prismatic",
                WeldJoint: "fixed"}[type(joint)]
        element = ET.SubElement(robot, "joint", name=joint.name(), type=kind)
        if isinstance(joint, WeldJoint):
            X_LpJ = X_LpJ @ joint.X_FM()
        _Origin(element, X_LpJ)
        ET.SubElement(element, "parent", link=parent.name())
        ET.SubElement(element, "child", link=joint.child_body().name())
        if kind == "fixed":
            continue
        axis = joint.revolute_axis() if kind == "revolute" else joint.translation_axis()
        ET.SubElement(element, "axis", xyz=_Numbers(axis))
        lower, upper = joint.position_lower_limits()[0], joint.position_upper_limits()[0]
        if kind == "revolute" and not (math.isfinite(lower) or math.isfinite(upper)):
            element.set("type", "continuous")
        actuator = actuators.get(joint.index())
        effort = actuator.effort_limit() if actuator is not None else math.inf
        ET.SubElement(element, "limit", lower=repr(float(lower)), upper=repr(float(upper)),
                      velocity=_Limit(joint.velocity_upper_limits()[0]), effort=_Limit(effort))
        damping = float(joint.default_damping_vector()[0])
        if damping:
            ET.SubElement(element, "dynamics", damping=repr(damping))
        if actuator is not None and actuator.default_rotor_inertia():
            _Transmission(robot, joint.name(), actuator)


def _Limit(value) -> str:
    """A speed or effort limit; none (infinite) as 0, URDF's "not given", which
    urdfdom requires to be a finite number."""
    return repr(float(value)) if math.isfinite(value) else "0"


def _Transmission(robot, joint, actuator):
    transmission = ET.SubElement(robot, "transmission", name=f"{joint}_transmission")
    ET.SubElement(transmission, "type").text = "transmission_interface/SimpleTransmission"
    ET.SubElement(ET.SubElement(transmission, "joint", name=joint), "hardwareInterface"
                  ).text = "hardware_interface/EffortJointInterface"
    motor = ET.SubElement(transmission, "actuator", name=actuator.name())
    ET.SubElement(motor, "drake:rotor_inertia", value=repr(actuator.default_rotor_inertia()))
    ET.SubElement(motor, "drake:gear_ratio", value=repr(actuator.default_gear_ratio()))


def _Origin(element, X):
    from pydrake.math import RollPitchYaw
    ET.SubElement(element, "origin", xyz=_Numbers(X.translation()),
                  rpy=_Numbers(RollPitchYaw(X.rotation()).vector()))


def _Numbers(values) -> str:
    return " ".join(repr(float(v)) for v in np.asarray(values, float))
