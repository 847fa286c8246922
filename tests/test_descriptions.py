"""MJCF and SDFormat robots written as URDF, and `package://` resolved, on
descriptions written here: each twin of a URDF written by hand gives the URDF's
inverse dynamics, and the gap workflow finds in a log of the URDF stand what it
finds with the URDF."""

import xml.etree.ElementTree as ET

import numpy as np
import pytest
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import MultibodyForces

from drakeloop.descriptions import AsUrdf
from drakeloop.errors import ScenarioError
from drakeloop.systems.robot_dynamics import PinocchioRobot

# A three-joint arm: a base welded 0.1 m up, a shoulder turned 0.5 rad about z,
# a forearm whose principal axes are tilted 30° about y, a slider.
ARM_MJCF = """<mujoco model="arm">
  <compiler angle="radian"/>
  <worldbody>
    <body name="base" pos="0 0 0.1">
      <geom type="box" size="0.1 0.1 0.05" mass="0"/>
      <body name="upper" pos="0 0 0.1" euler="0 0 0.5">
        <joint name="shoulder" type="hinge" axis="0 1 0" range="-2 2" damping="0.3"/>
        <inertial pos="0 0 0.2" mass="2.0" diaginertia="0.03 0.03 0.004"/>
        <geom type="capsule" fromto="0 0 0 0 0 0.4" size="0.04" mass="0"/>
        <body name="fore" pos="0 0 0.4">
          <joint name="elbow" type="hinge" axis="1 0 0" range="-2.5 2.5"/>
          <inertial pos="0.01 0 0.15" quat="0.96592583 0 0.25881905 0" mass="1.0"
                    diaginertia="0.01 0.012 0.002"/>
          <body name="slider" pos="0 0 0.3">
            <joint name="rail" type="slide" axis="0 0 1" range="0 0.1"/>
            <inertial pos="0 0 0" mass="0.3" diaginertia="0.001 0.001 0.001"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor joint="shoulder" ctrlrange="-40 40" ctrllimited="true"/>
    <motor joint="elbow" ctrlrange="-20 20" ctrllimited="true"/>
  </actuator>
</mujoco>
"""

# One robot three ways: a base welded to the world, a link swinging about y
# from 0.2 m up (its mass 1.5 kg 0.25 m out along x, inertia tilted), a second
# link at its end sliding along its x. The SDFormat file places each joint in
# its child link's frame 0.05 m off the link's origin, so that the URDF link
# frames are not Drake's body frames.
TWIN_URDF = """<?xml version="1.0"?>
<robot name="twin">
  <link name="world"/>
  <link name="base"/>
  <joint name="weld" type="fixed"><parent link="world"/><child link="base"/></joint>
  <link name="swing">
    <inertial><origin xyz="0.25 0 0" rpy="0 0.3 0"/><mass value="1.5"/>
      <inertia ixx="0.004" iyy="0.03" izz="0.028" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="hinge" type="revolute">
    <origin xyz="0 0 0.2"/><parent link="base"/><child link="swing"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" velocity="5" effort="30"/>
  </joint>
  <link name="carriage">
    <inertial><origin xyz="0.02 0 0"/><mass value="0.4"/>
      <inertia ixx="0.001" iyy="0.002" izz="0.002" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="slide" type="prismatic">
    <origin xyz="0.5 0 0"/><parent link="swing"/><child link="carriage"/><axis xyz="1 0 0"/>
    <limit lower="-0.1" upper="0.1" velocity="1" effort="50"/>
  </joint>
</robot>
"""
TWIN_SDF = """<?xml version="1.0"?>
<sdf version="1.9">
  <model name="twin">
    <link name="base"/>
    <joint name="weld" type="fixed"><parent>world</parent><child>base</child></joint>
    <link name="swing">
      <pose>0 0 0.15 0 0 0</pose>
      <inertial><pose>0.25 0 0.05 0 0.3 0</pose><mass>1.5</mass>
        <inertia><ixx>0.004</ixx><iyy>0.03</iyy><izz>0.028</izz>
          <ixy>0</ixy><ixz>0</ixz><iyz>0</iyz></inertia></inertial>
      <visual name="rod"><pose>0.25 0 0.05 0 1.5708 0</pose>
        <geometry><cylinder><radius>0.02</radius><length>0.5</length></cylinder></geometry>
      </visual>
    </link>
    <joint name="hinge" type="revolute">
      <pose relative_to="swing">0 0 0.05 0 0 0</pose>
      <parent>base</parent><child>swing</child>
      <axis><xyz>0 1 0</xyz><limit><lower>-3</lower><upper>3</upper>
        <velocity>5</velocity><effort>30</effort></limit></axis>
    </joint>
    <link name="carriage">
      <pose>0.5 0 0.2 0 0 0</pose>
      <inertial><pose>0.02 0 0 0 0 0</pose><mass>0.4</mass>
        <inertia><ixx>0.001</ixx><iyy>0.002</iyy><izz>0.002</izz>
          <ixy>0</ixy><ixz>0</ixz><iyz>0</iyz></inertia></inertial>
    </link>
    <joint name="slide" type="prismatic">
      <parent>swing</parent><child>carriage</child>
      <axis><xyz>1 0 0</xyz><limit><lower>-0.1</lower><upper>0.1</upper>
        <velocity>1</velocity><effort>50</effort></limit></axis>
    </joint>
  </model>
</sdf>
"""
TWIN_MJCF = """<mujoco model="twin">
  <compiler angle="radian"/>
  <worldbody>
    <body name="base">
      <body name="swing" pos="0 0 0.2">
        <joint name="hinge" type="hinge" axis="0 1 0" range="-3 3"/>
        <inertial pos="0.25 0 0" euler="0 0.3 0" mass="1.5" diaginertia="0.004 0.03 0.028"/>
        <body name="carriage" pos="0.5 0 0">
          <joint name="slide" type="slide" axis="1 0 0" range="-0.1 0.1"/>
          <inertial pos="0.02 0 0" mass="0.4" diaginertia="0.001 0.002 0.002"/>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
"""


