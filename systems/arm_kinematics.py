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
