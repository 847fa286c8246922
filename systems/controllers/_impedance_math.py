"""The arithmetic of the Cartesian impedance loop (seed chapter 2, section 2.3).

Pure functions shared by the one-block-per-stage systems and the fused
`CartesianImpedanceController`, so both compute the same numbers. They work on
numpy arrays of float or of pydrake AutoDiffXd (dtype=object), so the systems
that use them are scalar-convertible, and of `_traced.Symbol`s, from which the
fused controller traces its tick once into a casadi Function. Branches go through
`_traced.Select`, which serves all three.

Conventions: a pose is (7,) [x, y, z, qw, qx, qy, qz] (eq. 2.7), a twist (6,)
[vx, vy, vz, ωx, ωy, ωz] (eq. 2.8), a wrench (6,) [fx, fy, fz, τx, τy, τz]
(eq. 2.9), all expressed in the world frame W unless a name says otherwise.
"""

import numpy as np

from drakeloop.systems.controllers._traced import Largest, Select, Solve


def _Items(a):
    """The entries of a small vector as Python scalars (floats or AutoDiffXd):
    arithmetic on them is several times faster than on numpy scalars."""
    return a.tolist() if isinstance(a, np.ndarray) else list(a)


def Cross(a, b):
    """a × b of (3,) vectors; np.cross costs ~15 µs of overhead per call."""
    a0, a1, a2 = _Items(a)
    b0, b1, b2 = _Items(b)
    return np.array([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0])


def QuaternionMultiply(a, b):
    """Hamilton product a ⊗ b of quaternions given as (4,) [w, x, y, z]."""
    aw, ax, ay, az = _Items(a)
    bw, bx, by, bz = _Items(b)
    return np.array([
        aw * bw - ax * bx - ay * by - az * bz,
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
    ])


def OrientationError(q_ref, q_act):
    """Eq. 2.11: the orientation error (3,) rad between two unit quaternions.

    q_Δ = q_ref ⊗ q_act*, taken with q_Δw ≥ 0 (the shorter way round); the error is
    acos(q_Δw) times the unit axis of q_Δ, i.e. half the rotation angle about that
    axis (the quaternion logarithm), as the seed defines it.
    """
    q_conj = np.array([q_act[0], -q_act[1], -q_act[2], -q_act[3]])
    q_delta = QuaternionMultiply(q_ref, q_conj)
    q_delta = q_delta * Select(q_delta[0] < 0, -1.0, 1.0)
    v = q_delta[1:]
    norm_squared = v[0] * v[0] + v[1] * v[1] + v[2] * v[2]
    vanishing = norm_squared < 1e-24
    norm = np.sqrt(Select(vanishing, 1.0, norm_squared))
    w = Select(q_delta[0] < 1.0, q_delta[0], q_delta[0] * 0.0 + 1.0)
    # acos(w) / |v| → 1 as the rotation vanishes.
    return v * Select(vanishing, 1.0, np.arccos(w) / norm)


def QuaternionFromRotation(R):
    """The unit quaternion (4,) [w, x, y, z], w ≥ 0, of a rotation matrix (3, 3)
    (Shepperd's method: of the four ways to read it, the one under the largest
    square root). Through `Select`, so that it traces; pinocchio's
    `Quaternion(R)` on floats gives the same to round-off."""
    (r00, r01, r02), (r10, r11, r12), (r20, r21, r22) = R
    ways = [  # (4 q_k², then 4 q_k times each of w, x, y, z, with 4 q_k q_k left out)
        (1.0 + r00 + r11 + r22, [None, r21 - r12, r02 - r20, r10 - r01]),
        (1.0 + r00 - r11 - r22, [r21 - r12, None, r01 + r10, r02 + r20]),
        (1.0 - r00 + r11 - r22, [r02 - r20, r01 + r10, None, r12 + r21]),
        (1.0 - r00 - r11 + r22, [r10 - r01, r02 + r20, r12 + r21, None])]
    quaternions = []
    for k, (square, products) in enumerate(ways):
        s = 2.0 * np.sqrt(Select(square > 0.25, square, square * 0.0 + 1.0))  # 4 q_k
        quaternions.append(np.array([0.25 * s if i == k else products[i] / s
                                     for i in range(4)]))
    largest = ways[0][0]
    quaternion = quaternions[0]
    for square, candidate in zip([w[0] for w in ways[1:]], quaternions[1:]):
        pick = square > largest
        quaternion = Select(pick, candidate, quaternion)
        largest = Select(pick, square, largest)
    return quaternion * Select(quaternion[0] < 0.0, -1.0, 1.0)


def DesiredWrench(pose, velocity, pose_ref, velocity_ref, stiffness, damping):
    """Eq. 2.10: ft_desired = K (x_ref − x) + D (ẋ_ref − ẋ), (6,) N, N·m."""
    error = np.concatenate([
        pose_ref[:3] - pose[:3], OrientationError(pose_ref[3:], pose[3:])])
    return stiffness * error + damping * (velocity_ref - velocity)


def CommandedAcceleration(
        brake_factor, brake_gain, force_gain, wrench_desired, wrench_actual,
        velocity):
    """Eq. 2.18: ẍ_cmd = α (−B ẋ) + (1 − α) Kψ (ft_desired − ft_act), (6,)."""
    return (brake_factor * (-brake_gain * velocity)
            + (1.0 - brake_factor) * force_gain * (wrench_desired - wrench_actual))


