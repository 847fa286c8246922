"""Episodes of the peg-in-hole insertion under the nominal insertion or a
trained residual policy, in the environment (`learning.insertion_env`), one
after another or in worker processes (`optimisation.executor`: a local pool or
Ray): what `drakeloop insertion eval` runs.

Each worker loads the policy once (`ConfigureWorker`) and runs the episodes it
is given (`EvaluateEpisode`); an episode's result does not depend on which
worker ran it.
"""

import numpy as np
import pandas as pd

from drakeloop.diagrams.hole_fixture import BelievedTop
from drakeloop.diagrams.insertion_loop import FrameHole
from drakeloop.learning.insertion_env import InsertionEnv

_WORKER = {}  # "policy" and "act": this process's policy (ConfigureWorker)


def PolicyFunction(policy: str):
    """observation → action: zeros for 'nominal' (the nominal insertion
    alone), else the trained policy in the folder `policy`."""
    if policy == "nominal":
        return lambda observation: np.zeros(3, np.float32)
    from drakeloop.learning.insertion_training import LoadPolicy
    return LoadPolicy(policy)


def RunEpisode(setup, act, meshcat=None) -> tuple[dict, pd.DataFrame]:
    """One episode of `setup` (its draws made) under `act`: (its row: success,
    time s (NaN if not in), peak force N over the force window and at one plant
    step, depth m, return; the tip (m) and the
    interaction force (N) every 0.1 s), recorded in `meshcat` if given."""
    env = InsertionEnv(setup=setup, randomise={}, meshcat=meshcat)
    observation, _ = env.reset(seed=0)
    if meshcat is not None:
        FrameHole(meshcat, setup)
        meshcat.StartRecording(set_visualizations_while_recording=False)
    samples, total = [], 0.0
    while True:
        observation, reward, terminated, truncated, info = env.step(act(observation))
        total += reward
        samples.append((info["time"], *info["tip"], info["force"]))
        if terminated or truncated:
            break
    if meshcat is not None:
        meshcat.StopRecording()
        meshcat.PublishRecording()
    log = pd.DataFrame(samples, columns=["t", "tip_x", "tip_y", "tip_z", "force"])
    row = dict(success=bool(info["success"]),
               time=info["time"] if info["success"] else np.nan,
               peak_force=info["peak_force"], step_peak_force=info["step_peak_force"],
               depth=float(BelievedTop(setup)[2] - log.tip_z.min()), reward=total)
    return row, log


def ConfigureWorker(policy: str):
    """Loads the policy this process's episodes run (an executor's initializer)
    and returns it; a process that has loaded it already (the caller of a serial
    executor) keeps the one it has."""
    import torch
    torch.set_num_threads(1)
    if _WORKER.get("policy") != policy:
        _WORKER.update(policy=policy, act=PolicyFunction(policy))
    return _WORKER["act"]


def EvaluateEpisode(setup) -> tuple[dict, pd.DataFrame]:
    """`RunEpisode` of `setup` under this process's policy."""
    if "act" not in _WORKER:
        raise RuntimeError("ConfigureWorker(policy) first")
    return RunEpisode(setup, _WORKER["act"])
