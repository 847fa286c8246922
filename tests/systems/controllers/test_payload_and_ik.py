"""Payload compensator, Cartesian-to-joint velocity and the tool state sensor."""

import numpy as np

from drakeloop.assets import FindAsset
from drakeloop.systems.arm_kinematics import ArmKinematics
from drakeloop.systems.controllers import (
    cartesian_to_joint_velocity,
    payload_compensator,
)
from drakeloop.systems.sensors import tool_state_sensor

Q0 = np.array([3.13, -1.49, 2.13, -2.2, -1.57, -1.58])


def test_compensator_removes_static_payload_and_shifts_torque():
    # Tool pointing down (R_WS = Rx(π)), sensor 0.1 m above the TCP, a 2 kg
    # payload 0.05 m along the sensor's z axis, at rest.
    p_TS_T = [0, 0, -0.1]
    dut = payload_compensator.PayloadCompensator(
        p_TS_T, mass=2.0, p_SC_S=[0, 0, 0.05])
    assert dut.GetOutputPort("interaction_wrench").size() == 6
    context = dut.CreateDefaultContext()
    # Pose: TCP at (0.4, 0, 0.2), q = Rx(π) = (0, 1, 0, 0).
    dut.GetInputPort("pose").FixValue(context, [0.4, 0, 0.2, 0, 1, 0, 0])
    dut.GetInputPort("velocity").FixValue(context, np.zeros(6))
    # Pushing down with 30 N and 1 N lateral in +x of W, at the tip. The flange
    # holds the payload (+2g up) and pushes: flange-on-tool force in W is
    # f_W = [1, 0, -30] + [0, 0, 2·9.81]; in S (Rx(π)): [fx, -fy, -fz].
    f_W = np.array([1.0, 0.0, -30.0 + 2 * 9.81])
    f_S = f_W * [1, -1, -1]
    # Its torque about S: the contact at the tip (r_SP = [0,0,-0.1] in W) and the
    # payload's weight at the CoM (r_SC = [0,0,-0.05] in W), with signs of the
    # flange's share.
    r_SP, r_SC = np.array([0, 0, -0.1]), np.array([0, 0, -0.05])
    tau_W = np.cross(r_SP, [1.0, 0, -30.0]) + np.cross(r_SC, [0, 0, 2 * 9.81])
    tau_S = tau_W * [1, -1, -1]
    dut.GetInputPort("wrench").FixValue(context, np.r_[f_S, tau_S])
    wrench = dut.GetOutputPort("interaction_wrench").Eval(context)
    np.testing.assert_allclose(wrench, [1.0, 0, -30.0, 0, 0, 0], atol=1e-9)


def test_cartesian_to_joint_velocity_reproduces_the_twist():
    kinematics = ArmKinematics(FindAsset("arm6/arm6.urdf"))
    dut = cartesian_to_joint_velocity.CartesianToJointVelocity(
        kinematics, damping=1e-6)
    context = dut.CreateDefaultContext()
    twist = np.array([0.01, -0.02, 0.03, 0.0, 0.05, 0.0])
    dut.GetInputPort("cartesian_velocity_command").FixValue(context, twist)
    dut.GetInputPort("estimated_state").FixValue(context, np.r_[Q0, np.zeros(6)])
    qdot = dut.GetOutputPort("joint_velocity_command").Eval(context)
    np.testing.assert_allclose(kinematics.ToolJacobian(Q0) @ qdot, twist,
                               atol=1e-6)
    # A twist that needs more than the limits is scaled, direction kept.
    dut.GetInputPort("cartesian_velocity_command").FixValue(context, 100 * twist)
    fast = dut.GetOutputPort("joint_velocity_command").Eval(context)
    np.testing.assert_allclose(np.max(np.abs(fast)), 3.1416, rtol=1e-9)
    np.testing.assert_allclose(fast / np.linalg.norm(fast),
                               qdot / np.linalg.norm(qdot), atol=1e-6)


def test_tool_state_matches_drake_forward_kinematics():
    from pydrake.multibody.parsing import Parser
    from pydrake.multibody.plant import MultibodyPlant
    plant = MultibodyPlant(0.0)
    Parser(plant).AddModels(str(FindAsset("arm6/arm6.urdf")))
    plant.WeldFrames(plant.world_frame(), plant.GetFrameByName("base_link"))
    plant.Finalize()
    plant_context = plant.CreateDefaultContext()
    v = np.array([0.1, -0.2, 0.3, 0.1, 0.2, -0.3])
    plant.SetPositions(plant_context, Q0)
    plant.SetVelocities(plant_context, v)
    tcp = plant.GetFrameByName("tcp")
    X = tcp.CalcPoseInWorld(plant_context)
    V = tcp.CalcSpatialVelocityInWorld(plant_context)

    dut = tool_state_sensor.ToolStateSensor(
        ArmKinematics(FindAsset("arm6/arm6.urdf")))
    context = dut.CreateDefaultContext()
    dut.GetInputPort("estimated_state").FixValue(context, np.r_[Q0, v])
    pose = dut.GetOutputPort("pose").Eval(context)
    np.testing.assert_allclose(pose[:3], X.translation(), atol=1e-6)
    q = X.rotation().ToQuaternion()
    assert abs(abs(np.dot(pose[3:], [q.w(), q.x(), q.y(), q.z()])) - 1) < 1e-6
    np.testing.assert_allclose(dut.GetOutputPort("velocity").Eval(context),
                               np.r_[V.translational(), V.rotational()],
                               atol=1e-6)
