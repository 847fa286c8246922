"""
Tune a controller by Bayesian optimisation
==========================================

BoTorch's Gaussian process over the thesis' 7-D reduction of the impedance loop's
25 gains, a Sobol design first and then UCB, on the 1-D contact experiment's cost
(eq. 3.1: peak force, settling, contact loss, force variance) with a noisy force
sensor. Each trial only changes the Context of one diagram built once; every
proposal and evaluation is kept in ``trials.jsonl`` as it happens, so a killed run
resumes (``resume=True``). A small budget here; ``drakeloop tune`` runs the full one.
"""

# %%
import json
import shutil
from pathlib import Path

import matplotlib.pyplot as plt

from drakeloop.optimisation.bayes_tuner import TunerSettings
from drakeloop.optimisation.tuning_run import TuneContact

out = Path("out/gallery/tune")
shutil.rmtree(out, ignore_errors=True)  # this example starts over each time
summary = TuneContact(out, settings=TunerSettings(budget=12, initial=6), duration=2.0,
                      recheck=2)
print(json.dumps({k: summary[k] for k in ("evaluations", "failed")}))
print(f"best: mean cost {summary['best']['mean_cost']:.0f}; on fresh seeds "
      f"{summary['recheck']['mean']:.0f} against {summary['default_gains']['mean']:.0f} "
      "for the default gains")

# %%
# The cost of every trial and the best so far (``best_so_far.png``, one of the
# run's outputs beside ``best.yaml``, which ``drakeloop experiment --params`` takes).
trials = [json.loads(line) for line in (out / "trials.jsonl").read_text().splitlines()]
costs = [t["cost"] for t in trials if t.get("kind") == "trial" and t["status"] == "ok"]
best = [min(costs[:i + 1]) for i in range(len(costs))]
figure, axis = plt.subplots(figsize=(7, 3.5))
axis.plot(range(1, len(costs) + 1), costs, "o", label="trial")
axis.step(range(1, len(costs) + 1), best, where="post", label="best so far")
axis.set(xlabel="evaluation", ylabel="cost (eq. 3.1)", yscale="log")
axis.legend()
figure.tight_layout()
