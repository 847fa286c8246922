"""Pinocchio kinematics and gravity of an arm, for the systems that need them.

Pinocchio computes frame poses, Jacobians and gravity 4–5× faster than Drake's
MultibodyPlant from Python (DESIGN.md), which matters in callbacks that run at
500–1000 Hz. `ArmKinematics` holds the model and a pinocchio `Data` used as
scratch memory (it keeps no simulation state: every call recomputes from q).
"""

from pathlib import Path
from typing import NamedTuple

import numpy as np
import pinocchio as pin

from drakeloop.errors import InputError
from drakeloop.systems.robot_dynamics import PinocchioRobot


class FrameState(NamedTuple):
    """Pose and twist of a frame F in the world W."""

    R_WF: np.ndarray  # (3, 3)
    p_WF: np.ndarray  # (3,) m
    V_WF: np.ndarray  # (6,) [v; ω] m/s, rad/s, expressed in W


class ArmKinematics(PinocchioRobot):
    """`PinocchioRobot` of a fixed-base arm with a tool frame: the frame poses,
    twists and Jacobians the impedance loop's systems ask for.

    Args:
        urdf: path of the arm's URDF (the same file the MultibodyPlant parses).
        tool_frame: name of the frame whose pose and Jacobian are asked for.
    """

    def __init__(self, urdf: Path, tool_frame: str = "tcp"):
        super().__init__(urdf)
        self.tool_frame_id = self.FrameId(tool_frame)

    def ToolState(self, q, v, frame_id=None) -> FrameState:
        """Pose and twist (world-aligned, at the frame origin) of a frame."""
        fid = self.tool_frame_id if frame_id is None else frame_id
        pin.forwardKinematics(self.model, self.data, q, v)
        X = pin.updateFramePlacement(self.model, self.data, fid)
        V = pin.getFrameVelocity(
            self.model, self.data, fid, pin.LOCAL_WORLD_ALIGNED)
        return FrameState(X.rotation.copy(), X.translation.copy(),
                          np.concatenate([V.linear, V.angular]))

    def ToolJacobian(self, q, frame_id=None) -> np.ndarray:
        """(6, n) Jacobian of the frame's world-aligned twist [v; ω]."""
        fid = self.tool_frame_id if frame_id is None else frame_id
        return pin.computeFrameJacobian(
            self.model, self.data, q, fid, pin.LOCAL_WORLD_ALIGNED)

    def ToolPoseAndJacobian(self, q, frame_id=None):
        """(R_WF (3, 3), p_WF (3,) m, `ToolJacobian`) from one kinematics pass;
        the frame's twist is J v."""
        fid = self.tool_frame_id if frame_id is None else frame_id
        pin.computeJointJacobians(self.model, self.data, q)
        X = pin.updateFramePlacement(self.model, self.data, fid)
        J = pin.getFrameJacobian(
            self.model, self.data, fid, pin.LOCAL_WORLD_ALIGNED)
        return X.rotation, X.translation, J

    def ToolPoseAndJacobianExpression(self, q, frame_id=None):
        """`ToolPoseAndJacobian` written out in numpy, for code that is traced
        (`controllers._traced`): it runs on (n,) arrays of floats or of
        Symbols, through +, −, ×, sin and cos only, and equals pinocchio's to
        round-off. Pinocchio's own expressions (`pinocchio.casadi`) are not in
        the pip wheel. The joints must be revolute or prismatic (any axis).

        Raises:
            InputError: a joint on the frame's chain of another kind.
        """
        fid = self.tool_frame_id if frame_id is None else frame_id
        frame = self.model.frames[fid]
        chain, joint = [], frame.parentJoint
        while joint > 0:
            chain.append(joint)
            joint = self.model.parents[joint]
        R, p = np.eye(3), np.zeros(3)
        columns = {}
        for joint in reversed(chain):
            kind, axis = _JointAxis(self.model, joint)
            placement = self.model.jointPlacements[joint]
            p = p + R @ placement.translation
            R = R @ placement.rotation
            angle = q[self.model.joints[joint].idx_q]
            axis_W = R @ axis
            if kind == "revolute":
                K = np.array([[0.0, -axis[2], axis[1]], [axis[2], 0.0, -axis[0]],
                              [-axis[1], axis[0], 0.0]])
                R = R @ (np.eye(3) + np.sin(angle) * K
                         + (1.0 - np.cos(angle)) * (K @ K))  # Rodrigues
                columns[joint] = ("revolute", axis_W, p)
            else:
                p = p + axis_W * angle
                columns[joint] = ("prismatic", axis_W, None)
        p_WF = p + R @ frame.placement.translation
        R_WF = R @ frame.placement.rotation
        J = np.zeros((6, self.n), dtype=np.result_type(R_WF, float))
        for joint, (kind, axis_W, origin) in columns.items():
            v = self.model.joints[joint].idx_v
            if kind == "revolute":
                r = p_WF - origin
                J[:3, v] = [axis_W[1] * r[2] - axis_W[2] * r[1],
                            axis_W[2] * r[0] - axis_W[0] * r[2],
                            axis_W[0] * r[1] - axis_W[1] * r[0]]
                J[3:, v] = axis_W
            else:
                J[:3, v] = axis_W
        return R_WF, p_WF, J

    def Gravity(self, q) -> np.ndarray:
        """(n,) N·m, the generalized gravity forces g(q) (to be cancelled)."""
        return pin.computeGeneralizedGravity(self.model, self.data, q).copy()

    def SolveToolPose(self, R_WT, p_WT, q_guess, *, iterations=200,
                      tolerance=1e-10):
        """Joint angles that put the tool frame at (R_WT, p_WT).

        Damped Gauss–Newton on the SE(3) log error from `q_guess`; raises if it
        does not converge (an unreachable pose, or a guess too far off).
        """
        q = np.array(q_guess, dtype=float)
        target = pin.SE3(R_WT, p_WT)
        for _ in range(iterations):
            pin.forwardKinematics(self.model, self.data, q)
            X = pin.updateFramePlacement(
                self.model, self.data, self.tool_frame_id)
            error = pin.log6(X.actInv(target)).vector
            if error @ error < tolerance:
                return q
            J = pin.computeFrameJacobian(
                self.model, self.data, q, self.tool_frame_id, pin.LOCAL)
            J = -pin.Jlog6(X.actInv(target).inverse()) @ J
            q = q - J.T @ np.linalg.solve(J @ J.T + 1e-6 * np.eye(6), error)
        raise RuntimeError(
            f"inverse kinematics did not reach the tool pose p_WT={p_WT} "
            f"from q_guess={list(q_guess)}")


_AXES = dict(X=np.array([1.0, 0.0, 0.0]), Y=np.array([0.0, 1.0, 0.0]),
             Z=np.array([0.0, 0.0, 1.0]))


def _JointAxis(model, joint: int) -> tuple[str, np.ndarray]:
    """("revolute" or "prismatic", the unit axis in the joint frame) of a
    pinocchio joint."""
    kind = model.joints[joint].shortname().removeprefix("JointModel")
    if kind in ("RX", "RY", "RZ", "PX", "PY", "PZ"):
        return ("revolute" if kind[0] == "R" else "prismatic"), _AXES[kind[1]]
    if kind in ("RevoluteUnaligned", "PrismaticUnaligned"):
        axis = np.array(model.joints[joint].extract().axis, dtype=float)
        return ("revolute" if kind[0] == "R" else "prismatic"), axis
    raise InputError(f"joint {model.names[joint]!r} is a {kind}: the traced "
                     "kinematics knows revolute and prismatic joints only")
