"""What drakeloop reads from a URDF itself, on a small URDF written here."""

from pathlib import Path

import pytest

from drakeloop import urdf as dut
from drakeloop.errors import ScenarioError

URDF = """<?xml version="1.0"?>
<robot name="two" xmlns:drake="http://drake.mit.edu">
  <link name="base"/><link name="arm"/><link name="slider"/><link name="tool"/>
  <joint name="shoulder" type="continuous">
    <parent link="base"/><child link="arm"/><dynamics damping="0.3" friction="0.1"/>
  </joint>
  <joint name="rail" type="prismatic">
    <parent link="arm"/><child link="slider"/><limit lower="0" upper="1"/>
  </joint>
  <joint name="mount" type="fixed"><parent link="slider"/><child link="tool"/></joint>
  <transmission name="t">
    <joint name="shoulder"/>
    <actuator name="m">
      <drake:rotor_inertia value="2e-5"/><drake:gear_ratio value="50"/>
    </actuator>
  </transmission>
</robot>
"""


@pytest.fixture
def path(tmp_path):
    file = tmp_path / "two.urdf"
    file.write_text(URDF)
    return file


def test_one_dof_joints_in_file_order_with_continuous_as_revolute(path):
    assert dut.UrdfJoints(path) == [("shoulder", "revolute"), ("rail", "prismatic")]
    assert dut.RootLink(path) == "base"


def test_reflected_inertia_is_rotor_inertia_times_gear_ratio_squared(path):
    # 2e-5 kg·m² · 50² = 0.05 kg·m² on the shoulder; none on the rail
    assert list(dut.ReflectedInertia(path, ["shoulder", "rail"])) == pytest.approx(
        [0.05, 0.0], rel=1e-12)


def test_units_follow_the_joint_type():
    assert dut.UnitsOf("prismatic") == ("m", "N")
    assert dut.UnitsOf("revolute") == ("rad", "N·m")


def test_stripping_joint_dynamics_writes_a_copy(path):
    stripped = dut.WithoutJointDynamics(path)
    assert stripped != path and "<dynamics" not in stripped.read_text()
    assert "<drake:gear_ratio" in stripped.read_text()
    assert path.read_text() == URDF  # the input is never modified


def test_two_root_links_are_refused(tmp_path):
    file = tmp_path / "loose.urdf"
    file.write_text('<robot name="r"><link name="a"/><link name="b"/></robot>')
    with pytest.raises(ScenarioError, match=r"one root link, has \['a', 'b'\]"):
        dut.RootLink(file)


def test_an_undeclared_world_is_declared_in_a_copy_whose_meshes_still_load(tmp_path):
    welded = tmp_path / "welded.urdf"
    text = URDF.replace('<link name="base"/>', '<link name="base"><visual><geometry>'
                        '<mesh filename="meshes/base.obj"/></geometry></visual></link>'
                        '<joint name="weld" type="fixed"><parent link="world"/>'
                        '<child link="base"/></joint>')
    welded.write_text(text)
    declared = dut.WithWorldDeclared(welded)
    assert declared != welded and welded.read_text() == text  # never modified
    assert dut.RootLink(declared) == dut.WORLD
    assert f'filename="{tmp_path / "meshes" / "base.obj"}"' in declared.read_text()
    assert dut.WithWorldDeclared(declared) == declared  # declared already: as it is
    assert dut.UrdfJoints(declared) == dut.UrdfJoints(welded)
    # Drake's tags keep their prefix (Drake's parser reads `drake:rotor_inertia`)
    assert "<drake:rotor_inertia" in declared.read_text()
    assert dut.ReflectedInertia(declared, ["shoulder"]) == pytest.approx([0.05])


