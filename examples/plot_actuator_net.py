"""
Train an actuator net and drive a joint with it
===============================================

An actuator net (Hwangbo et al., Science Robotics 2019) learns a drive's torque
from the position error and velocity over a short history, and replaces the ideal
actuator in a diagram. Here the "drive" is a series-elastic actuator on the
single-joint test stand whose parameters the net is not told; on a robot it is a log
with ``<joint>/position_command``, ``position``, ``velocity`` and ``effort``.
"""

# %%
# Logs: 60 s of the stand's SEA following gait-like strides at 400 Hz, written and
# read back in the log format.
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from drakeloop.diagrams.actuator.actuator_stand import CollectStandLog, MakeActuator
from drakeloop.learning.actuator_net.data import JointSeries
from drakeloop.learning.actuator_net.train import (
    Evaluate,
    FitLinearPd,
    Train,
    TrainSettings,
)
from drakeloop.logs import ReadLog, WriteLog
from drakeloop.systems.actuators.actuator_net import ActuatorNet
from drakeloop.systems.actuators.actuator_net_model import LoadModel

RATE = 400.0  # Hz: the net runs at the rate it was trained at
out = Path("out/gallery/actuator_net")
table, columns = CollectStandLog(MakeActuator("sea", 1 / RATE), programme="gait",
                                 duration=60.0, rate=RATE, seed=0)
series = JointSeries(ReadLog(WriteLog(table, out / "sea.parquet", columns)))

# %%
# Train the seed's network (e and v at t, t − 10 ms, t − 20 ms; 3 × 32 softsign) on
# the first 80 % in time, and compare it on the last 20 % with the best-fit linear PD
# τ = a·e + b·v + c. The model is weights plus JSON, no pickle.
settings = TrainSettings(epochs=60, batch_size=512)
model = Train(series, settings)
folder = model.Save(out / "net")
tail = series[0].Slice(int(0.8 * len(series[0].t)), len(series[0].t))
evaluation = Evaluate(model, tail, linear_pd=FitLinearPd(series, settings))
print({name: round(value, 3) for name, value in evaluation.rms.items()}, "N·m RMS")

# %%
# Use it: the net, loaded from its folder, is the stand's actuator (a Drake
# system with the same ports), on strides it never saw; the joint's motion against
# the true SEA's under the same command.
net = ActuatorNet(LoadModel(folder), num_joints=1, period=1 / RATE)
driven, _ = CollectStandLog(net, programme="gait", duration=10.0, rate=RATE, seed=1)
truth, _ = CollectStandLog(MakeActuator("sea", 1 / RATE), programme="gait",
                           duration=10.0, rate=RATE, seed=1)
q = "stand_joint/position"
print(f"joint motion, net against the true SEA: "
      f"{np.sqrt(np.mean((driven[q] - truth[q]) ** 2)):.4f} rad RMS")
figure, (top, bottom) = plt.subplots(2, 1, figsize=(8, 5), sharex=False)
top.plot(evaluation.t, evaluation.measured, label="SEA (held out)", lw=1)
top.plot(evaluation.t, evaluation.net, label="actuator net", lw=1)
top.plot(evaluation.t, evaluation.linear_pd, label="best-fit linear PD", lw=0.8)
top.set(xlabel="t (s)", ylabel="torque (N·m)")
top.legend(fontsize=8)
bottom.plot(truth.t, truth[q], label="true SEA", lw=1)
bottom.plot(driven.t, driven[q], "--", label="actuator net", lw=1)
bottom.set(xlabel="t (s)", ylabel="joint position (rad)")
bottom.legend(fontsize=8)
figure.tight_layout()
