"""
Find a friction the model lacks
===============================

The gap workflow on a log it did not make: a single-joint test stand is simulated
with a viscous friction its model does not have, the log is written and read back in
the project's log format, and :func:`~drakeloop.optimisation.gap.workflow.RunGap`
finds where the model and the log disagree, names the missing effect, fits it and
shows the gap shrink on data it never fitted. On your own machine, the log is a
recording and its sidecar (:doc:`../guides/logs`); the rest is the same.
"""

# %%
# The "machine": the stand with the hidden friction, its plant stepping four times
# per control period, logged at 1 kHz.
from dataclasses import replace
from pathlib import Path

import matplotlib.pyplot as plt

from drakeloop.diagrams.joint.joint_loop import (
    CreateLoopContext,
    MakeJointLoop,
    SimulateJointLoop,
)
from drakeloop.diagrams.joint.joint_station import EffectConfig, WithEffects
from drakeloop.diagrams.scenario import LoadSetup
from drakeloop.logs import ReadLog, WriteLog
from drakeloop.optimisation.gap.workflow import RunGap

stand = LoadSetup("test_stand")
hidden = [EffectConfig("viscous_friction", "stand_joint", {"coefficient": 0.6})]
machine = replace(WithEffects(stand, hidden), time_step=stand.controller_period / 4)
loop = MakeJointLoop(machine, log_period=stand.controller_period)
context = CreateLoopContext(loop, initial_position=stand.reference.offset)
table, columns = SimulateJointLoop(loop, context, stand.duration)
path = WriteLog(table, Path("out/gallery/friction/log.parquet"), columns)

# %%
# The model is the stand without the friction. The workflow compares, localises,
# fits every candidate effect and names what the held-out data confirms.
result = RunGap(stand, ReadLog(path))
print(result.Format())

# %%
# What it found, against what was hidden:
for effect in result.report["effects"]:
    values = {name: p["value"] for name, p in effect["parameters"].items()}
    print(effect["name"], effect["target"], values, "(hidden: coefficient 0.6)")
error = result.report["relative_error"]
figure, axis = plt.subplots(figsize=(5, 3.5))
axis.bar(["model", "model + found effect"],
         [error["heldout_before"], error["heldout_after"]], color=["grey", "tab:green"])
axis.set(ylabel="held-out relative error", yscale="log",
         title="the gap, on data the fit never saw")
figure.tight_layout()
