"""Sim-to-sim fidelity: does a diagram driven by the net move like the real one?

The same joint scenario and reference run three times: with the "true" actuator
(a series-elastic actuator), with the ideal actuator at that actuator's PD gains,
and with an `ActuatorNet` trained on the true actuator's logs. The joint tracking
of the ideal and the net runs is compared with the true run's.
"""

import copy
from typing import NamedTuple

import numpy as np

from drakeloop.diagrams.joint_loop import (
    CreateLoopContext,
    MakeJointLoop,
    MultisineReference,
    SimulateJointLoop,
)
from drakeloop.systems.actuators.series_elastic_actuator import (
    DEFAULTS,
    SeriesElasticActuator,
)


class Fidelity(NamedTuple):
    t: np.ndarray
    positions: dict  # kind → (N, n) joint positions
    rms: dict  # "ideal", "net" → RMS position difference to the true run (rad)


def _Run(scenario, kind, **actuator):
    s = copy.deepcopy(scenario)
    s.actuator.kind = kind
    s.actuator.model = actuator.get("model", "")
    s.actuator.parameters = actuator.get("parameters", {})
    loop = MakeJointLoop(s)
    q0 = MultisineReference(s, len(loop.joints)).value(0.0).ravel()
    context = CreateLoopContext(loop, initial_position=q0)
    sea = loop.diagram.GetSubsystemByName("actuator")
    if isinstance(sea, SeriesElasticActuator):
        sea.SetMotorPosition(sea.GetMyMutableContextFromRoot(context), q0)
    table, _ = SimulateJointLoop(loop, context, s.duration)
    columns = [f"{j}/position" for j in loop.joints]
    return table["t"].to_numpy(), table[columns].to_numpy()


def CompareActuators(scenario, model_folder, sea_parameters=None) -> Fidelity:
    """Runs `scenario` with the true SEA, the ideal actuator and the net."""
    sea_parameters = dict(sea_parameters or {})
    sea = DEFAULTS | sea_parameters
    gains = dict(kp=sea["kp"], kd=sea["kd"])
    t, true = _Run(scenario, "sea", parameters=sea_parameters)
    _, ideal = _Run(scenario, "ideal", parameters=gains)
    _, net = _Run(scenario, "net", model=str(model_folder))
    n = min(len(true), len(ideal), len(net))
    positions = dict(true=true[:n], ideal=ideal[:n], net=net[:n])
    rms = {k: float(np.sqrt(np.mean((positions[k] - positions["true"]) ** 2)))
           for k in ("ideal", "net")}
    return Fidelity(t[:n], positions, rms)


def PlotFidelity(fidelity: Fidelity, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (ax, ax_error) = plt.subplots(2, 1, figsize=(10, 5.5), sharex=True)
    f = fidelity
    ax.plot(f.t, f.positions["true"][:, 0], "k", lw=1.2, label="true actuator (SEA)")
    ax.plot(f.t, f.positions["ideal"][:, 0], "tab:red", lw=0.9, label="ideal actuator")
    ax.plot(f.t, f.positions["net"][:, 0], "tab:blue", lw=0.9, label="actuator net")
    ax.set_ylabel("joint position (rad)")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    for kind, color in (("ideal", "tab:red"), ("net", "tab:blue")):
        ax_error.plot(f.t, f.positions[kind][:, 0] - f.positions["true"][:, 0], color,
                      lw=0.9, label=f"{kind} − true (RMS {f.rms[kind]:.3g} rad)")
    ax_error.set_ylabel("difference (rad)")
    ax_error.set_xlabel("t (s)")
    ax_error.legend(fontsize=8)
    ax_error.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
