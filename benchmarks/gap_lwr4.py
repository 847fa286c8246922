"""The gap workflow on the KUKA LWR4+ beside FloBaRoID's identified model.

Fits `RunGap` on ../shared/data/kuka_lwr4/measurements_1 and _2 (the nominal
URDF, its friction tags ignored by the scenario) and scores it on measurements_3,
never fitted. Per joint it prints the held-out torque error (RMS of measured −
model over RMS of measured) of the nominal URDF, of FloBaRoID's identified model
(`kuka_lwr4_identified.urdf`: its inertial parameters, and its friction tags as
friction·sign(q̇) + damping·q̇) and of the repaired model. All three are scored
on the workflow's own filtered motion and effort of measurements_3, like for like.
Beside them, `JointLeastSquares` (joint_least_squares.py): every link's
`gravity_error` with each joint's viscous and Coulomb friction and offset, all
fitted at once by least squares on measurements 1–2 (and, in-sample, on 1–3):
what these effect families can do together, against which the greedy selection
is judged. And FloBaRoID's model split in two (`FlobaroidSplit`): its gravity
with the nominal URDF's dynamics, and the nominal gravity with its dynamics,
each with its friction: which share of its joint errors each half owns. Last,
each joint body's mass, centre of mass and radii of gyration in the URDF, in
FloBaRoID's model and in ours (`Bodies`): how plausible each mass model is.

    .venv/bin/python benchmarks/gap_lwr4.py [--max-effects 14]
"""

import argparse
import tempfile
import time
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pinocchio as pin
from joint_least_squares import JointLeastSquares, JointRepaired

from drakeloop.assets import FindAsset
from drakeloop.diagrams.scenario import LoadSetup
from drakeloop.effects.inertial import GRAVITY_NAMES, INERTIAL_NAMES, PseudoInertia
from drakeloop.logs import ReadLog
from drakeloop.optimisation.gap.inverse import InverseDynamicsModel
from drakeloop.optimisation.gap.workflow import BuildInverseProblem, GapSettings, RunGap

KUKA = Path(__file__).resolve().parents[1] / ".." / "shared" / "data" / "kuka_lwr4"


def TagFriction(urdf: Path, joints) -> tuple[np.ndarray, np.ndarray]:
    """(friction, damping) per joint from the URDF's <dynamics> tags."""
    found = {j.get("name"): j.find("dynamics") for j in ET.parse(urdf).iter("joint")}
    friction = np.array([float(found[j].get("friction", 0.0)) for j in joints])
    damping = np.array([float(found[j].get("damping", 0.0)) for j in joints])
    return friction, damping


def FlobaroidModel(urdf: Path, folder: Path) -> InverseDynamicsModel:
    """The identified URDF's inverse dynamics, read from a copy in `folder`
    without its <dynamics> tags (pinocchio refuses their negative frictions;
    `TagFriction` reads them)."""
    tree = ET.parse(urdf)
    for joint in tree.iter("joint"):
        for tag in joint.findall("dynamics"):
            joint.remove(tag)
    copy = folder / urdf.name
    tree.write(copy)
    return InverseDynamicsModel(copy)


def FlobaroidSplit(problem, rows, model, friction) -> dict:
    """(R, n) efforts on `rows`: FloBaRoID's gravity (its model at rest) plus the
    nominal URDF's dynamic share (its model less its gravity), and the nominal
    gravity plus FloBaRoID's dynamic share; each plus `friction` (R, n)."""
    motion = problem.Subset(rows)
    rest = type(motion)(motion.q, np.zeros_like(motion.v), np.zeros_like(motion.a))
    their_gravity, theirs = model.Effort(rest), model.Effort(motion)
    our_gravity, ours = problem.model.Effort(rest), problem.model.Effort(motion)
    return {"its gravity, the nominal dynamics":
            their_gravity + ours - our_gravity + friction,
            "the nominal gravity, its dynamics":
            our_gravity + theirs - their_gravity + friction}


def Bodies(parameters: dict) -> str:
    """Per body (name → its ten inertial parameters, `Regressor`'s order): its
    mass (kg), the distance of its centre of mass from its joint frame's origin
    (cm), its principal radii of gyration about the centre of mass (cm; 0: a
    point mass, negative: not a body) and whether it is physical (its
    pseudo-inertia positive semidefinite, to 1e-6 of its largest eigenvalue:
    the conic fit's round-off)."""
    out = []
    for body, theta in parameters.items():
        inertia = pin.Inertia.FromDynamicParameters(theta)
        m, com = inertia.mass, inertia.lever
        moments = np.linalg.eigvalsh(inertia.inertia)  # about the centre of mass
        radii = np.sign(moments) * np.sqrt(np.abs(moments) / m)
        pseudo = np.linalg.eigvalsh(PseudoInertia(theta))
        physical = "physical" if pseudo[0] >= -1e-6 * pseudo[-1] else "NOT physical"
        out.append(f"{body} {m:.2f} kg, {100 * np.linalg.norm(com):.1f} cm, "
                   + "/".join(f"{100 * r:.1f}" for r in radii) + f" cm, {physical}")
    return "; ".join(out)


