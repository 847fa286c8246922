"""Logs with hidden effects from a second independent generator: MuJoCo, an engine
that shares no code with drakeloop or Drake, on a robot the tests do not use.

The robot is a three-joint arm (a base turning about the vertical, a shoulder and
an elbow in a vertical plane), its nominal model an MJCF written here; the gap
workflow reads that same MJCF (through `drakeloop.descriptions.AsUrdf`), and
MuJoCo simulates a copy with the hidden effects in MuJoCo's own terms:

    viscous_friction   joint `damping` (N·m·s/rad)
    coulomb_friction   joint `frictionloss` (N·m, MuJoCo's dry-friction constraint)
    rotor_inertia      extra joint `armature` (kg·m²) over the nominal rotors
    effort_scale       every motor's `gear` (applied = gear × command)
    payload_mass       a body (kg) welded at the tool
    (none: outside)    a spring on the base's joint (`stiffness`, N·m/rad, about
                       its offset), which the library has no form for

A PD law with the nominal model's gravity torque (MuJoCo's `mj_rne` on the
nominal model) runs at 1 kHz on the measured state; its command is held over the
next millisecond and logged as each joint's effort, beside the reference, the
position and MuJoCo's own velocity, with noise as asked. Needs the `benchmarks`
extra (mujoco).
"""

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

RATE = 1000.0  # Hz, the drive's control and logging rate
TIME_STEP = 2.5e-4  # s, MuJoCo's (four RK4 steps per control period)
G = 9.81
NOISE = {"none": (0.0, 0.0), "low": (1e-5, 1e-4), "high": (1e-4, 1e-3)}
JOINTS = ("base_yaw", "shoulder", "elbow")
ROTORS = (0.05, 0.03, 0.012)  # kg·m², the nominal model's reflected rotor inertias
GAINS = ((120.0, 6.0), (150.0, 8.0), (50.0, 2.5))  # (kp N·m/rad, kd N·m·s/rad)
OFFSET = (0.0, 0.5, 0.8)  # rad
AMPLITUDE = (0.8, 0.4, 0.6)  # rad
FREQUENCIES = (0.13, 0.37, 0.9, 2.1)  # Hz


@dataclass(frozen=True)
class Hidden:
    """One effect the model lacks, as the library names it (only to name the
    truth): a joint index or "tool", and its parameters."""

    name: str
    joint: int | str = 0
    parameters: dict = field(default_factory=dict)


def _U(rng, lo, hi):
    return float(rng.uniform(lo, hi))


DRAWS = {
    "viscous_friction": lambda r: dict(coefficient=_U(r, 0.3, 1.2)),
    "coulomb_friction": lambda r: dict(force=_U(r, 0.4, 1.2)),
    "rotor_inertia": lambda r: dict(inertia=_U(r, 0.01, 0.03)),
    "effort_scale": lambda r: dict(scale=_U(r, 1.08, 1.2) if r.uniform() < 0.5
                                   else _U(r, 0.8, 0.92)),
    "payload_mass": lambda r: dict(mass=_U(r, 0.3, 1.5)),
}
SHARED = {"effort_scale"}  # on every joint at once (a drive family's constant)
ON_TOOL = {"payload_mass"}