def test_a_robot_welded_to_an_undeclared_world_goes_through_the_gap_workflow(tmp_path):
    """As Drake's own models are written: pinocchio's parser alone refuses it."""
    from drakeloop.assets import FindAsset
    from drakeloop.diagrams.joint.joint_station import EffectConfig
    from drakeloop.diagrams.joint.synthetic_log import WriteSyntheticLog
    from drakeloop.diagrams.scenario import LoadSetup
    from drakeloop.logs import ReadLog
    from drakeloop.optimisation.gap.workflow import RunGap
    urdf = tmp_path / "stand_on_world.urdf"
    urdf.write_text(FindAsset("test_stand/test_stand.urdf").read_text().replace(
        '<link name="tool"/>', '<link name="tool"/><joint name="base" type="fixed">'
        '<parent link="world"/><child link="stand"/></joint>'))
    stand = LoadSetup("test_stand", overrides=[f"robot={urdf}", "duration=10"])
    log = WriteSyntheticLog(tmp_path / "log.parquet", stand, [EffectConfig(
        "viscous_friction", "stand_joint", {"coefficient": 0.6})])
    result = RunGap(stand, ReadLog(log))
    (effect,) = result.report["effects"]
    assert (effect["name"], effect["target"]) == ("viscous_friction", "stand_joint")
    assert effect["parameters"]["coefficient"]["value"] == pytest.approx(0.6, rel=0.05)


XACRO = """<?xml version="1.0"?>
<robot name="stand" xmlns:xacro="http://www.ros.org/wiki/xacro"
       xmlns:drake="http://drake.mit.edu">
  <xacro:arg name="arm_mass" default="2.0"/>
  <xacro:include filename="parts/arm.xacro"/>
  <link name="stand"/>
  <xacro:arm parent="stand" mass="$(arg arm_mass)" length="0.3"/>
</robot>
"""
ARM_MACRO = """<?xml version="1.0"?>
<robot xmlns:xacro="http://www.ros.org/wiki/xacro" xmlns:drake="http://drake.mit.edu">
  <xacro:macro name="arm" params="parent mass length">
    <link name="arm">
      <inertial><origin xyz="${length / 2} 0 0"/><mass value="${mass}"/>
        <inertia ixx="0.002" iyy="0.02" izz="0.02" ixy="0" ixz="0" iyz="0"/></inertial>
      <visual><geometry><mesh filename="meshes/arm.obj"/></geometry></visual>
    </link>
    <joint name="stand_joint" type="revolute">
      <parent link="${parent}"/><child link="arm"/><axis xyz="0 1 0"/>
      <limit lower="-3.2" upper="3.2" velocity="6.0" effort="40.0"/>
    </joint>
    <transmission name="stand_tr"><type>transmission_interface/SimpleTransmission</type>
      <joint name="stand_joint"/>
      <actuator name="motor"><drake:rotor_inertia value="2.0e-5"/>
        <drake:gear_ratio value="50"/></actuator>
    </transmission>
  </xacro:macro>
</robot>
"""


@pytest.fixture
def xacro_stand(tmp_path):
    (tmp_path / "parts").mkdir()
    (tmp_path / "parts" / "arm.xacro").write_text(ARM_MACRO)
    (tmp_path / "meshes").mkdir()
    (tmp_path / "meshes" / "arm.obj").write_text("v 0 0 0\nv 0.3 0 0\nv 0 0.03 0\nf 1 2 3\n")
    path = tmp_path / "stand.urdf.xacro"
    path.write_text(XACRO)
    return path


def test_a_xacro_expands_with_its_arguments_and_includes(xacro_stand):
    import xml.etree.ElementTree as ET
    urdf = dut.ExpandXacro(xacro_stand, {"arm_mass": 3.5})
    assert urdf.name == "stand.urdf" and xacro_stand.read_text() == XACRO
    root = ET.parse(urdf).getroot()
    assert float(root.find("link[@name='arm']/inertial/mass").get("value")) == 3.5
    assert root.find("link[@name='arm']/inertial/origin").get("xyz") == "0.15 0 0"
    assert root.find(".//mesh").get("filename") == str(
        xacro_stand.parent / "meshes" / "arm.obj")
    assert dut.ReflectedInertia(urdf, ["stand_joint"]) == pytest.approx([0.05])
    with pytest.raises(ScenarioError, match=r"robot_args\.arm_mas: .* declares no such "
                       r"argument \(did you mean 'arm_mass'\?\)"):
        dut.ExpandXacro(xacro_stand, {"arm_mas": 3.5})
    (xacro_stand.parent / "parts" / "arm.xacro").unlink()
    with pytest.raises(ScenarioError, match=r"stand\.urdf\.xacro: xacro cannot expand "
                       r"it: .*arm\.xacro"):
        dut.ExpandXacro(xacro_stand, {})