def Inertias(model, effects=()) -> dict:
    """Per joint body of `model` (an `InverseDynamicsModel`), its ten inertial
    parameters, with the body effects among `effects` (the report's) applied as
    the diagram applies them: `mass_model_error` and `inertial_error` add their
    change, `gravity_error` its mass and first moment, the inertia about the
    centre of mass kept."""
    out = {body: model.JointInertia(body) for body in model.JointBodies()}
    for effect in effects:
        value = {k: x["value"] for k, x in effect["parameters"].items()}
        if effect["name"] == "mass_model_error":
            for body in effect["target"].split(","):
                out[body] = out[body] + np.array(
                    [value[f"{body}.{n}"] for n in INERTIAL_NAMES])
        elif effect["name"] == "inertial_error":
            out[effect["target"]] = out[effect["target"]] + np.array(
                [value[n] for n in INERTIAL_NAMES])
        elif effect["name"] == "gravity_error":
            theta = out[effect["target"]]
            m = theta[0] + value["mass"]
            h = theta[1:4] + np.array([value[n] for n in GRAVITY_NAMES[1:]])
            central = pin.Inertia.FromDynamicParameters(theta).inertia
            out[effect["target"]] = pin.Inertia(m, h / m, central).toDynamicParameters()
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--max-effects", type=int, default=14)
    args = parser.parse_args()
    sidecar = FindAsset("sidecars/kuka_lwr4.yaml")
    logs = [ReadLog(KUKA / f"measurements_{i}.npz", sidecar) for i in (1, 2, 3)]
    scenario = LoadSetup(FindAsset("scenarios/kuka_lwr4.yaml"))
    settings = GapSettings(workers=2, max_effects=args.max_effects)
    problem, rows, _ = BuildInverseProblem(scenario, logs[2], settings, split=False)
    identified = KUKA / "kuka_lwr4_identified.urdf"
    friction, damping = TagFriction(identified, problem.joints)
    v = problem.motion.v
    sign = np.stack([problem.Sign(v[:, j], j) for j in range(v.shape[1])], axis=1)
    with tempfile.TemporaryDirectory() as folder:
        model = FlobaroidModel(identified, Path(folder))
    tags = problem.Smooth(friction * sign)[rows] + damping * v[rows]
    flobaroid = model.Effort(problem.Subset(rows)) + tags
    measured = problem.effort[rows]
    print("FloBaRoID's model split, held-out error % per joint on measurements_3:")
    for name, effort in FlobaroidSplit(problem, rows, model, tags).items():
        errors = np.linalg.norm(measured - effort, axis=0) / np.linalg.norm(measured,
                                                                           axis=0)
        print(f"  {name}: " + ", ".join(f"{100 * e:.1f}" for e in errors))
    fitted = [BuildInverseProblem(scenario, log, settings, split=False)[:2]
              for log in logs[:2]]
    at_once = JointRepaired(problem, rows, JointLeastSquares(fitted))
    # the same fitted on measurements_3 too: what the families reach in-sample
    inside = JointRepaired(problem, rows, JointLeastSquares(fitted + [(problem, rows)]))

    start = time.perf_counter()
    report = RunGap(scenario, logs[:2], settings, heldout_logs=[logs[2]]).report
    wall = time.perf_counter() - start
    print(f"RunGap on the LWR4+ (at most {args.max_effects} effects): {wall:.0f} s "
          f"on 2 workers; stopped: {report['stopped']}")
    for effect in report["effects"]:
        values = "; ".join(f"{k}: {text}" for k, text in effect["described"].items()) \
            if effect.get("described") else ", ".join(
                f"{k} {x['value']:.4g} {x['unit']}" for k, x in effect["parameters"].items())
        print(f"  {effect['name']} on {effect['target']}: {values}")
    print("Per joint body, mass, centre of mass from the joint frame's origin, "
          "principal radii of gyration:")
    for name, inertias in (("URDF", Inertias(problem.model)),
                           ("FloBaRoID", Inertias(model)),
                           ("ours", Inertias(problem.model, report["effects"]))):
        print(f"  {name}: {Bodies(inertias)}")
    (held,) = report["heldout_logs"]
    print("joint | held-out error % nominal | FloBaRoID | ours | ours at or below | "
          "all gravity, friction and offsets at once | the same fitted on 1–3")
    below = 0
    for j, joint in enumerate(problem.joints):
        err = held["per_signal"][f"{joint}/effort"]
        theirs = np.linalg.norm(measured[:, j] - flobaroid[:, j]) / np.linalg.norm(
            measured[:, j])
        together, in_sample = (np.linalg.norm(measured[:, j] - x[:, j]) / np.linalg.norm(
            measured[:, j]) for x in (at_once, inside))
        below += err["after"] <= theirs
        print(f"{joint} | {100 * err['before']:.1f} | {100 * theirs:.1f} | "
              f"{100 * err['after']:.1f} | {'yes' if err['after'] <= theirs else 'no'} | "
              f"{100 * together:.1f} | {100 * in_sample:.1f}")
    scale = problem.spread[problem.compared]
    total = np.linalg.norm((measured - flobaroid) / scale) / np.linalg.norm(
        measured / scale)
    together = np.linalg.norm((measured - at_once) / scale) / np.linalg.norm(
        measured / scale)
    print(f"all joints (each scaled by its spread), measurements_3: nominal "
          f"{held['before']:.3f}, FloBaRoID {total:.3f}, ours {held['after']:.3f}, "
          f"all at once {together:.3f}; "
          f"ours at or below FloBaRoID on {below} of {len(problem.joints)} joints")


if __name__ == "__main__":
    main()