def Mjcf(hidden=()) -> str:
    """The arm as MJCF: nominal with no `hidden`, the true machine with them."""
    joint = {j: dict(damping=0.0, frictionloss=0.0, armature=ROTORS[j], stiffness=0.0)
             for j in range(3)}
    gear, payload = 1.0, 0.0
    for h in hidden:
        if h.name == "viscous_friction":
            joint[h.joint]["damping"] += h.parameters["coefficient"]
        elif h.name == "coulomb_friction":
            joint[h.joint]["frictionloss"] += h.parameters["force"]
        elif h.name == "rotor_inertia":
            joint[h.joint]["armature"] += h.parameters["inertia"]
        elif h.name == "effort_scale":
            gear = h.parameters["scale"]
        elif h.name == "payload_mass":
            payload = h.parameters["mass"]
        elif h.name == "spring":
            joint[h.joint]["stiffness"] += h.parameters["stiffness"]
        else:
            raise ValueError(f"no MuJoCo form for {h.name}")

    def Joint(j, kind_axis):
        a = joint[j]
        return (f'<joint name="{JOINTS[j]}" type="hinge" axis="{kind_axis}" range="-3 3" '
                f'damping="{a["damping"]!r}" frictionloss="{a["frictionloss"]!r}" '
                f'armature="{a["armature"]!r}" stiffness="{a["stiffness"]!r}" '
                f'springref="{OFFSET[j]!r}"/>')

    tool = (f'<body name="payload" pos="0 0 0"><inertial pos="0 0 0" mass="{payload!r}" '
            'diaginertia="1e-6 1e-6 1e-6"/></body>' if payload else "")
    motors = "".join(f'<motor name="{j}_motor" joint="{j}" gear="{gear!r}"/>' for j in JOINTS)
    return f"""<mujoco model="mujoco_arm">
  <compiler angle="radian"/>
  <option timestep="{TIME_STEP!r}" integrator="RK4" gravity="0 0 {-G!r}"/>
  <worldbody>
    <body name="base" pos="0 0 0.3">
      <inertial pos="0 0 0" mass="4.0" diaginertia="0.02 0.02 0.02"/>
      <geom type="cylinder" size="0.08 0.05" contype="0" conaffinity="0"/>
      <body name="turret" pos="0 0 0.08">
        {Joint(0, "0 0 1")}
        <inertial pos="0.01 0 0.04" mass="2.5" diaginertia="0.012 0.014 0.01"/>
        <geom type="box" size="0.06 0.06 0.05" pos="0 0 0.04" contype="0" conaffinity="0"/>
        <body name="upper_arm" pos="0 0.07 0.1">
          {Joint(1, "0 1 0")}
          <inertial pos="0.18 0 0.01" mass="2.2" diaginertia="0.004 0.03 0.031"/>
          <geom type="capsule" fromto="0 0 0 0.35 0 0" size="0.035" contype="0"
                conaffinity="0"/>
          <body name="forearm" pos="0.35 0 0">
            {Joint(2, "0 1 0")}
            <inertial pos="0.13 0 0" mass="1.1" diaginertia="0.0015 0.009 0.0095"/>
            <geom type="capsule" fromto="0 0 0 0.28 0 0" size="0.025" contype="0"
                  conaffinity="0"/>
            <body name="tool" pos="0.28 0 0">{tool}</body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>{motors}</actuator>
</mujoco>
"""


