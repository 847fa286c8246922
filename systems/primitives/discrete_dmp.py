"""The discrete dynamic movement primitive as numbers: a learnable point attractor
(Schaal's slides 26–27 and 35; Ijspeert et al. 2013, with the goal term of
Pastor et al. 2009).

For each DoF, with phase x, position y and scaled velocity z = τẏ:

    τ ẋ = −α_x x                                   (canonical system, x(0) = 1)
    τ ż = α_z (β_z (G(x) − y) − z),   τ ẏ = z        (transformation system)
    G(x) = g − (g − y₀) x + k f(x),   f(x) = x Σ ψᵢ(x) wᵢ / Σ ψᵢ(x)

so the primitive is a critically damped spring (β_z = α_z/4) pulled towards a
moving target G that starts at y₀ + k f(1) and ends at the goal g. Gaussian
basis functions ψᵢ(x) = exp(−hᵢ (x − cᵢ)²) are spaced evenly in time.

Scaling to a new goal. k = (g − y₀)/(g_d − y₀_d), the ratio of the new to the
demonstrated amplitude, makes a new start and goal give the demonstration
scaled: y − y₀ = k (y_d − y₀_d) exactly (the system is linear in G − y₀ and G
scales by k). A goal moved closer to the start shrinks the motion, so it never
overshoots the new goal by more than the demonstration overshot its own
(movement_primitives' issue 70: with f unscaled, the demonstrated force pushes
past a goal that moved closer). Where the demonstration's net displacement is
less than half its range (|g_d − y₀_d| below `FLAT_AMPLITUDE` of it: a wave, a
hump, cos(2πt) over a period) the motion is mostly shape and the ratio blows it
up (with the threshold at 5 %, 4 s of arm6's multisine rolled out to a new goal
swung the pan to −4 rad); there k = 1 and the shape is kept as demonstrated.
The term −(g − y₀) x cancels the spring's pull towards g at the start, so the
acceleration there is the forcing's alone, wherever the goal is.

Starting in motion. A demonstration cut from a longer motion does not start at
rest: the primitive starts with its velocity ẏ₀_d, as the scaled velocity z₀ =
k τ_d ẏ₀_d (movement_primitives' `start_yd`): z is unchanged by a new τ (in
phase time the system does not depend on τ) and scales with k as the rest of the
motion does, so a rollout to a new goal and duration is still the demonstration
scaled and retimed. The acceleration at the start is then the demonstration's
too, since the target G is fitted from its velocity and acceleration.

Weights are in the units of the position (m or rad); times in s.
"""

import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import NamedTuple

import numpy as np

from drakeloop.errors import InputError
from drakeloop.systems.primitives._transformation import Respond

FORMAT = "drakeloop-dmp/1"
FLAT_AMPLITUDE = 0.5  # |g_d − y₀_d| / range of the demonstration below which k = 1


