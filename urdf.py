"""What drakeloop reads from a URDF itself (Drake and pinocchio parse the rest),
and the units a joint's signals carry: one place for both.

Joint types are "revolute" (continuous joints too) or "prismatic".
"""

import tempfile
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import NamedTuple

import numpy as np

from drakeloop.errors import DidYouMean, ScenarioError

WORLD = "world"  # the link name both Drake and pinocchio read as the world
DRAKE_NAMESPACE = "http://drake.mit.edu"  # of the `drake:` tags in a URDF
XACRO_NAMESPACE = "http://www.ros.org/wiki/xacro"


def CheckUrdf(urdf: Path) -> ET.Element:
    """The root of the URDF at `urdf`; refuses a file that is not one."""
    return _Root(urdf)


def _Root(urdf: Path) -> ET.Element:
    try:
        root = ET.parse(urdf).getroot()
    except (ET.ParseError, OSError) as e:
        raise ScenarioError(f"robot: {urdf} cannot be read as a URDF: {e}") from None
    if root.tag != "robot":
        raise ScenarioError(f"robot: {urdf} is not a URDF (its root is <{root.tag}>, "
                            "not <robot>)")
    return root


class JointUnits(NamedTuple):
    position: str  # "m" | "rad"
    effort: str  # "N" | "N·m"


def UnitsOf(joint_type: str) -> JointUnits:
    """The position and effort units of a joint of `joint_type`."""
    return JointUnits("m", "N") if joint_type == "prismatic" else JointUnits("rad", "N·m")


def UrdfJoints(urdf: Path) -> list[tuple[str, str]]:
    """(name, type) of the one-DoF joints, in file order (continuous = revolute)."""
    out = []
    for joint in _Root(urdf).findall("joint"):
        kind = joint.get("type")
        if kind in ("revolute", "continuous", "prismatic"):
            out.append((joint.get("name"),
                        "prismatic" if kind == "prismatic" else "revolute"))
    return out


def RootLink(urdf: Path) -> str:
    """The one link that is no joint's child."""
    root = _Root(urdf)
    children = {j.find("child").get("link") for j in root.findall("joint")}
    links = [link.get("name") for link in root.findall("link")
             if link.get("name") not in children]
    if len(links) != 1:
        raise ScenarioError(f"robot: {urdf} must have one root link, has {links}")
    return links[0]


def ReflectedInertia(urdf: Path, joints: list[str]) -> np.ndarray:
    """(n,) rotor_inertia · gear_ratio² per joint (kg·m²) from the transmissions'
    `drake:rotor_inertia` and `drake:gear_ratio`, 0 where none is given."""
    armature = np.zeros(len(joints))
    root = _Root(urdf)
    for transmission in root.iter("transmission"):
        joint = transmission.find("joint")
        actuator = transmission.find("actuator")
        if joint is None or actuator is None or joint.get("name") not in joints:
            continue
        values = {}
        for child in actuator:
            drake = child.tag.startswith(f"{{{DRAKE_NAMESPACE}}}")
            tag = child.tag.split("}")[-1]
            if drake and tag in ("rotor_inertia", "gear_ratio"):
                values[tag] = float(child.get("value"))
        armature[joints.index(joint.get("name"))] = (
            values.get("rotor_inertia", 0.0) * values.get("gear_ratio", 1.0) ** 2)
    return armature


def WithWorldDeclared(urdf: Path) -> Path:
    """`urdf` itself, or, where a joint's parent is a `world` link the file does not
    declare (as Drake's own models do: Drake loads them, pinocchio's URDF parser
    refuses them), a copy that declares `<link name="world"/>` (`_Copy`); the file
    itself is never modified."""
    root = _Root(urdf)
    declared = {link.get("name") for link in root.findall("link")}
    parents = {j.find("parent").get("link") for j in root.findall("joint")
               if j.find("parent") is not None}
    if WORLD not in parents or WORLD in declared:
        return Path(urdf)
    tree = ET.parse(urdf)
    tree.getroot().insert(0, ET.Element("link", name=WORLD))
    return _Copy(tree, urdf)


def ExpandXacro(xacro_file: Path, arguments: dict) -> Path:
    """The URDF a .xacro describes, with `arguments` (name → value, as
    `name:=value` on xacro's command line), expanded by the `xacro` package
    (ROS's own, from PyPI: no ROS installation) into a copy (`_Copy`; includes
    and meshes resolved from the file's folder).

    Raises:
        ScenarioError: xacro refused the file (an undefined argument, a missing
            include, `$(find pkg)` without ROS), naming the file and its words.
    """
    import xacro
    try:
        document = xacro.process_file(str(xacro_file), mappings={
            str(k): str(v).lower() if isinstance(v, bool) else str(v)
            for k, v in arguments.items()})
    except Exception as e:  # xacro's XacroException, and its parser's errors
        raise ScenarioError(f"robot: {xacro_file}: xacro cannot expand it: "
                            f"{' '.join(str(e).split())}") from None
    declared = set()
    for path in [str(xacro_file), *xacro.all_includes]:
        for element in ET.parse(path).getroot().iter(f"{{{XACRO_NAMESPACE}}}arg"):
            declared.add(element.get("name"))
    for name in arguments:
        if name not in declared:
            raise ScenarioError(f"robot_args.{name}: {xacro_file} declares no such "
                                f"argument{DidYouMean(name, declared)}; it declares "
                                f"{sorted(declared)}")
    tree = ET.ElementTree(ET.fromstring(document.toxml()))
    stem = Path(xacro_file).stem  # arm.urdf.xacro → arm.urdf; arm.xacro → arm.urdf
    return _Copy(tree, xacro_file, name=stem if stem.endswith(".urdf") else f"{stem}.urdf")


def WithoutJointDynamics(urdf: Path) -> Path:
    """A copy of `urdf` without its joints' <dynamics> (damping, friction)
    (`_Copy`); the file itself is never modified."""
    _Root(urdf)
    tree = ET.parse(urdf)
    for joint in tree.getroot().iter("joint"):
        for dynamics in joint.findall("dynamics"):
            joint.remove(dynamics)
    return _Copy(tree, urdf)


def _Copy(tree: ET.ElementTree, urdf: Path, name: str | None = None) -> Path:
    """`tree` written to a temporary folder under `urdf`'s name (or `name`), its
    relative mesh paths made absolute (resolved from `urdf`'s folder) so that they
    still load; `package://` and other URIs are kept."""
    # ElementTree would write Drake's tags as `ns0:rotor_inertia`, which Drake's
    # parser does not read: keep their prefix
    ET.register_namespace("drake", DRAKE_NAMESPACE)
    folder = Path(urdf).resolve().parent
    for mesh in tree.getroot().iter("mesh"):
        filename = mesh.get("filename", "")
        if filename and "://" not in filename and not Path(filename).is_absolute():
            mesh.set("filename", str(folder / filename))
    out = Path(tempfile.mkdtemp(prefix="drakeloop_urdf_")) / (name or Path(urdf).name)
    tree.write(out)
    return out
