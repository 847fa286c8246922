"""A fixed-base robot's rigid-body dynamics in pinocchio, agreeing with the Drake
plant built from the same URDF.

pinocchio, not Drake, because it computes dynamics and Jacobians 4–5× faster from
Python (DESIGN.md). The one thing its URDF parser does not read is the reflected
rotor inertia Drake takes from `<transmission>`'s `drake:rotor_inertia` and
`drake:gear_ratio`; `ReflectedInertia` reads it and `PinocchioRobot` adds it to the
mass matrix diagonal and to the inverse dynamics.
"""

from pathlib import Path

import numpy as np
import pinocchio as pin

from drakeloop.errors import InputError
from drakeloop.urdf import ReflectedInertia


class PinocchioRobot:
    """Dynamics of a URDF robot with one-DoF joints (q and v in file order).

    Args:
        urdf: the robot (meshes are not needed).
        gravity: (3,) m/s² in the world frame.
    """

    def __init__(self, urdf: Path, gravity=(0.0, 0.0, -9.81)):
        self.model = pin.buildModelFromUrdf(str(urdf))
        self.model.gravity.linear = np.asarray(gravity, float)
        self.data = self.model.createData()
        self.joints = list(self.model.names)[1:]
        if self.model.nq != len(self.joints) or self.model.nv != len(self.joints):
            raise InputError(f"{urdf}: only one-DoF joints are supported")
        self.armature = ReflectedInertia(urdf, self.joints)
        self.lower = self.model.lowerPositionLimit.copy()
        self.upper = self.model.upperPositionLimit.copy()
        self.velocity_limit = self.model.velocityLimit.copy()
        self.effort_limit = self.model.effortLimit.copy()
        self._lower_triangle = np.tril_indices(self.n, -1)

    @property
    def n(self) -> int:
        return len(self.joints)

    def InverseDynamics(self, q, v, a) -> np.ndarray:
        """τ = M(q)·a + C(q, v)·v + g(q), N·m (rotor inertia included)."""
        return pin.rnea(self.model, self.data, q, v, a) + self.armature * a

    def MassMatrix(self, q) -> np.ndarray:
        M = pin.crba(self.model, self.data, q).copy()  # upper triangle filled
        lower = self._lower_triangle
        M[lower] = M.T[lower]
        M[np.diag_indices(self.n)] += self.armature
        return M

    def Bias(self, q, v) -> np.ndarray:
        """C(q, v)·v + g(q), N·m."""
        return pin.nonLinearEffects(self.model, self.data, q, v)

    def FrameId(self, name: str) -> int:
        if not self.model.existFrame(name):
            raise InputError(f"no frame '{name}' in the robot; frames: "
                             f"{[f.name for f in self.model.frames]}")
        return self.model.getFrameId(name)

    def FrameKinematics(self, frame: int, q, v):
        """(pose (SE3), J (6, n), J̇·v (6,)) of `frame` in the world, spatial
        velocity ordered [linear; angular] (pinocchio's LOCAL_WORLD_ALIGNED)."""
        m, d = self.model, self.data
        ref = pin.LOCAL_WORLD_ALIGNED
        pin.forwardKinematics(m, d, q, v, np.zeros_like(v))
        pin.updateFramePlacements(m, d)
        J = pin.computeFrameJacobian(m, d, q, frame, ref)
        drift = pin.getFrameClassicalAcceleration(m, d, frame, ref).vector
        return d.oMf[frame], J, drift
