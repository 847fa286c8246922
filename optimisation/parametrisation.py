"""Reduced search spaces for tuning: a few bounded numbers mapped to a
controller's full parameter set.

`ImpedanceSpace` is the cobot thesis's 7-D reduction of the impedance loop's 25
parameters (section 3.2, eq. 3.3) with the bounds of eq. 3.6 where the extract is
legible. The extract's eq. 3.3 is garbled: what survives is the translational
stiffness diagonal filled by θ₀ and the brake release ratio = θ₆; eq. 3.6's
bounds for θ₀ (5000–20000), θ₁ (1000–10000) and θ₆ (0.0005–0.003) fit our
stiffness (N/m), damping (N·s/m) and release factor, and are used as given. The
other four are ours, in our units: θ₂, θ₃ the rotational stiffness and damping,
θ₄ the translational force gain (the rotational one keeps the default ratio,
0.3 / 0.008), θ₅ the brake gain of all six axes. `QpSpace` does the same for the
QP baseline's impedance (stiffness, damping, virtual mass).
"""

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from drakeloop.errors import InputError


@dataclass(frozen=True)
class Dimension:
    name: str
    lower: float
    upper: float
    unit: str = ""


class ReducedSpace:
    """Bounded dimensions and a map θ → controller gains (name → value).

    Raises:
        ValueError: a dimension whose lower bound is not below its upper bound.
    """

    def __init__(self, dimensions, mapping: Callable[[np.ndarray], dict],
                 controller: str):
        self.dimensions = tuple(dimensions)
        for d in self.dimensions:
            if not (np.isfinite(d.lower) and np.isfinite(d.upper) and d.lower < d.upper):
                raise InputError(f"bounds of '{d.name}': need lower < upper, got "
                                 f"[{d.lower}, {d.upper}]")
        self._mapping = mapping
        self.controller = controller
        self.lower = np.array([d.lower for d in self.dimensions])
        self.upper = np.array([d.upper for d in self.dimensions])

    @property
    def names(self) -> list[str]:
        return [d.name for d in self.dimensions]

    def FromUnit(self, u) -> np.ndarray:
        return self.lower + np.asarray(u, float) * (self.upper - self.lower)

    def ToUnit(self, theta) -> np.ndarray:
        return (np.asarray(theta, float) - self.lower) / (self.upper - self.lower)

    def Gains(self, theta) -> dict:
        theta = np.asarray(theta, float)
        if theta.shape != self.lower.shape:
            raise InputError(f"θ needs {len(self.lower)} values, got {theta.shape}")
        return self._mapping(theta)

    def WithBounds(self, bounds: dict[str, tuple[float, float]]) -> "ReducedSpace":
        """The same space with some dimensions' (lower, upper) replaced."""
        unknown = set(bounds) - set(self.names)
        if unknown:
            raise InputError(f"unknown dimension(s) {sorted(unknown)}; known: "
                             f"{self.names}")
        dims = [Dimension(d.name, *bounds.get(d.name, (d.lower, d.upper)), d.unit)
                for d in self.dimensions]
        return ReducedSpace(dims, self._mapping, self.controller)


ROTATIONAL_FORCE_GAIN_RATIO = 0.3 / 0.008  # the defaults' ratio


def _ImpedanceGains(theta) -> dict:
    k_t, d_t, k_r, d_r, force_gain, brake_gain, release = theta
    return dict(stiffness=[k_t] * 3 + [k_r] * 3, damping=[d_t] * 3 + [d_r] * 3,
                force_gain=[force_gain] * 3
                + [force_gain * ROTATIONAL_FORCE_GAIN_RATIO] * 3,
                brake_gain=[brake_gain] * 6, brake_release_factor=release)


def ImpedanceSpace() -> ReducedSpace:
    """θ = [K_t, D_t, K_r, D_r, force gain, brake gain, brake release factor]."""
    return ReducedSpace([
        Dimension("translational_stiffness", 5000.0, 20000.0, "N/m"),
        Dimension("translational_damping", 1000.0, 10000.0, "N·s/m"),
        Dimension("rotational_stiffness", 100.0, 1000.0, "N·m/rad"),
        Dimension("rotational_damping", 10.0, 200.0, "N·m·s/rad"),
        Dimension("force_gain", 0.002, 0.02, "(m/s²)/N"),
        Dimension("brake_gain", 5.0, 100.0, "1/s"),
        Dimension("brake_release_factor", 0.0005, 0.003, "1/tick"),
    ], _ImpedanceGains, "impedance")


def _QpGains(theta) -> dict:
    k_t, d_t, mass, k_r, d_r = theta
    return dict(stiffness=[k_t] * 3 + [k_r] * 3, damping=[d_t] * 3 + [d_r] * 3,
                virtual_mass=[mass] * 3 + [0.5] * 3)


def QpSpace() -> ReducedSpace:
    """θ = [K_t, D_t, virtual mass, K_r, D_r] of the QP baseline's impedance."""
    return ReducedSpace([
        Dimension("translational_stiffness", 2000.0, 20000.0, "N/m"),
        Dimension("translational_damping", 1000.0, 10000.0, "N·s/m"),
        Dimension("virtual_mass", 20.0, 100.0, "kg"),
        Dimension("rotational_stiffness", 100.0, 1000.0, "N·m/rad"),
        Dimension("rotational_damping", 10.0, 200.0, "N·m·s/rad"),
    ], _QpGains, "qp")


SPACES = dict(impedance=ImpedanceSpace, qp=QpSpace)
