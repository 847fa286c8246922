"""Episodes of the peg-in-hole insertion under the nominal insertion or a
trained residual policy, in the environment (`learning.insertion_env`), one
after another or in worker processes (`optimisation.executor`: a local pool or
Ray): what `drakeloop insertion eval` runs.

Episode i of an evaluation seeded S is drawn with S + i (`EvaluationSetups`),
so that two evaluations of the same seed pair episode by episode. Each worker
loads the policy once (`ConfigureWorker`) and runs the episodes it is given
(`EvaluateEpisode`); an episode's result does not depend on which worker ran it.
"""

from typing import Callable, NamedTuple

import numpy as np
import pandas as pd

from drakeloop.diagrams.hole_fixture import BelievedTop
from drakeloop.diagrams.insertion_loop import FrameHole
from drakeloop.diagrams.scenario import DrawSetup, WithOverrides
from drakeloop.learning.insertion_env import InsertionEnv

OUTCOMES = ("success", "time", "peak_force", "step_peak_force", "depth", "reward",
            "stiffness_scale_x", "stiffness_scale_y", "stiffness_scale_z")
"""The columns of `RunEpisode`'s row; an episode's other columns are its draws."""

_WORKER = {}  # "policy" (its name) and "loaded" (its Policy): ConfigureWorker


class Policy(NamedTuple):
    """`act`: observation → action; `variable_impedance`: its action moves the
    stiffness too (`learning.insertion_env`)."""

    act: Callable
    variable_impedance: bool = False


def PolicyFunction(policy: str) -> Policy:
    """Zeros for 'nominal' (the nominal insertion alone), else the trained
    policy in the folder `policy`."""
    if policy == "nominal":
        return Policy(lambda observation: np.zeros(3, np.float32))
    from drakeloop.learning.insertion_training import LoadPolicy
    act, meta = LoadPolicy(policy)
    return Policy(act, meta["variable_impedance"])


def EvaluationSetups(scenario, episodes: int, seed: int, randomise: bool = True,
                     stiffness_scale: float = 1.0,
                     friction: float | None = None) -> list[tuple[object, dict]]:
    """Each episode's setup and the columns its row of episodes.csv records
    beside `OUTCOMES`: the draws (episode i drawn with `seed` + i, none if not
    `randomise`), then the fixture's hydroelastic modulus (Pa) scaled by
    `stiffness_scale` and, if given, its `friction`, both set over the draw."""
    setups = []
    for episode in range(episodes):
        setup, drawn = (DrawSetup(scenario, np.random.default_rng(seed + episode))
                        if randomise else (scenario.setup, {}))
        overrides = {"fixture.hydroelastic_modulus":
                     setup.fixture.hydroelastic_modulus * stiffness_scale}
        if friction is not None:
            overrides["fixture.friction"] = friction
        setups.append((WithOverrides(setup, overrides), {**drawn, **overrides}))
    return setups


def RunEpisode(setup, policy: Policy, meshcat=None) -> tuple[dict, pd.DataFrame]:
    """One episode of `setup` (its draws made) under `policy`: (its row:
    success, time s (NaN if not in), peak force N over the force window and at
    one plant step, depth m, return, and with variable impedance the mean
    factor on the x, y, z stiffness; the tip (m) and the interaction force (N)
    every 0.1 s, and the stiffness' factors), recorded in `meshcat` if given."""
    env = InsertionEnv(setup=setup, randomise={}, meshcat=meshcat,
                       variable_impedance=policy.variable_impedance)
    observation, _ = env.reset(seed=0)
    if meshcat is not None:
        FrameHole(meshcat, setup)
        meshcat.StartRecording(set_visualizations_while_recording=False)
    samples, total = [], 0.0
    while True:
        observation, reward, terminated, truncated, info = env.step(
            policy.act(observation))
        total += reward
        samples.append((info["time"], *info["tip"], info["force"],
                        *info.get("stiffness_scale", ())))
        if terminated or truncated:
            break
    if meshcat is not None:
        meshcat.StopRecording()
        meshcat.PublishRecording()
    stiffness = [f"stiffness_scale_{axis}" for axis in "xyz"]
    log = pd.DataFrame(samples, columns=["t", "tip_x", "tip_y", "tip_z", "force"]
                       + (stiffness if policy.variable_impedance else []))
    row = dict(success=bool(info["success"]),
               time=info["time"] if info["success"] else np.nan,
               peak_force=info["peak_force"], step_peak_force=info["step_peak_force"],
               depth=float(BelievedTop(setup)[2] - log.tip_z.min()), reward=total)
    if policy.variable_impedance:
        row.update({name: float(log[name].mean()) for name in stiffness})
    return row, log


def ConfigureWorker(policy: str) -> Policy:
    """Loads the policy this process's episodes run (an executor's initializer)
    and returns it; a process that has loaded it already (the caller of a serial
    executor) keeps the one it has."""
    import torch
    torch.set_num_threads(1)
    if _WORKER.get("policy") != policy:
        _WORKER.update(policy=policy, loaded=PolicyFunction(policy))
    return _WORKER["loaded"]


def EvaluateEpisode(setup) -> tuple[dict, pd.DataFrame]:
    """`RunEpisode` of `setup` under this process's policy."""
    if "loaded" not in _WORKER:
        raise RuntimeError("ConfigureWorker(policy) first")
    return RunEpisode(setup, _WORKER["loaded"])