def Simulate(hidden=(), *, duration=20.0, noise="low", seed=0, frequencies=FREQUENCIES,
             amplitude=AMPLITUDE):
    """(table, columns) as `drakeloop.logs.WriteLog` takes them."""
    import mujoco
    true = mujoco.MjModel.from_xml_string(Mjcf(hidden))
    nominal = mujoco.MjModel.from_xml_string(Mjcf())
    data, model_data = mujoco.MjData(true), mujoco.MjData(nominal)
    rng = np.random.default_rng(seed)
    phases = rng.uniform(0, 2 * np.pi, (3, len(frequencies)))
    f = np.asarray(frequencies)
    amp = np.asarray(amplitude)[:, None] / len(f)

    def Reference(t):
        angle = 2 * np.pi * f * t + phases
        return (np.asarray(OFFSET) + (amp * np.sin(angle)).sum(axis=1),
                (amp * 2 * np.pi * f * np.cos(angle)).sum(axis=1))

    data.qpos[:] = Reference(0.0)[0]
    mujoco.mj_forward(true, data)
    kp, kd = np.array(GAINS).T
    sigma_q, sigma_v = NOISE[noise]
    substeps = round(1.0 / (RATE * TIME_STEP))
    steps = int(round(duration * RATE)) + 1
    rows = np.zeros((steps, 1 + 4 * 3))
    for k in range(steps):
        t = k / RATE
        q = data.qpos + rng.normal(0, sigma_q, 3) if sigma_q else data.qpos.copy()
        v = data.qvel + rng.normal(0, sigma_v, 3) if sigma_v else data.qvel.copy()
        r, dr = Reference(t)
        model_data.qpos[:], model_data.qvel[:] = q, 0.0
        mujoco.mj_forward(nominal, model_data)  # qfrc_bias at rest: gravity
        u = kp * (r - q) + kd * (dr - v) + model_data.qfrc_bias
        rows[k] = [t, *r, *q, *v, *u]
        data.ctrl[:] = u
        for _ in range(substeps):
            mujoco.mj_step(true, data)
        if not np.all(np.isfinite(data.qpos)):
            raise RuntimeError(f"MuJoCo diverged at t = {t:.3f} s with {hidden}")
    out, columns = {"t": rows[:, 0]}, {}
    for j, name in enumerate(JOINTS):
        for i, (key, signal, unit, role) in enumerate((
                ("r", "position_reference", "rad", "reference"),
                ("q", "position", "rad", "measurement"),
                ("v", "velocity", "rad/s", "measurement"),
                ("effort", "effort", "N·m", "input"))):
            out[f"{key}{j}"] = rows[:, 1 + 3 * i + j]
            columns[f"{key}{j}"] = dict(signal=f"{name}/{signal}", unit=unit, role=role)
    return pd.DataFrame(out), columns


def WriteArm(folder, hidden=(), duration=20.0, **kwargs):
    """Writes the nominal MJCF, a joint scenario for it and a log of the true
    machine with `hidden`; returns (scenario path, log path)."""
    from drakeloop.logs import ColumnSpec, WriteLog
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    robot = folder / "mujoco_arm.xml"
    robot.write_text(Mjcf())
    amplitude = kwargs.get("amplitude", AMPLITUDE)
    frequencies = kwargs.get("frequencies", FREQUENCIES)
    scenario = folder / "mujoco_arm.yaml"
    scenario.write_text(
        "setup: !JointStation\n"
        f"  robot: {robot}\n"
        f"  gravity: [0.0, 0.0, {-G}]\n"
        "  controller:\n"
        f"    position_gain: {[g[0] for g in GAINS]}\n"
        f"    velocity_gain: {[1.0] * 3}\n"
        f"    effort_gain: {[g[1] for g in GAINS]}\n"
        f"    output_limit: {[1000.0] * 3}\n"
        "  reference:\n"
        f"    offset: {list(OFFSET)}\n"
        f"    amplitude: {[float(a) for a in amplitude]}\n"
        f"    frequencies: {[float(x) for x in frequencies]}\n"
        f"  duration: {duration}\n")
    table, columns = Simulate(hidden, duration=duration, **kwargs)
    log = WriteLog(table, folder / "log.parquet",
                   {k: ColumnSpec(**v) for k, v in columns.items()})
    return scenario, log


def TruthTarget(h: Hidden) -> str:
    if h.name in ON_TOOL:
        return "tool"
    if h.name in SHARED:
        return ",".join(JOINTS)
    return JOINTS[h.joint]


def main():
    """One log (clean, or with `--friction`: 0.8 N·m·s/rad on the shoulder) and
    what the gap workflow says of it."""
    import sys
    import tempfile

    from drakeloop.diagrams.scenario import LoadSetup
    from drakeloop.logs import ReadLog
    from drakeloop.optimisation.gap.workflow import FormatSummary, RunGap
    hidden = ([Hidden("viscous_friction", 1, dict(coefficient=0.8))]
              if "--friction" in sys.argv else [])
    with tempfile.TemporaryDirectory() as folder:
        scenario, log = WriteArm(folder, hidden)
        print(f"hidden: {hidden or 'nothing'}")
        print(FormatSummary(RunGap(LoadSetup(scenario), ReadLog(log)).report))


if __name__ == "__main__":
    main()
