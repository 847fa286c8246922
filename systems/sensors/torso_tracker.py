"""A free body's orientation, as an IMU reports it, and its planar position and
velocity, as an overhead tracker reports them, from the plant."""

import numpy as np
from pydrake.systems.framework import LeafSystem


class TorsoTracker(LeafSystem):
    """`orientation` is the body's unit quaternion [w, x, y, z] in the world
    (w ≥ 0); `planar` is [x, y, ẋ, ẏ] of its origin in the world (m, m/s).

    .. pydrake_system::

        name: TorsoTracker
        input_ports:
        - body_poses
        - body_spatial_velocities
        output_ports:
        - orientation
        - planar
    """

    def __init__(self, plant, body_index):
        super().__init__()
        self._body = int(body_index)
        self._poses = self.DeclareAbstractInputPort(
            "body_poses", plant.get_body_poses_output_port().Allocate())
        self._velocities = self.DeclareAbstractInputPort(
            "body_spatial_velocities",
            plant.get_body_spatial_velocities_output_port().Allocate())
        self.DeclareVectorOutputPort("orientation", 4, self._Orientation)
        self.DeclareVectorOutputPort("planar", 4, self._Planar)

    def _Orientation(self, context, output):
        q = self._poses.Eval(context)[self._body].rotation().ToQuaternion().wxyz()
        output.SetFromVector(q if q[0] >= 0 else -q)

    def _Planar(self, context, output):
        p = self._poses.Eval(context)[self._body].translation()
        v = self._velocities.Eval(context)[self._body].translational()
        output.SetFromVector(np.array([p[0], p[1], v[0], v[1]]))
