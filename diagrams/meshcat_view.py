"""The view a Meshcat recording opens with: the camera framing the robot and
what it touches, instead of Meshcat's default view of the whole floor."""

import numpy as np
from pydrake.multibody.tree import BodyIndex

FIELD_OF_VIEW_DEG = 75.0  # the vertical field of view of Meshcat's default camera


def BodyOrigins(plant, plant_context) -> np.ndarray:
    """The world positions (m) of every body's origin but the world's, (n, 3)."""
    return np.array([
        plant.EvalBodyPoseInWorld(plant_context, plant.get_body(BodyIndex(i)))
        .translation() for i in range(1, plant.num_bodies())])


def FramePoints(meshcat, points, *, direction=(0.35, -1.0, 0.35), margin=1.3,
                min_radius=0.2) -> None:
    """Points Meshcat's camera at the centre of the box around `points` (n, 3) in
    m, from `direction` (world frame, towards the camera), far enough that a
    sphere of `margin` × the box's half-diagonal (at least `min_radius` m) fills
    the view. A recording's html (`StaticHtml`) opens with this camera."""
    points = np.atleast_2d(np.asarray(points, float))
    low, high = points.min(axis=0), points.max(axis=0)
    target = (low + high) / 2
    radius = max(margin * np.linalg.norm(high - low) / 2, min_radius)
    towards = np.asarray(direction, float) / np.linalg.norm(direction)
    distance = radius / np.sin(np.radians(FIELD_OF_VIEW_DEG / 2))
    meshcat.SetCameraPose(target + distance * towards, target)
