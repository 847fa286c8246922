"""Effects on a differential-drive base, for the gap workflow's diff-drive mode
(`drakeloop.optimisation.gap.diff_drive`, whose problem has `space = "base"`):
slip between the wheels and the ground, and forces the wheels must overcome (a
tether, rolling resistance, an unmodelled payload).

Two hooks, on the problem's arrays of one run:

- `Twist(problem, values, v, ω)`: the base twist the ground gives for the wheels' twist
  (v = (u_l + u_r)/2, ω = (u_r − u_l)/L from the wheels' ground speeds);
- `DriveColumns(problem, run)`: (N, k) drive force (N, along the heading) per unit
  of each linear parameter, given the nonlinear ones (`values`).
"""

import numpy as np

from drakeloop.effects.base import Effect, Parameter

BASE = "base"


class MobileEffect(Effect):
    target_kind = "base"
    stage = "load"

    @classmethod
    def Targets(cls, problem):
        if getattr(problem, "space", "joint") != BASE or not cls.Applies(problem):
            return []
        return [BASE]

    @classmethod
    def Applies(cls, problem) -> bool:
        """Whether the problem measures what this effect changes."""
        return problem.has_drive

    def Units(self, problem):
        return {p.name: p.unit for p in self.parameters}

    def Start(self, problem) -> dict[str, float]:
        """Where a fit starts: linear parameters just inside their lower bound
        (least squares started on a bound stays there), the others mid-range."""
        return {p.name: p.lower + 1e-3 * (p.upper - p.lower) if p.linear
                else 0.5 * (p.lower + p.upper) for p in self.parameters}

    def Starts(self, problem) -> list[dict[str, float]]:
        """Extra starting points for the nonlinear parameters (a grid)."""
        return [{}]

    def Twist(self, problem, values, v, w):
        return v, w

    def DriveColumns(self, problem, run, values) -> np.ndarray:
        return np.zeros((len(run.t), 0))


class WheelSlip(MobileEffect):
    """The ground moves slower (or faster) than the wheels, by a ratio that may
    change with speed, and the base turns with a bias:

        v = k v_w,  ω = k ω_w + b,  k = k₀ + k₁ (|v_w| − v_ref),

    k₀ the ratio at the log's median wheel speed v_ref (so it stays well
    determined when the speed hardly changes).

    (The Neato source fits a velocity scale and a yaw-rate bias, `runOptimizer.m`.)
    """

    name = "wheel_slip"
    stage = "motion"
    parameters = (Parameter("ratio", "1", 0.5, 1.5),
                  Parameter("ratio_per_speed", "s/m", -2.0, 2.0),
                  Parameter("yaw_bias", "rad/s", -0.5, 0.5))
    signature = "base_speed"
    exposed_by = "speed"
    description = "ground speed / wheel speed ≠ 1, and a yaw-rate bias"

    @classmethod
    def Applies(cls, problem):
        return problem.has_twist or problem.has_pose

    def Start(self, problem):
        return {"ratio": 1.0, "ratio_per_speed": 0.0, "yaw_bias": 0.0}

    def Twist(self, problem, values, v, w):
        k = values["ratio"] + values["ratio_per_speed"] * (np.abs(v)
                                                           - problem.reference_speed)
        return k * v, k * w + values["yaw_bias"]


class TetherForce(MobileEffect):
    """A tether pulling the base towards an anchor in the surface plane with a
    constant force T: the wheels push −T ĥ·(a − p)/‖a − p‖ more."""

    name = "tether_force"
    parameters = (Parameter("force", "N", 0.0, 500.0, linear=True),
                  Parameter("anchor_1", "m", -50.0, 50.0),
                  Parameter("anchor_2", "m", -50.0, 50.0))
    signature = "heading_towards_anchor"
    exposed_by = "heading"
    description = "a pull towards a fixed point"

    def Starts(self, problem):
        """A grid of anchors about and beyond the positions the log visits."""
        p = np.concatenate([r.pose[:, :2] for r in problem.runs])
        centre, reach = p.mean(axis=0), max(np.ptp(p, axis=0).max(), 0.5)
        axis = np.linspace(-3.0, 3.0, 5) * reach
        return [{"anchor_1": centre[0] + a, "anchor_2": centre[1] + b}
                for a in axis for b in axis]

    def DriveColumns(self, problem, run, values):
        towards = np.array([values["anchor_1"], values["anchor_2"]]) - run.pose[:, :2]
        towards /= np.maximum(np.linalg.norm(towards, axis=1, keepdims=True), 1e-6)
        return -np.sum(run.heading * towards, axis=1)[:, None]


class RollingResistance(MobileEffect):
    """A force c against the direction of travel (smoothed over 5 mm/s)."""

    name = "rolling_resistance"
    parameters = (Parameter("force", "N", 0.0, 500.0, linear=True),)
    signature = "any_motion"
    exposed_by = "speed"
    description = "a constant drag against the motion"

    def DriveColumns(self, problem, run, values):
        return np.tanh(run.speed / 0.005)[:, None]


class BasePayload(MobileEffect):
    """A mass the model lacks, riding on the base: it adds Δm (v̇ − g·ĥ)."""

    name = "base_payload"
    parameters = (Parameter("mass", "kg", 0.0, 1000.0, linear=True),)
    signature = "acceleration_or_climb"
    exposed_by = "heading"
    description = "an unmodelled mass"

    def DriveColumns(self, problem, run, values):
        return (run.acceleration - run.heading @ problem.gravity)[:, None]


MOBILE_EFFECTS = (WheelSlip, TetherForce, RollingResistance, BasePayload)
