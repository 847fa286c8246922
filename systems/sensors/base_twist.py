"""A mobile base's forward speed and yaw rate in its own frame, from the plant."""

from pydrake.systems.framework import LeafSystem


class BaseTwist(LeafSystem):
    """[v, ω] = [x_B · v_WB, z_B · ω_WB]: the base's forward speed (m/s) along its
    x axis and its yaw rate (rad/s) about its z axis (the surface normal when it
    drives on a surface), from the plant's body poses and velocities.

    .. pydrake_system::

        name: BaseTwist
        input_ports:
        - body_poses
        - body_spatial_velocities
        output_ports:
        - velocity
    """

    def __init__(self, plant, body_index):
        super().__init__()
        self._body = int(body_index)
        self._poses = self.DeclareAbstractInputPort(
            "body_poses", plant.get_body_poses_output_port().Allocate())
        self._velocities = self.DeclareAbstractInputPort(
            "body_spatial_velocities",
            plant.get_body_spatial_velocities_output_port().Allocate())
        self.DeclareVectorOutputPort("velocity", 2, self._Calc)

    def _Calc(self, context, output):
        R = self._poses.Eval(context)[self._body].rotation().matrix()
        V = self._velocities.Eval(context)[self._body]
        output.SetFromVector([R[:, 0] @ V.translational(), R[:, 2] @ V.rotational()])
