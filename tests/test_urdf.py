"""What drakeloop reads from a URDF itself, on a small URDF written here."""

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
    assert path.read_text() == URDF  # the input is never modified


def test_two_root_links_are_refused(tmp_path):
    file = tmp_path / "loose.urdf"
    file.write_text('<robot name="r"><link name="a"/><link name="b"/></robot>')
    with pytest.raises(ScenarioError, match=r"one root link, has \['a', 'b'\]"):
        dut.RootLink(file)