def NextContactState(
        brake_factor, in_contact, wrench_actual, use_braking, release_factor,
        contact_on_force, contact_off_force):
    """The contact state machine of figure 2.2, one controller tick.

    Contact starts when |f| (the force part of ft_act) rises above
    `contact_on_force` N and ends when it falls below `contact_off_force` N. The
    brake factor α is 0 before the first contact, jumps to 1 whenever a contact
    starts, and from there falls by `release_factor` per tick to 0, where it stays
    (it keeps falling through a bounce, so braking also damps the rebound). With
    `use_braking` 0 (the vanilla regulator of eq. 2.17) α is always 0.

    Returns:
        (α_next, in_contact_next), each a scalar (1.0 or 0.0 for the flag).
    """
    f = wrench_actual[:3]
    force = np.sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2])
    contact_next = Select(
        force > contact_on_force, 1.0, Select(
            force < contact_off_force, 0.0, Select(in_contact > 0.5, 1.0, 0.0)))
    released = brake_factor - release_factor
    released = Select(released > 0.0, released, released * 0.0)
    starts = Select(in_contact < 0.5, brake_factor * 0.0 + 1.0, released)
    braked = Select(contact_next > 0.5, starts, released)
    return Select(use_braking < 0.5, brake_factor * 0.0, braked), contact_next


def _SmoothingFactor(period, cutoff):
    """α of an exponential smoother at `cutoff` Hz sampled every `period` s."""
    tau = 1.0 / (2.0 * np.pi * cutoff)
    return 1.0 / (1.0 + tau / period)


def OneEuroStep(x, x_hat, dx_hat, period, min_cutoff, beta, derivative_cutoff):
    """One step of the One Euro filter (Casiez, Roussel, Vogel, CHI 2012).

    The derivative of the signal is estimated and smoothed at `derivative_cutoff`
    Hz; the signal's cut-off grows with it, fc = min_cutoff + β |ẋ̂| Hz, so slow
    signals are smoothed hard and fast ones followed with little lag.

    Returns:
        (x_hat_next, dx_hat_next), each shaped like x.
    """
    dx = (x - x_hat) / period
    a_d = _SmoothingFactor(period, derivative_cutoff)
    dx_hat_next = a_d * dx + (1.0 - a_d) * dx_hat
    cutoff = min_cutoff + beta * np.abs(dx_hat_next)
    a = _SmoothingFactor(period, cutoff)
    return a * x + (1.0 - a) * x_hat, dx_hat_next


def CompensatedWrench(
        wrench_S, R_WS, p_WS, p_WT, velocity_S, acceleration_S, mass, p_SC_S,
        inertia_C_S, gravity_W):
    """Eq. 2.14–2.16: the interaction wrench, the payload's own wrench removed.

    Newton–Euler for everything mounted after the sensor (mass m, centre of mass C,
    rotational inertia I about C): the flange's wrench on the tool, the
    environment's wrench on the tool and gravity together accelerate it.

    Args:
        wrench_S: (6,) N, N·m, the wrench of the flange on the tool at the sensor
            origin S, expressed in S (what `ForceTorqueSensor` reports).
        R_WS: (3, 3) sensor orientation; p_WS, p_WT: (3,) m, sensor origin and
            tool centre point T in W.
        velocity_S, acceleration_S: (6,) [v; ω] and [a; ω̇] of frame S in W.
        mass: kg; p_SC_S: (3,) m, centre of mass in S; inertia_C_S: (3,) kg·m²,
            principal moments about C along S's axes; gravity_W: (3,) m/s².

    Returns:
        (6,) the wrench the robot applies to the environment, at T, in W.
    """
    f_fl = R_WS @ wrench_S[:3]
    tau_fl_S = R_WS @ wrench_S[3:]
    omega = velocity_S[3:]
    omega_dot = acceleration_S[3:]
    r = R_WS @ p_SC_S
    a_C = (acceleration_S[:3] + Cross(omega_dot, r)
           + Cross(omega, Cross(omega, r)))
    I_W = (R_WS * inertia_C_S) @ R_WS.T
    f_env = mass * a_C - mass * gravity_W - f_fl
    tau_env_C = (I_W @ omega_dot + Cross(omega, I_W @ omega)
                 - tau_fl_S + Cross(r, f_fl))
    tau_env_T = tau_env_C + Cross(p_WS + r - p_WT, f_env)
    return -np.concatenate([f_env, tau_env_T])


def InteractionWrench(wrench_S, R_WT, p_WT, V_WT, A_WS, p_TS_T, payload,
                      gravity_W):
    """`CompensatedWrench` from the tool centre point's pose and twist.

    The sensor frame S is rigidly offset from the tool frame T by p_TS_T (3,) m
    with the same orientation; `payload` is (7,) [mass, p_SC_S (3), inertia (3)].
    """
    p_TS_W = R_WT @ p_TS_T
    V_WS = np.concatenate([V_WT[:3] + Cross(V_WT[3:], p_TS_W), V_WT[3:]])
    return CompensatedWrench(
        wrench_S, R_WT, p_WT + p_TS_W, p_WT, V_WS, A_WS, payload[0],
        payload[1:4], payload[4:7], gravity_W)


def DampedPseudoInverseVelocity(J, twist, damping, velocity_limits):
    """Eq. 2.21 with damping: q̇ = Jᵀ (J Jᵀ + λ² I)⁻¹ ẋ, (n,) rad/s.

    If a joint would exceed its limit the whole q̇ is scaled down, which keeps the
    direction of the Cartesian motion.
    """
    JJt = J @ J.T + (damping * damping) * np.eye(J.shape[0])
    qdot = J.T @ Solve(JJt, twist)
    ratio = Largest(np.abs(qdot) / velocity_limits)
    return qdot / Select(ratio > 1.0, ratio, 1.0)