def _Write(folder, name, text):
    path = folder / name
    path.write_text(text)
    return path


def _DrakeInverseDynamics(path, states):
    """τ of Drake's own plant from `path`, gravity and joint damping included."""
    plant = MultibodyPlant(0.0)
    Parser(plant).AddModels(str(path))
    plant.Finalize()
    context = plant.CreateDefaultContext()
    out = []
    for q, v, a in states:
        plant.SetPositions(context, q)
        plant.SetVelocities(context, v)
        forces = MultibodyForces(plant)
        plant.CalcForceElementsContribution(context, forces)
        out.append(plant.CalcInverseDynamics(context, a, forces))
    return np.array(out)


def _States(n, count=5):
    rng = np.random.default_rng(7)
    return [tuple(rng.uniform(-1, 1, (3, n))) for _ in range(count)]


def test_an_mjcf_arm_has_drake_s_inverse_dynamics_in_pinocchio(tmp_path):
    """pinocchio on the written URDF against Drake's inverse dynamics of the MJCF
    itself (less the shoulder's damping 0.3·v, which pinocchio leaves out): equal
    to round-off; joints in the file's order, limits and efforts from the
    joints and motors."""
    mjcf = _Write(tmp_path, "arm.xml", ARM_MJCF)
    urdf = AsUrdf(mjcf)
    robot = PinocchioRobot(urdf)
    assert robot.joints == ["shoulder", "elbow", "rail"]
    np.testing.assert_allclose(robot.lower, [-2, -2.5, 0])
    np.testing.assert_allclose(robot.upper, [2, 2.5, 0.1])
    np.testing.assert_allclose(robot.effort_limit, [40, 20, 0])  # 0: not given
    states = _States(3)
    drake = _DrakeInverseDynamics(mjcf, states)
    ours = np.array([robot.InverseDynamics(q, v, a) + [0.3 * v[0], 0, 0]
                     for q, v, a in states])
    np.testing.assert_allclose(ours, drake, rtol=0, atol=1e-10)
    assert np.abs(drake).max() > 1.0
    joint = ET.parse(urdf).getroot().find("joint[@name='shoulder']")
    assert float(joint.find("dynamics").get("damping")) == 0.3
    assert mjcf.read_text() == ARM_MJCF  # the input is never written
    # The capsule as a cylinder and its two end spheres.
    shapes = [g[0].tag for g in ET.parse(urdf).getroot().iterfind(
        "link[@name='upper']/visual/geometry")]
    assert shapes == ["cylinder", "sphere", "sphere"]


