"""The Cartesian movement primitive: a discrete DMP for the position and one on
unit quaternions for the orientation (Ude et al. 2014, "Orientation in
Cartesian space dynamic movement primitives"), on one phase.

Orientation, with q the unit quaternion [w, x, y, z], ω (rad/s) the angular
velocity in the world frame and η = τω:

    τ η̇ = α_z (β_z (2 log(g ∗ q̄) − 2 log(g ∗ q̄₀) x + f(x)) − η)
    τ q̇ = ½ η ∗ q,    f(x) = x Σ ψᵢ(x) wᵢ / Σ ψᵢ(x)   (wᵢ ∈ ℝ³, rad)

2 log(g ∗ q̄) is the rotation vector that takes q to g, so the orientation is
pulled to the goal g as the position is; the term in q₀ cancels the pull at the
start, as the position part's (g − y₀) x does. The forcing is not scaled with
the goal (there is no amplitude ratio of rotations); a new goal orientation
keeps the demonstrated turning and ends at the goal. The quaternion is
integrated on the sphere, q[k+1] = exp(½ h ω) ∗ q[k], so it stays unit.
"""

from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from drakeloop.errors import InputError
from drakeloop.systems.primitives.discrete_dmp import (
    DiscreteDmp,
    DmpGains,
    Imitate,
    PhaseBasis,
    PhaseCenters,
    RidgeWeights,
)


def Multiply(p, q):
    """p ∗ q for quaternions [w, x, y, z] (…, 4)."""
    pw, pv = p[..., :1], p[..., 1:]
    qw, qv = q[..., :1], q[..., 1:]
    return np.concatenate([pw * qw - np.sum(pv * qv, -1, keepdims=True),
                           pw * qv + qw * pv + np.cross(pv, qv)], -1)


def Conjugate(q):
    return q * np.array([1.0, -1.0, -1.0, -1.0])


def RotationVector(q):
    """2 log(q) (…, 3): angle × axis of the rotation q, the short way round."""
    q = np.where(q[..., :1] < 0, -q, q)
    v = q[..., 1:]
    s = np.linalg.norm(v, axis=-1, keepdims=True)
    angle = 2 * np.arctan2(s, q[..., :1])
    return np.where(s > 1e-12, angle * v / np.maximum(s, 1e-300), 2 * v)


def FromRotationVector(r):
    """exp(½ r) (…, 4), the unit quaternion of the rotation vector r."""
    angle = np.linalg.norm(r, axis=-1, keepdims=True)
    half = angle / 2
    axis_part = np.where(angle > 1e-12, np.sin(half) / np.maximum(angle, 1e-300), 0.5)
    return np.concatenate([np.cos(half), axis_part * r], -1)


class Pose(NamedTuple):
    """A sampled Cartesian motion: time (N,) s, position (N, 3) m, orientation
    (N, 4) [w, x, y, z], angular velocity (N, 3) rad/s in the world frame."""
    time: np.ndarray
    position: np.ndarray
    orientation: np.ndarray
    angular_velocity: np.ndarray


