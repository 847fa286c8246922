"""Actuator effects: the commanded effort is delayed, lagged or clipped."""

import numpy as np
from scipy.signal import lfilter

from drakeloop.effects.base import ContextSetter, Effect, Parameter
from drakeloop.systems.effects.actuator_delay import ActuatorDelay as ActuatorDelayBlock
from drakeloop.systems.effects.effort_limit import EffortLimit
from drakeloop.systems.effects.first_order_lag import FirstOrderLag

MAX_DELAY = 0.1  # s


class _CommandEffect(Effect):
    """An actuator effect: it acts on commands, so it can show only where the log
    holds the commanded effort (not a torque sensor's reading)."""

    stage = "command"
    # "aligned": acts on the effort as the motion sees it (`AlignedEffort` of the
    # gap's inverse problem: the box mean of the held command about each stamp);
    # "held": on the held command itself.
    acts_on = "aligned"

    @classmethod
    def Targets(cls, problem):
        return [problem.joints[j] for j in problem.commanded]


def _Setter(block, method, name):
    """Calls `block.method(context, values[name])`."""
    return ContextSetter(block, lambda context, values: getattr(block, method)(
        context, values[name]))


def _OneJoint(parts, joint, block, name):
    """Puts `block` (size 1) in the actuator path of one joint."""
    block.set_name(f"{name}_{joint}")
    parts.AddActuatorStage(joint, block.get_input_port(0), block.get_output_port(0))


class ActuatorDelay(_CommandEffect):
    """The joint receives the command `delay` seconds late (a bus, a drive's
    computation)."""

    name = "actuator_delay"
    parameters = (Parameter("delay", "s", 0.0, MAX_DELAY),)
    signature = "high_effort_rate"
    exposed_by = "effort_rate"

    def Bounds(self, problem):
        return {"delay": (0.0, min(MAX_DELAY, 0.02 * problem.duration))}

    def Grid(self, problem):
        # Every half sample, so that the bounded search starts next to the
        # optimum (a coarse grid left it to a local search over many samples).
        lo, hi = self.Bounds(problem)["delay"]
        return [{"delay": d} for d in np.arange(0.5 * problem.h, hi, 0.5 * problem.h)]

    def Unresolved(self, problem, values):
        if values["delay"] < problem.h:
            return (f"a delay of {values['delay'] * 1e3:.3g} ms is under one sample "
                    f"({problem.h * 1e3:.3g} ms)")
        return None

    def Command(self, problem, values, effort):
        """Exact for any delay: the aligned effort is piecewise linear between
        stamps, so its shift is a linear interpolation."""
        j = self.JointIndex(problem)
        out = effort.copy()
        out[:, j] = np.interp(problem.t - values["delay"], problem.t, effort[:, j])
        return out

    def Insert(self, parts):
        block = parts.builder.AddSystem(ActuatorDelayBlock(1, parts.period, MAX_DELAY))
        _OneJoint(parts, self.target, block, "actuator_delay")
        return _Setter(block, "SetDelay", "delay")


class ActuatorLag(_CommandEffect):
    """The joint's effort follows the command through a first-order lag (a
    current loop of limited bandwidth)."""

    name = "actuator_lag"
    parameters = (Parameter("time_constant", "s", 1e-4, 0.2, log_scale=True),)
    signature = "high_effort_rate"
    exposed_by = "effort_rate"

    def Bounds(self, problem):
        return {"time_constant": (0.5 * problem.h, min(0.2, 0.02 * problem.duration))}

    def Grid(self, problem):
        lo, hi = self.Bounds(problem)["time_constant"]
        return [{"time_constant": T} for T in np.geomspace(lo, hi, 30)]

    def Unresolved(self, problem, values):
        if values["time_constant"] < problem.h:
            return (f"a time constant of {values['time_constant'] * 1e3:.3g} ms is "
                    f"under one sample ({problem.h * 1e3:.3g} ms)")
        return None

    def Command(self, problem, values, effort):
        """The lag's exact response to the aligned effort, which is linear
        between stamps (a first-order hold): y[k+1] = φ·y[k] + (1 − β)·e[k+1] +
        (β − φ)·e[k], φ = exp(−h/T), β = (T/h)(1 − φ); at rest at the start."""
        j = self.JointIndex(problem)
        T, h = values["time_constant"], problem.h
        phi = np.exp(-h / T)
        beta = T / h * (1.0 - phi)
        out = effort.copy()
        e = effort[:, j]
        out[:, j] = lfilter([1.0 - beta, beta - phi], [1.0, -phi], e,
                            zi=[beta * e[0]])[0]
        return out

    def Insert(self, parts):
        block = parts.builder.AddSystem(FirstOrderLag(1, parts.period))
        _OneJoint(parts, self.target, block, "actuator_lag")
        return _Setter(block, "SetTimeConstant", "time_constant")


class EffortSaturation(_CommandEffect):
    """The joint's effort is clipped to ±limit whatever the command asks."""

    name = "effort_saturation"
    acts_on = "held"
    parameters = (Parameter("limit", "{e}", 0.0, np.inf),)
    signature = "high_effort"
    exposed_by = "effort"

    def Bounds(self, problem):
        # The joint never gets more than the limit, so the limit is at least what
        # the measured motion took (the nominal model's effort, less a margin for
        # the effects it lacks).
        j = self.JointIndex(problem)
        command = np.abs(problem.raw_effort[:, j])
        needed = np.quantile(np.abs(problem.BaseEffort(problem.rows)[:, j]), 0.99)
        upper = 1.05 * float(command.max())
        return {"limit": (min(0.8 * float(needed), upper), upper)}

    def Grid(self, problem):
        lo, hi = self.Bounds(problem)["limit"]
        effort = np.abs(problem.raw_effort[:, self.JointIndex(problem)])
        levels = np.quantile(effort[(effort >= lo) & (effort <= hi)] if np.any(
            (effort >= lo) & (effort <= hi)) else [hi], np.linspace(0, 1, 30))
        return [{"limit": float(level)} for level in levels]

    def Command(self, problem, values, effort):
        j = self.JointIndex(problem)
        out = effort.copy()
        out[:, j] = np.clip(effort[:, j], -values["limit"], values["limit"])
        return out

    def Insert(self, parts):
        block = parts.builder.AddSystem(EffortLimit(1))
        _OneJoint(parts, self.target, block, "effort_saturation")
        return _Setter(block, "SetLimit", "limit")