@dataclass(frozen=True)
class DmpGains:
    """Gains of the transformation and canonical systems (dimensionless).

    Args:
        alpha_z: spring-damper gain α_z (25 in Ijspeert et al. 2013).
        beta_z: β_z; α_z/4 is critically damped.
        alpha_x: canonical decay α_x; x(τ) = exp(−α_x), 0.01 at 4.6.
        overlap: height at which neighbouring basis functions cross (0..1).
    """
    alpha_z: float = 25.0
    beta_z: float = 6.25
    alpha_x: float = 4.6
    overlap: float = 0.5

    def __post_init__(self):
        for name in ("alpha_z", "beta_z", "alpha_x"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise InputError(f"gains.{name} must be a finite number > 0, got {value}")
        if not 0 < self.overlap < 1:
            raise InputError(f"gains.overlap must be in (0, 1), got {self.overlap}")


def PhaseCenters(num_weights: int, alpha_x: float, overlap: float):
    """(centers cᵢ, widths hᵢ) of `num_weights` Gaussians in phase, evenly
    spaced in time over [0, τ]; neighbours cross at height `overlap`."""
    if num_weights < 2:
        raise InputError(f"a primitive needs at least 2 weights per DoF, got {num_weights}")
    centers = np.exp(-alpha_x * np.linspace(0.0, 1.0, num_weights))
    gaps = np.abs(np.diff(centers))
    gaps = np.append(gaps, gaps[-1])
    return centers, -np.log(overlap) / (gaps / 2.0) ** 2


def PhaseBasis(x, centers, widths) -> np.ndarray:
    """x ψᵢ(x)/Σψ (…, m): the forcing term is this times the weights."""
    x = np.asarray(x, dtype=float)[..., None]
    psi = np.exp(-widths * (x - centers) ** 2)
    return x * psi / np.maximum(psi.sum(axis=-1, keepdims=True), 1e-300)


class Trajectory(NamedTuple):
    """A sampled motion: time (N,) s, position, velocity, acceleration (N, n)."""
    time: np.ndarray
    position: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray


@dataclass(frozen=True)
class DiscreteDmp:
    """A multi-DoF discrete primitive (n DoF, m weights each).

    Args:
        weights: (n, m), units of the position.
        start: y₀ (n,); goal: g (n,); duration: τ, s.
        demonstrated_amplitude: g_d − y₀_d (n,) of the demonstration; k is the
            ratio of g − y₀ to it (1 where the demonstration was flat).
        flat: (n,) bool, the DoFs whose demonstration returned near its start.
        gains: DmpGains.
        start_velocity: ẏ₀_d (n,), units of the position per s: the
            demonstration's velocity at its start (default zeros: from rest).
    """
    weights: np.ndarray
    start: np.ndarray
    goal: np.ndarray
    duration: float
    demonstrated_amplitude: np.ndarray
    flat: np.ndarray
    gains: DmpGains = field(default_factory=DmpGains)
    start_velocity: np.ndarray | None = None

    def __post_init__(self):
        w = np.asarray(self.weights, dtype=float)
        if w.ndim != 2:
            raise InputError(f"weights must be (DoF, weights), got shape {w.shape}")
        n = w.shape[0]
        if self.start_velocity is None:
            object.__setattr__(self, "start_velocity", np.zeros(n))
        for name in ("start", "goal", "demonstrated_amplitude", "start_velocity"):
            value = np.asarray(getattr(self, name), dtype=float)
            if value.shape != (n,):
                raise InputError(f"{name} must have {n} values, got shape {value.shape}")
            if not np.all(np.isfinite(value)):
                raise InputError(f"{name} must be finite, got {value}")
            object.__setattr__(self, name, value)
        if not np.all(np.isfinite(w)):
            raise InputError("weights must be finite")
        if not (math.isfinite(self.duration) and self.duration > 0):
            raise InputError(f"duration must be a finite number > 0 s, got {self.duration}")
        object.__setattr__(self, "weights", w)
        object.__setattr__(self, "flat", np.asarray(self.flat, dtype=bool).reshape(n))

    @property
    def num_dofs(self) -> int:
        return self.weights.shape[0]

    def Basis(self):
        g = self.gains
        return PhaseCenters(self.weights.shape[1], g.alpha_x, g.overlap)

    def Scale(self, start=None, goal=None) -> np.ndarray:
        """k (n,) for a start and goal (default the primitive's own)."""
        start = self.start if start is None else np.asarray(start, dtype=float)
        goal = self.goal if goal is None else np.asarray(goal, dtype=float)
        amplitude = np.where(self.flat, 1.0, self.demonstrated_amplitude)
        return np.where(self.flat, 1.0, (goal - start) / amplitude)

    def StartScaledVelocity(self, start=None, goal=None) -> np.ndarray:
        """z₀ = k τ_d ẏ₀_d (n,): the scaled velocity the primitive starts with
        for a start and goal (default its own), whatever its τ."""
        return self.Scale(start, goal) * self.duration * self.start_velocity

    def Target(self, x, start=None, goal=None) -> np.ndarray:
        """G(x) (…, n), the spring's moving target at phase x."""
        start = self.start if start is None else np.asarray(start, dtype=float)
        goal = self.goal if goal is None else np.asarray(goal, dtype=float)
        forcing = PhaseBasis(x, *self.Basis()) @ self.weights.T
        x = np.asarray(x, dtype=float)[..., None]
        return goal - (goal - start) * x + self.Scale(start, goal) * forcing

    def Rollout(self, times, *, start=None, goal=None, duration=None) -> Trajectory:
        """The motion from `start` (with the demonstration's start velocity,
        scaled: `StartScaledVelocity`) over uniformly spaced `times` (s, from 0),
        with start, goal and τ held. Integrated exactly for a target G that is
        linear between samples (first-order hold), so the only error is G's
        curvature within a sample."""
        times = np.asarray(times, dtype=float)
        tau = self.duration if duration is None else float(duration)
        start = self.start if start is None else np.asarray(start, dtype=float)
        goal = self.goal if goal is None else np.asarray(goal, dtype=float)
        steps = np.diff(times)
        if times.ndim != 1 or len(times) < 2 or times[0] != 0 or np.ptp(steps) > 1e-9 * tau:
            raise InputError("times must be uniformly spaced from 0, at least 2 samples")
        a, b = self.gains.alpha_z, self.gains.beta_z
        x = np.exp(-self.gains.alpha_x * times / tau)
        target = self.Target(x, start, goal) - start  # (N, n), about y₀
        initial = np.stack([np.zeros(self.num_dofs), self.StartScaledVelocity(start, goal)])
        y, z = Respond(a, b, tau, steps[0], target, initial)
        acceleration = a * (b * (target - y) - z) / tau ** 2
        return Trajectory(times, y + start, z / tau, acceleration)

    def ToJson(self) -> dict:
        return dict(format=FORMAT, kind="discrete", weights=self.weights.tolist(),
                    start=self.start.tolist(), goal=self.goal.tolist(),
                    duration=self.duration,
                    demonstrated_amplitude=self.demonstrated_amplitude.tolist(),
                    flat=self.flat.tolist(), gains=vars(self.gains).copy(),
                    start_velocity=self.start_velocity.tolist())


def Imitate(times, positions, num_weights: int, *, gains: DmpGains = DmpGains(),
            method: str = "ridge", regularization: float = 1e-10,
            start_acceleration: bool = False) -> DiscreteDmp:
    """The primitive that reproduces a demonstration, in one shot (slide 35).

    The demonstration's velocity and acceleration are its central differences;
    they give the target G at each sample (the transformation system solved for
    it), and the weights fit G by ridge regression over all basis functions at
    once (`method="ridge"`, movement_primitives') or by locally weighted
    regression (`"lwr"`, one weighted least squares per basis function, as on
    Schaal's slide 35). Measured on cos(2πt) over 1 s at 1 ms with 30 weights,
    the largest reproduction error is 5.2e-4 by ridge and 1.5e-2 by LWR, whose
    local fits ignore their neighbours' overlap; hence ridge by default.
    The primitive starts with the demonstration's velocity at its first sample
    (its second-order one-sided difference), its initial state, so that a
    demonstration cut from a longer motion is reproduced from its first
    sample on. With `start_acceleration` (ridge only) it also starts with the
    demonstration's acceleration: the fit is held to the target at the first
    sample (`PinnedRidgeWeights`), which is what sets the first acceleration,
    and a free fit leaves a step there (a torque step on a robot). Its price
    is the fit elsewhere. Measured on the tests' cut demonstration (30
    weights): free, −0.65 rad/s² at the start of a joint that starts at 0 and
    −0.81 for −1.46 on the other, 0.05 mrad RMS; held, 0.01 and −1.459, 0.2
    mrad RMS. A minimum-jerk rise with 25 weights: 1 mrad more near the start.

    Args:
        times: (N,) s, increasing; the duration τ is their span.
        positions: (N, n) or (N,).
        num_weights: m per DoF.
    """
    times, Y = DemonstrationArrays(times, positions, 3, "a demonstration")
    if np.any(np.diff(times) <= 0):
        raise InputError("a demonstration needs increasing times")
    if method not in ("lwr", "ridge"):
        raise InputError(f"method must be 'lwr' or 'ridge', got {method!r}")
    if start_acceleration and method != "ridge":
        raise InputError("start_acceleration is held by the ridge fit only, not by "
                         f"{method!r}")
    t = times - times[0]
    tau = float(t[-1])
    velocity = np.gradient(Y, t, axis=0, edge_order=2)
    acceleration = np.gradient(velocity, t, axis=0, edge_order=2)
    a, b = gains.alpha_z, gains.beta_z
    start, goal = Y[0], Y[-1]
    target = Y + (tau ** 2 * acceleration + a * tau * velocity) / (a * b)
    x = np.exp(-gains.alpha_x * t / tau)
    forcing = target - goal + (goal - start) * x[:, None]  # k = 1 on the demonstration
    centers, widths = PhaseCenters(num_weights, gains.alpha_x, gains.overlap)
    if method == "ridge":
        Phi = PhaseBasis(x, centers, widths)
        weights = (PinnedRidgeWeights if start_acceleration else RidgeWeights)(
            Phi, forcing, regularization)
    else:
        psi = np.exp(-widths * (x[:, None] - centers) ** 2)  # (N, m)
        weights = ((psi * x[:, None]).T @ forcing
                   / ((psi * x[:, None] ** 2).sum(axis=0)[:, None] + regularization)).T
    amplitude = goal - start
    span = np.ptp(Y, axis=0)
    flat = np.abs(amplitude) < FLAT_AMPLITUDE * np.maximum(span, 1e-12)
    return DiscreteDmp(weights, start, goal, tau, amplitude, flat, gains, velocity[0])


def DemonstrationArrays(times, positions, minimum: int, what: str):
    """(times (N,), positions (N, n)) as floats, checked: matching lengths, at
    least `minimum` samples, finite positions; `what` names it in errors."""
    times = np.asarray(times, dtype=float)
    Y = np.asarray(positions, dtype=float)
    Y = Y[:, None] if Y.ndim == 1 else Y
    if times.ndim != 1 or len(times) != len(Y) or len(times) < minimum:
        raise InputError(f"{what} needs matching times and positions (at least "
                         f"{minimum} samples), got {times.shape} and {Y.shape}")
    if not np.all(np.isfinite(Y)):
        raise InputError(f"{what} needs finite positions")
    return times, Y


def RidgeWeights(Phi, targets, regularization: float = 1e-10) -> np.ndarray:
    """Weights (n, m) minimising ‖Φ wᵀ − targets‖² + λ‖w‖², Φ (N, m), targets (N, n)."""
    return np.linalg.solve(Phi.T @ Phi + regularization * np.eye(Phi.shape[1]),
                           Phi.T @ targets).T


def PinnedRidgeWeights(Phi, targets, regularization: float = 1e-10) -> np.ndarray:
    """`RidgeWeights` held to reproduce the first row exactly (Φ₀ w = targets₀,
    a Lagrange multiplier per DoF)."""
    m = Phi.shape[1]
    kkt = np.zeros((m + 1, m + 1))
    kkt[:m, :m] = Phi.T @ Phi + regularization * np.eye(m)
    kkt[m, :m] = kkt[:m, m] = Phi[0]
    return np.linalg.solve(kkt, np.vstack([Phi.T @ targets, targets[:1]]))[:m].T


def DmpFromJson(data: dict, source="dmp.json") -> DiscreteDmp:
    """A primitive from `ToJson`'s dict; `source` names the file in errors."""
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        raise InputError(f"{source}: not a drakeloop primitive (format {FORMAT!r})")
    if data.get("kind") != "discrete":
        raise InputError(f"{source}: kind must be 'discrete', got {data.get('kind')!r}")
    try:
        gains = DmpGains(**data.get("gains", {}))
        return DiscreteDmp(np.array(data["weights"], dtype=float),
                           np.array(data["start"], dtype=float),
                           np.array(data["goal"], dtype=float), float(data["duration"]),
                           np.array(data["demonstrated_amplitude"], dtype=float),
                           np.array(data["flat"], dtype=bool), gains,
                           # files written before it: from rest
                           np.array(data.get("start_velocity", np.zeros(
                               len(data["start"]))), dtype=float))
    except KeyError as e:
        raise InputError(f"{source}: field {e} is missing") from None
    except (TypeError, ValueError) as e:  # InputError is a ValueError
        raise InputError(f"{source}: {e}") from None


def LoadDmp(path) -> DiscreteDmp:
    path = Path(path)
    try:
        data = json.loads(path.read_text())
    except json.JSONDecodeError as e:
        raise InputError(f"{path}: not JSON ({e})") from None
    return DmpFromJson(data, path)
