"""Sim-to-sim fidelity: does a diagram driven by the net move like the real one?

The same joint scenario and reference run three times: with the scenario's own
series-elastic actuator (the "true" actuator, whose parameters the net never
saw), with the ideal actuator at that actuator's PD gains, and with an
`ActuatorNet` trained on logs of the true actuator. The joint motion of the
ideal and the net runs is compared with the true run's.
"""

import dataclasses
from typing import NamedTuple

import numpy as np

from drakeloop.diagrams.actuator.actuator_excitation import SetInitialActuatorState
from drakeloop.diagrams.joint.joint_loop import (
    CreateLoopContext,
    MakeJointLoop,
    MultisineReference,
    SimulateJointLoop,
)
from drakeloop.diagrams.joint.joint_station import JointStation
from drakeloop.errors import ScenarioError
from drakeloop.systems.actuators.series_elastic_actuator import DEFAULTS


class Fidelity(NamedTuple):
    t: np.ndarray
    joints: list
    positions: dict  # "true", "ideal", "net" → (N, n) joint positions (rad)
    rms: dict  # "ideal", "net" → RMS position difference to the true run (rad)
    joint_rms: dict  # "ideal", "net" → (n,) the same per joint (rad)


def _Run(scenario, kind, model="", parameters=None):
    s = dataclasses.replace(scenario, actuator=dataclasses.replace(
        scenario.actuator, kind=kind, model=str(model),
        parameters=dict(parameters or {})))
    loop = MakeJointLoop(s)
    q0 = MultisineReference(s, len(loop.joints)).value(0.0).ravel()
    context = CreateLoopContext(loop, initial_position=q0)
    SetInitialActuatorState(loop, context, q0)
    table, _ = SimulateJointLoop(loop, context, s.duration)
    columns = [f"{j}/position" for j in loop.joints]
    return loop.joints, table["t"].to_numpy(), table[columns].to_numpy()


def CompareActuators(scenario: JointStation, model_folder) -> Fidelity:
    """Runs `scenario` (actuator kind `sea`) as it is, with the ideal actuator at
    the SEA's kp, kd, and with the net in `model_folder`."""
    if scenario.actuator.kind != "sea":
        raise ScenarioError("actuator.kind: the fidelity check compares against a "
                            f"series-elastic actuator ('sea'), got "
                            f"'{scenario.actuator.kind}'")
    sea = DEFAULTS | scenario.actuator.parameters
    joints, t, true = _Run(scenario, "sea", parameters=scenario.actuator.parameters)
    _, _, ideal = _Run(scenario, "ideal", parameters=dict(kp=sea["kp"], kd=sea["kd"]))
    _, _, net = _Run(scenario, "net", model=str(model_folder))
    n = min(len(true), len(ideal), len(net))
    positions = dict(true=true[:n], ideal=ideal[:n], net=net[:n])
    joint_rms = {k: np.sqrt(np.mean((positions[k] - positions["true"]) ** 2, axis=0))
                 for k in ("ideal", "net")}
    rms = {k: float(np.sqrt(np.mean(joint_rms[k] ** 2))) for k in joint_rms}
    return Fidelity(t[:n], joints, positions, rms, joint_rms)


def PlotFidelity(fidelity: Fidelity, path):
    """Traces and differences for the joint where the ideal actuator is worst,
    and the per-joint RMS of both models."""
    import matplotlib.pyplot as plt
    f = fidelity
    j = int(np.argmax(f.joint_rms["ideal"]))
    fig = plt.figure(figsize=(11, 6.5))
    grid = fig.add_gridspec(2, 2, width_ratios=(3, 1))
    ax = fig.add_subplot(grid[0, 0])
    ax_error = fig.add_subplot(grid[1, 0], sharex=ax)
    ax_bars = fig.add_subplot(grid[:, 1])
    colors = dict(ideal="tab:red", net="tab:blue")
    ax.plot(f.t, f.positions["true"][:, j], "k", lw=1.2, label="true actuator (SEA)")
    ax.plot(f.t, f.positions["ideal"][:, j], colors["ideal"], lw=0.9,
            label="ideal actuator")
    ax.plot(f.t, f.positions["net"][:, j], colors["net"], lw=0.9, label="actuator net")
    ax.set_ylabel(f"{f.joints[j]} position (rad)")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    for kind in ("ideal", "net"):
        ax_error.plot(f.t, f.positions[kind][:, j] - f.positions["true"][:, j],
                      colors[kind], lw=0.9,
                      label=f"{kind} − true (RMS {f.joint_rms[kind][j]:.3g} rad)")
    ax_error.set_ylabel("difference (rad)")
    ax_error.set_xlabel("t (s)")
    ax_error.legend(fontsize=8)
    ax_error.grid(alpha=0.3)
    y = np.arange(len(f.joints))
    for offset, kind in ((-0.2, "ideal"), (0.2, "net")):
        ax_bars.barh(y + offset, f.joint_rms[kind], 0.4, color=colors[kind],
                     label=f"{kind} (all joints {f.rms[kind]:.3g})")
    ax_bars.set_yticks(y, f.joints, fontsize=8)
    ax_bars.invert_yaxis()
    ax_bars.set_xlabel("RMS difference to true (rad)")
    ax_bars.legend(fontsize=8)
    ax_bars.grid(alpha=0.3, axis="x")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
