"""The main job's demo of the gap workflow on the arm.

A "measured" log is generated at run time from the arm6 joint scenario with
friction its model lacks (Coulomb and viscous on two joints, values drawn from
the seed) and realistic sensor noise; `RunGap` must find what was hidden.
"""

from pathlib import Path
from typing import NamedTuple

import numpy as np

from drakeloop.assets import FindAsset
from drakeloop.diagrams.joint.joint_station import EffectConfig
from drakeloop.diagrams.joint.synthetic_log import SensorNoise, WriteSyntheticLog
from drakeloop.diagrams.scenario import LoadSetup

SCENARIO = "scenarios/arm6_joints.yaml"


class Demo(NamedTuple):
    scenario_path: Path
    log_path: Path
    hidden: list[EffectConfig]


def HiddenFriction(seed: int) -> list[EffectConfig]:
    """Coulomb (2–6 N·m) and viscous (1–4 N·m·s/rad) friction on two joints drawn
    from the seed, among the shoulder lift, elbow and wrist 1."""
    rng = np.random.default_rng(seed)
    joints = rng.choice(["shoulder_lift_joint", "elbow_joint", "wrist_1_joint"],
                        size=2, replace=False)
    return [EffectConfig("coulomb_friction", str(joints[0]),
                         {"force": float(rng.uniform(2.0, 6.0))}),
            EffectConfig("viscous_friction", str(joints[1]),
                         {"coefficient": float(rng.uniform(1.0, 4.0))})]


def MakeDemoLog(out: Path, seed: int = 0) -> Demo:
    """Writes `measured/arm6.parquet` (and its sidecar) under `out`."""
    path = Path(FindAsset(SCENARIO))
    scenario = LoadSetup(path)
    hidden = HiddenFriction(seed)
    log = WriteSyntheticLog(Path(out) / "measured" / "arm6.parquet", scenario,
                            hidden, noise=SensorNoise(position=2e-5, effort=0.05),
                            seed=seed)
    return Demo(path, log, hidden)