@pytest.mark.parametrize("name, text", [("twin.sdf", TWIN_SDF), ("twin.xml", TWIN_MJCF)])
def test_sdformat_and_mjcf_twins_of_a_urdf_have_its_inverse_dynamics(tmp_path, name, text):
    urdf = PinocchioRobot(_Write(tmp_path, "twin.urdf", TWIN_URDF))
    twin = PinocchioRobot(AsUrdf(_Write(tmp_path, name, text)))
    assert twin.joints == urdf.joints == ["hinge", "slide"]
    for q, v, a in _States(2):
        np.testing.assert_allclose(twin.InverseDynamics(q, v, a),
                                   urdf.InverseDynamics(q, v, a), rtol=0, atol=1e-10)


def test_a_floating_body_or_a_file_drake_cannot_read_is_refused_naming_it(tmp_path):
    free = _Write(tmp_path, "free.xml", """<mujoco model="free"><worldbody><body name="puck">
        <freejoint name="loose"/><geom type="sphere" size="0.1"/></body></worldbody></mujoco>""")
    with pytest.raises(ScenarioError, match=r"free\.xml: joint 'puck' is a "
                       r"quaternion_floating joint"):
        AsUrdf(free)
    broken = _Write(tmp_path, "broken.sdf", "<sdf version='1.9'><model name='m'>")
    with pytest.raises(ScenarioError, match=r"robot: Drake cannot load .*broken\.sdf"):
        AsUrdf(broken)


MESHED_SDF = """<?xml version="1.0"?>
<sdf version="1.9">
  <model name="meshed">
    <link name="base"/>
    <joint name="weld" type="fixed"><parent>world</parent><child>base</child></joint>
    <link name="arm">
      <inertial><mass>1.0</mass></inertial>
      <visual name="shell"><geometry><mesh>
        <uri>package://lab_arm/meshes/arm.obj</uri></mesh></geometry></visual>
    </link>
    <joint name="joint1" type="revolute"><parent>base</parent><child>arm</child>
      <axis><xyz>0 0 1</xyz></axis></joint>
  </model>
</sdf>
"""
PACKAGE_XML = "<package format='2'><name>lab_arm</name><version>1.0.0</version></package>"


@pytest.fixture
def lab_arm(tmp_path):
    """A ROS-style package: lab_arm/{package.xml, meshes/arm.obj, sdf/arm.sdf}."""
    package = tmp_path / "lab_arm"
    (package / "meshes").mkdir(parents=True)
    (package / "sdf").mkdir()
    (package / "meshes" / "arm.obj").write_text("v 0 0 0\nv 0.3 0 0\nv 0 0.03 0\nf 1 2 3\n")
    _Write(package, "package.xml", PACKAGE_XML)
    return _Write(package / "sdf", "arm.sdf", MESHED_SDF), package


def test_a_package_uri_resolves_from_the_package_xml_above_the_file(lab_arm):
    sdf, package = lab_arm
    mesh = ET.parse(AsUrdf(sdf)).getroot().find(".//mesh")
    assert mesh.get("filename") == str((package / "meshes" / "arm.obj").resolve())


def test_without_a_package_xml_the_field_or_ros_package_path_resolves_it(
        lab_arm, tmp_path, monkeypatch):
    sdf, package = lab_arm
    (package / "package.xml").unlink()
    monkeypatch.delenv("ROS_PACKAGE_PATH", raising=False)
    with pytest.raises(ScenarioError, match=r"unknown package 'lab_arm' \(give it in "
                       r"robot_packages: \{name: folder\}, put its package\.xml"):
        AsUrdf(sdf)
    expected = str((package / "meshes" / "arm.obj").resolve())
    urdf = AsUrdf(sdf, {"lab_arm": str(package)})
    assert ET.parse(urdf).getroot().find(".//mesh").get("filename") == expected
    with pytest.raises(ScenarioError, match=r"robot_packages\.lab_arm: .* is not a folder"):
        AsUrdf(sdf, {"lab_arm": str(tmp_path / "nowhere")})
    elsewhere = tmp_path / "share" / "lab_arm"
    elsewhere.mkdir(parents=True)
    _Write(elsewhere, "package.xml", PACKAGE_XML)
    (elsewhere / "meshes").symlink_to(package / "meshes")
    monkeypatch.setenv("ROS_PACKAGE_PATH", str(tmp_path / "share"))
    mesh = ET.parse(AsUrdf(sdf)).getroot().find(".//mesh").get("filename")
    assert mesh.endswith("share/lab_arm/meshes/arm.obj")


