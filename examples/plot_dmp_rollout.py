"""
Imitate a demonstration with a movement primitive and drive the arm with it
===========================================================================

A discrete dynamic movement primitive (Ijspeert, Schaal et al.) is fitted in one
shot to a demonstrated joint motion, rolled out towards a goal it was never shown,
and then drives arm6's six joints in a Drake diagram as the source of their
position references (:class:`~drakeloop.systems.primitives.dmp_source.DmpSource`).
"""

# %%
# The demonstration: 2 s of a minimum-jerk motion of arm6 from its working pose,
# written as a log (any log of the project's format with ``…/position`` columns is
# a demonstration; ``drakeloop dmp fit`` takes one).
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from drakeloop.diagrams.joint.joint_loop import (
    CreateLoopContext,
    MakeJointLoop,
    SimulateJointLoop,
)
from drakeloop.diagrams.scenario import LoadSetup
from drakeloop.learning.primitives.demonstration import FitLog
from drakeloop.logs import ColumnSpec, ReadLog, WriteLog
from drakeloop.systems.primitives.dmp_source import DmpSource

arm = LoadSetup("arm6_joints")
joints = ["shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint", "wrist_1_joint",
          "wrist_2_joint", "wrist_3_joint"]
start = np.asarray(arm.reference.offset)
end = start + [0.6, 0.3, -0.4, 0.2, 0.5, -0.8]
t = np.arange(0.0, 2.0 + 5e-4, 1e-3)
s = t / t[-1]
blend = 10 * s**3 - 15 * s**4 + 6 * s**5  # minimum jerk, at rest at both ends
table = pd.DataFrame({"t": t} | {f"{j}/position": start[i] + blend * (end - start)[i]
                                 for i, j in enumerate(joints)})
columns = {f"{j}/position": ColumnSpec(f"{j}/position", "rad", "measurement")
           for j in joints}
demo = ReadLog(WriteLog(table, Path("out/gallery/dmp/demonstration.csv"), columns))

# %%
# Fit: 30 weights per joint, by ridge regression; the reproduction error per joint.
fitted = FitLog(demo, num_weights=30)
print({s.split("/")[0]: f"{1e3 * e:.3f} mrad" for s, e in fitted.fit["rmse"].items()})

# %%
# Roll it out towards a new goal, slower (τ = 3 s), as the reference of arm6's
# cascaded position controllers, and simulate the arm.
goal = end + [-0.3, 0.2, 0.2, 0.0, -0.2, 0.4]
source = DmpSource(fitted.dmp)
loop = MakeJointLoop(arm, reference=source, log_period=0.01)
context = CreateLoopContext(loop, initial_position=start)
source_context = source.GetMyMutableContextFromRoot(context)
source.SetGoal(source_context, goal)
source.SetDuration(source_context, 3.0)
log, _ = SimulateJointLoop(loop, context, 3.5)
planned = fitted.dmp.Rollout(log.t.to_numpy(), goal=goal, duration=3.0).position

figure, axis = plt.subplots(figsize=(8, 4))
for i, joint in enumerate(joints):
    line, = axis.plot(log.t, planned[:, i], lw=1, label=joint)
    axis.plot(log.t, log[f"{joint}/position"], "--", color=line.get_color(), lw=1)
    axis.plot(3.0, goal[i], "x", color="k")
axis.set(xlabel="t (s)", ylabel="joint position (rad)",
         title="primitive (solid) and the arm following it (dashed); goals ×")
axis.legend(fontsize=7, ncol=2)
figure.tight_layout()
errors = [np.abs(log[f"{j}/position"] - planned[:, i]).max() for i, j in enumerate(joints)]
print(f"largest tracking error: {max(errors):.4f} rad")
