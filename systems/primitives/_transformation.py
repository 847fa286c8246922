"""The transformation system shared by discrete and rhythmic primitives, solved
exactly over sampled targets.

τ ż = α_z (β_z (G − y) − z), τ ẏ = z: a critically damped spring-damper
(β_z = α_z/4) that pulls y towards a target G. For a G linear between samples
the discrete system is exact (first-order hold), and over all samples it is two
second-order IIR filters (scipy's lfilter; a Python loop over the samples is
20× slower at 50 DoF).
"""

import numpy as np
from scipy.linalg import expm
from scipy.signal import lfilter


def FirstOrderHold(alpha_z, beta_z, tau, h):
    """(Φ, Γ₀, Γ₁): s[k+1] = Φ s[k] + Γ₀ G[k] + Γ₁ G[k+1] for s = [y; z] and a
    target G linear over the step h s (τ in s)."""
    A = np.array([[0.0, 1.0 / tau], [-alpha_z * beta_z / tau, -alpha_z / tau]])
    B = np.array([0.0, alpha_z * beta_z / tau])
    M = np.zeros((4, 4))
    M[:2, :2], M[:2, 2], M[2, 3] = A * h, B * h, 1.0
    E = expm(M)
    return E[:2, :2], E[:2, 2] - E[:2, 3], E[:2, 3]


def _Filter(Phi, v):
    """s (N, 2, n) of s[k+1] = Φ s[k] + v[k], s[0] = 0, for v (2, N, n):
    S(z) = (zI − Φ)⁻¹ V(z), numerators over the common det(zI − Φ)."""
    a = [1.0, -np.trace(Phi), np.linalg.det(Phi)]
    y = (lfilter([0.0, 1.0, -Phi[1, 1]], a, v[0], axis=0)
         + lfilter([0.0, 0.0, Phi[0, 1]], a, v[1], axis=0))
    z = (lfilter([0.0, 0.0, Phi[1, 0]], a, v[0], axis=0)
         + lfilter([0.0, 1.0, -Phi[0, 0]], a, v[1], axis=0))
    return y, z


def Respond(alpha_z, beta_z, tau, h, target, initial=None):
    """(y, z) (N, n) of the transformation system driven by `target` G (N, n)
    sampled every h s, from `initial` [y; z] (2, n) (default rest at 0)."""
    Phi, G0, G1 = FirstOrderHold(alpha_z, beta_z, tau, h)
    n = target.shape[1]
    v = G0[:, None, None] * target[:-1] + G1[:, None, None] * target[1:]  # (2, N−1, n)
    v = np.concatenate([v, np.zeros((2, 1, n))], axis=1)  # v[N−1] is never used
    y, z = _Filter(Phi, v)
    if initial is not None:  # + Φᵏ s₀: the response to v[−1] = s₀, one step on
        impulse = np.zeros((2, len(target) + 1, n))
        impulse[:, 0] = initial
        y0, z0 = _Filter(Phi, impulse)
        y, z = y + y0[1:], z + z0[1:]
    return y, z
