"""The inverse model against a pendulum worked out by hand, and the motion from
logged positions against the derivatives of a sine."""

import numpy as np
import pytest

from drakeloop.optimisation.gap import inverse as dut

# A 2 kg arm hanging from a joint about y, its centre of mass 0.5 m below the
# axis, 0.01 kg·m² about it; a tool welded 1 m below; a rotor of 1e-4 kg·m²
# behind a 10:1 gear (reflected: 1e-4 · 10² = 0.01 kg·m²).
PENDULUM = """<?xml version="1.0"?>
<robot name="pendulum" xmlns:drake="http://drake.mit.edu">
  <link name="base"/>
  <link name="arm">
    <inertial><origin xyz="0 0 -0.5"/><mass value="2.0"/>
      <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="tool"/>
  <joint name="swing" type="revolute">
    <parent link="base"/><child link="arm"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="100" velocity="10"/>
  </joint>
  <joint name="tool_mount" type="fixed">
    <parent link="arm"/><child link="tool"/><origin xyz="0 0 -1.0"/>
  </joint>
  <transmission name="swing_transmission">
    <joint name="swing"/>
    <actuator name="swing_motor">
      <drake:rotor_inertia value="1e-4"/><drake:gear_ratio value="10"/>
    </actuator>
  </transmission>
</robot>
"""
G = 9.81


@pytest.fixture
def model(tmp_path):
    urdf = tmp_path / "pendulum.urdf"
    urdf.write_text(PENDULUM)
    return dut.InverseDynamicsModel(urdf, gravity=(0.0, 0.0, -G))


def _Motion(q, v, a):
    return dut.Motion(*(np.array([[x]]) for x in (q, v, a)))


def test_effort_is_inertia_times_acceleration_plus_the_gravity_torque(model):
    # τ = (I_c + m·d² + armature)·a + m·g·d·sin q, d = 0.5 m
    q, v, a = 0.3, 0.7, 1.2
    expected = (0.01 + 2.0 * 0.25 + 0.01) * a + 2.0 * G * 0.5 * np.sin(q)
    assert model.Effort(_Motion(q, v, a))[0, 0] == pytest.approx(expected, rel=1e-9)
    assert model.armature == pytest.approx([0.01])
    assert model.LinkInertia(0) == pytest.approx(0.51, rel=1e-9)


def test_a_point_mass_on_the_tool_adds_its_own_inertia_and_weight(model):
    # per kg at 1 m: τ = 1·1²·a + 1·g·1·sin q
    q, a = -0.4, 2.0
    effort = model.PointMassEffort("tool", _Motion(q, 0.0, a))[0, 0]
    assert effort == pytest.approx(a + G * np.sin(q), rel=1e-9)
    assert "tool" in model.Bodies()


def test_a_payload_on_an_unknown_frame_is_refused(model):
    with pytest.raises(dut.InputError, match="'flange' is not a frame"):
        model.PointMassEffort("flange", _Motion(0.0, 0.0, 0.0))


def test_motion_from_positions_differentiates_a_sine():
    t = np.arange(0.0, 4.0, 1e-3)
    w = 2 * np.pi * 0.5
    q = np.sin(w * t)[:, None]
    motion = dut.MotionFromPositions(t, q, cutoff=20.0)
    inner = slice(500, -500)  # 0.5 s away from the filters' ends
    np.testing.assert_allclose(motion.v[inner, 0], w * np.cos(w * t[inner]), atol=1e-3)
    np.testing.assert_allclose(motion.a[inner, 0], -w ** 2 * np.sin(w * t[inner]),
                               atol=1e-2)