def test_a_xacro_robot_simulates_and_its_gap_is_found(xacro_stand, tmp_path):
    """The same stand as assets/test_stand, from the xacro: the loop in Drake,
    the inverse model in pinocchio, both from the expansion with robot_args."""
    from drakeloop.diagrams.joint.joint_station import EffectConfig
    from drakeloop.diagrams.joint.synthetic_log import WriteSyntheticLog
    from drakeloop.diagrams.scenario import LoadSetup
    from drakeloop.logs import ReadLog
    from drakeloop.optimisation.gap.workflow import RunGap
    stand = LoadSetup("test_stand", overrides=[f"robot={xacro_stand}", "duration=10",
                                               "robot_args={arm_mass: 2.0}"])
    log = WriteSyntheticLog(tmp_path / "log.parquet", stand, [EffectConfig(
        "coulomb_friction", "stand_joint", {"force": 1.0, "smoothing_velocity": 0.01})])
    result = RunGap(stand, ReadLog(log))
    (effect,) = result.report["effects"]
    assert (effect["name"], effect["target"]) == ("coulomb_friction", "stand_joint")
    assert effect["parameters"]["force"]["value"] == pytest.approx(1.0, rel=0.05)
    with pytest.raises(ScenarioError, match=r"robot_args: \['arm_mass'\] given, but "
                       r"robot 'test_stand/test_stand.urdf' is not a \.xacro"):
        from drakeloop.diagrams.joint.joint_station import RobotUrdf
        RobotUrdf(LoadSetup("test_stand", overrides=["robot_args={arm_mass: 2.0}"]))


def test_a_robot_drake_cannot_load_is_the_user_s_error_naming_it(tmp_path):
    from drakeloop.diagrams.joint.joint_loop import MakeJointLoop
    from drakeloop.diagrams.scenario import LoadSetup
    urdf = tmp_path / "untyped.urdf"  # Drake wants a transmission's <type>
    urdf.write_text(URDF)
    stand = LoadSetup("test_stand", overrides=[f"robot={urdf}"])
    with pytest.raises(ScenarioError, match=r"robot: Drake cannot load .*untyped\.urdf.*"
                       r"Transmission element is missing a type"):
        MakeJointLoop(stand)


ANYMAL = Path(__file__).resolve().parents[1] / ".." / "shared" / "robots" / "anymal_c"


def test_the_maker_s_anymal_c_loads_and_lists_of_another_length_are_refused():
    """ANYbotics' own URDF (package:// meshes, sensor links, no transmissions) in
    a joint loop; a station's per-joint lists of one joint are refused naming all
    twelve, not an IndexError."""
    if not ANYMAL.exists():
        pytest.skip(f"{ANYMAL} is not here (the shared folder is missing)")
    from drakeloop.diagrams.joint.joint_loop import MakeJointLoop
    from drakeloop.diagrams.scenario import LoadSetup
    urdf = ANYMAL / "urdf" / "anymal.urdf"
    one = LoadSetup("test_stand", overrides=[f"robot={urdf}"])
    with pytest.raises(ScenarioError, match=r"controller\.position_gain must have 12 "
                       r"entries, got 1 \(robot .*anymal\.urdf has 12 joints: LF_HAA, "):
        MakeJointLoop(one)
    twelve = LoadSetup("test_stand", overrides=[
        f"robot={urdf}", *(f"controller.{name}=[{', '.join([value] * 12)}]" for name, value in
                           (("position_gain", "40"), ("velocity_gain", "8"),
                            ("effort_gain", "1"), ("output_limit", "80"))),
        f"reference.offset=[{', '.join(['0.1'] * 12)}]",
        f"reference.amplitude=[{', '.join(['0.2'] * 12)}]"])
    loop = MakeJointLoop(twelve)
    assert loop.joints[:3] == ["LF_HAA", "LF_HFE", "LF_KFE"] and len(loop.joints) == 12
