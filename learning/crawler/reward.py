"""The crawler seed's Gaussian-mixture tracking reward (eq. 4.3)."""

import numpy as np

ALPHA = 0.9
SIGMA_V2 = 0.001  # (m/s)²
SIGMA_W2 = 0.01  # (rad/s)²


def GaussianMixtureReward(v_error, w_error, alpha=ALPHA, sigma_v2=SIGMA_V2,
                          sigma_w2=SIGMA_W2):
    """r = r_v · r_ω, r_x = α e^(−e²/σ²) + (1 − α) e^(−e²/(100 σ²)): 1 at zero
    error, in (0, 1] everywhere; the wide Gaussian keeps a slope far from it."""
    def Part(error, sigma2):
        e2 = np.square(error)
        return alpha * np.exp(-e2 / sigma2) + (1 - alpha) * np.exp(-e2 / (100 * sigma2))
    return Part(v_error, sigma_v2) * Part(w_error, sigma_w2)