STAND_MJCF = """<mujoco model="test_stand">
  <compiler angle="radian"/>
  <worldbody>
    <body name="stand">
      <body name="arm">
        <joint name="stand_joint" type="hinge" axis="0 1 0" range="-3.2 3.2"
               armature="0.05"/>
        <inertial pos="0.15 0 0" mass="2.0" diaginertia="0.002 0.02 0.02"/>
        <geom type="box" pos="0.15 0 0" size="0.15 0.015 0.015" mass="0"/>
        <body name="tool" pos="0.3 0 0"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="stand_motor" joint="stand_joint" ctrlrange="-40 40" ctrllimited="true"/>
  </actuator>
</mujoco>
"""


# The same stand as SDFormat: Drake reads a joint's rotor from its
# drake:rotor_inertia and drake:gear_ratio. A link without <inertial> weighs
# 1 kg in SDFormat (the specification's default): the massless ones say so.
STAND_SDF = """<?xml version="1.0"?>
<sdf version="1.9" xmlns:drake="http://drake.mit.edu">
  <model name="test_stand">
    <link name="stand"><inertial><mass>0</mass><inertia><ixx>0</ixx><iyy>0</iyy>
      <izz>0</izz></inertia></inertial></link>
    <joint name="stand_to_world" type="fixed"><parent>world</parent><child>stand</child></joint>
    <link name="arm">
      <inertial><pose>0.15 0 0 0 0 0</pose><mass>2.0</mass>
        <inertia><ixx>0.002</ixx><iyy>0.02</iyy><izz>0.02</izz>
          <ixy>0</ixy><ixz>0</ixz><iyz>0</iyz></inertia></inertial>
    </link>
    <joint name="stand_joint" type="revolute">
      <parent>stand</parent><child>arm</child>
      <axis><xyz>0 1 0</xyz><limit><lower>-3.2</lower><upper>3.2</upper>
        <effort>40</effort></limit></axis>
      <drake:rotor_inertia>2.0e-5</drake:rotor_inertia>
      <drake:gear_ratio>50</drake:gear_ratio>
    </joint>
    <link name="tool"><pose>0.3 0 0 0 0 0</pose><inertial><mass>0</mass><inertia>
      <ixx>0</ixx><iyy>0</iyy><izz>0</izz></inertia></inertial></link>
    <joint name="tool_joint" type="fixed"><parent>arm</parent><child>tool</child></joint>
  </model>
</sdf>
"""


@pytest.mark.parametrize("name, text", [("stand.xml", STAND_MJCF), ("stand.sdf", STAND_SDF)])
def test_the_gap_workflow_finds_in_a_log_of_the_urdf_stand_its_friction_on_the_twin(
        tmp_path, name, text):
    """assets/test_stand as MJCF (its rotor's 2e-5 kg·m² × 50² as `armature`)
    and as SDFormat: a log simulated from the URDF with a viscous friction of
    0.6 N·m·s/rad, the model from the twin, by the command line."""
    import json

    from drakeloop.cli import main
    from drakeloop.diagrams.joint.joint_station import EffectConfig
    from drakeloop.diagrams.joint.synthetic_log import WriteSyntheticLog
    from drakeloop.diagrams.scenario import LoadSetup
    stand = LoadSetup("test_stand", overrides=["duration=10"])
    log = WriteSyntheticLog(tmp_path / "log.parquet", stand, [EffectConfig(
        "viscous_friction", "stand_joint", {"coefficient": 0.6})])
    twin = _Write(tmp_path, name, text)
    assert main(["gap", "--scenario", "test_stand", "--set", f"robot={twin}",
                 "--log", str(log), "--out", str(tmp_path / "gap")]) == 0
    report = json.loads((tmp_path / "gap" / "gap_report.json").read_text())
    (effect,) = report["effects"]
    assert (effect["name"], effect["target"]) == ("viscous_friction", "stand_joint")
    assert effect["parameters"]["coefficient"]["value"] == pytest.approx(0.6, rel=0.05)