@dataclass(frozen=True)
class CartesianDmp:
    """A position primitive (3 DoF) and an orientation primitive on one phase.

    Args:
        position: DiscreteDmp with 3 DoF.
        weights: (3, m) orientation weights, rad.
        start: q₀ (4,); goal: g (4,), unit quaternions [w, x, y, z].
    """
    position: DiscreteDmp
    weights: np.ndarray
    start: np.ndarray
    goal: np.ndarray
    gains: DmpGains = field(default_factory=DmpGains)

    def __post_init__(self):
        if self.position.num_dofs != 3:
            raise InputError(f"the position part needs 3 DoF, got {self.position.num_dofs}")
        for name in ("start", "goal"):
            q = np.asarray(getattr(self, name), dtype=float)
            if q.shape != (4,) or abs(np.linalg.norm(q) - 1) > 1e-6:
                raise InputError(f"{name} must be a unit quaternion [w, x, y, z], got {q}")
            object.__setattr__(self, name, q)

    def Rollout(self, times, *, goal_position=None, goal_orientation=None,
                duration=None) -> Pose:
        """The motion from rest at the start over uniformly spaced `times` (s,
        from 0); the orientation by semi-implicit Euler on the sphere at the
        sample step."""
        times = np.asarray(times, dtype=float)
        tau = self.position.duration if duration is None else float(duration)
        linear = self.position.Rollout(times, goal=goal_position, duration=tau)
        goal = self.goal if goal_orientation is None else np.asarray(goal_orientation)
        g, h = self.gains, times[1] - times[0]
        centers, widths = PhaseCenters(self.weights.shape[1], g.alpha_x, g.overlap)
        x = np.exp(-g.alpha_x * times / tau)
        forcing = PhaseBasis(x, centers, widths) @ self.weights.T
        q, eta = self.start.copy(), np.zeros(3)
        orientation, omega = np.empty((len(times), 4)), np.empty((len(times), 3))
        for k in range(len(times)):
            orientation[k], omega[k] = q, eta / tau
            q, eta = OrientationStep(q, eta, x[k], forcing[k], goal, self.start, g, h, tau)
        return Pose(times, linear.position, orientation, omega)


def OrientationStep(q, eta, x, forcing, goal, start, gains: DmpGains, h, tau):
    """(q, η) one step of h s on from (q, η) at phase x with the forcing f(x)
    (3,): semi-implicit Euler for η, then q turned on the sphere."""
    error = RotationVector(Multiply(goal, Conjugate(q)))
    pull_at_start = RotationVector(Multiply(goal, Conjugate(start)))
    eta = eta + h / tau * gains.alpha_z * (
        gains.beta_z * (error - pull_at_start * x + forcing) - eta)
    return Multiply(FromRotationVector(h * eta / tau), q), eta


def ImitatePose(times, positions, orientations, num_weights: int, *,
                gains: DmpGains = DmpGains()) -> CartesianDmp:
    """The Cartesian primitive of a demonstration: positions (N, 3) m and unit
    quaternions (N, 4) [w, x, y, z] at uniformly spaced `times` (N,) s."""
    times = np.asarray(times, dtype=float)
    Q = np.asarray(orientations, dtype=float)
    if Q.ndim != 2 or Q.shape[1] != 4 or len(Q) != len(times):
        raise InputError(f"orientations must be (N, 4) quaternions, got {Q.shape}")
    if np.abs(np.linalg.norm(Q, axis=1) - 1).max() > 1e-6:
        raise InputError("orientations must be unit quaternions")
    position = Imitate(times, positions, num_weights, gains=gains)
    t = times - times[0]
    tau, h = float(t[-1]), t[1] - t[0]
    Q = Q * np.sign(np.sum(Q * np.roll(Q, 1, axis=0), axis=1, keepdims=True) + 1e-300)
    steps = RotationVector(Multiply(Q[1:], Conjugate(Q[:-1]))) / h  # ω at midpoints
    omega = np.vstack([np.zeros(3), (steps[1:] + steps[:-1]) / 2, np.zeros(3)])
    omega_dot = np.gradient(omega, t, axis=0, edge_order=2)
    error = RotationVector(Multiply(Q[-1], Conjugate(Q)))
    x = np.exp(-gains.alpha_x * t / tau)
    a, b = gains.alpha_z, gains.beta_z
    forcing = ((tau ** 2 * omega_dot + a * tau * omega) / (a * b) - error
               + error[0] * x[:, None])
    centers, widths = PhaseCenters(num_weights, gains.alpha_x, gains.overlap)
    Phi = PhaseBasis(x, centers, widths)
    weights = RidgeWeights(Phi, forcing)
    return CartesianDmp(position, weights, Q[0], Q[-1], gains)
