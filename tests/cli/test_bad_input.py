"""Bad input, verb by verb, through `main()` as a user runs it: each case exits 2
with a message that names the file, field, column or option at fault, prints no
traceback, leaves every input byte-identical and writes no output.

Each case is (verb arguments, text the message must hold). Arguments may name
the files the `inputs` fixture writes: {stand} (a joint scenario), {log} (a
valid 1 kHz log of the test stand with its sidecar), {model} (a valid actuator
net), {out} (a fresh output path), {file} (a plain file), {full} (a non-empty
folder), {tmp} (the folder of them all) and the bad files below.
"""

import hashlib
import json
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from drakeloop.cli import main
from drakeloop.systems.actuators.actuator_net_model import ActuatorNetModel

OVERLAYS = {
    "overlay_syntax": "effects: [ {name: coulomb_friction\n",
    "overlay_not_list": "effects: coulomb_friction\n",
    "overlay_type": "effects:\n  - {name: coulomb_friction, target: stand_joint, "
                    "parameters: {force: lots}}\n",
    "overlay_misspelt": "effects:\n  - {name: coulomb_friction, target: stand_joint, "
                        "parameters: {forse: 1.0}}\n",
    "overlay_negative": "effects:\n  - {name: coulomb_friction, target: stand_joint, "
                        "parameters: {force: -2.0}}\n",
    "overlay_unknown_effect": "effects:\n  - {name: coulomb_frictoin, target: "
                              "stand_joint, parameters: {force: 1.0}}\n",
    "overlay_unknown_joint": "effects:\n  - {name: coulomb_friction, target: elbow, "
                             "parameters: {force: 1.0}}\n",
    "overlay_missing_parameter": "effects:\n  - {name: viscous_friction, target: "
                                 "stand_joint, parameters: {}}\n",
    "overlay_nan": "effects:\n  - {name: coulomb_friction, target: stand_joint, "
                   "parameters: {force: .nan}}\n",
    "overlay_extra_key": "effects:\n  - {name: coulomb_friction, target: stand_joint, "
                         "parameters: {force: 1.0}, when: always}\n",
}
SCENARIOS = {
    "scenario_syntax": "setup: !JointStation\n  robot: [test_stand\n",
    "scenario_kind": "kind: walker\nrobot: test_stand/test_stand.urdf\n",
    "scenario_tag": "setup: !WalkerStation\n  legs: 4\n",
    "scenario_negative_gain": "setup: !JointStation\n  robot: test_stand/test_stand.urdf\n"
                              "  controller: {position_gain: [-40.0], velocity_gain: "
                              "[8.0], effort_gain: [1.0], output_limit: [40.0]}\n",
    "scenario_robot_missing": "setup: !JointStation\n  robot: nope.urdf\n",
    "scenario_robot_not_urdf": "setup: !JointStation\n  robot: not_a_urdf.urdf\n",
    "scenario_field_type": "setup: !JointStation\n  robot: test_stand/test_stand.urdf\n"
                           "  duration: long\n",
    "scenario_unknown_field": "setup: !JointStation\n  robot: test_stand/test_stand.urdf"
                              "\n  durration: 3.0\n",
    "scenario_period": "setup: !JointStation\n  robot: test_stand/test_stand.urdf\n"
                       "  time_step: 0.001\n  controller_period: 0.0015\n",
    "scenario_gravity": "setup: !JointStation\n  robot: test_stand/test_stand.urdf\n"
                        "  gravity: [0, -9.81]\n",
    "scenario_net_without_model": "setup: !JointStation\n  robot: test_stand/"
                                  "test_stand.urdf\n  actuator: {kind: net}\n",
    "scenario_actuator_kind": "setup: !JointStation\n  robot: test_stand/test_stand.urdf"
                              "\n  actuator: {kind: hydraulic}\n",
    "scenario_empty": "",
    "scenario_list": "- 1\n- 2\n",
}
PARAMS = {
    "params_negative": "impedance:\n  stiffness: [1, 2, -3, 4, 5, 6]\n",
    "params_syntax": "impedance: {stiffness: [1, 2\n",
    "params_short": "impedance:\n  damping: [1, 2]\n",
}


def _Model(folder):
    rng = np.random.default_rng(0)
    ActuatorNetModel(
        sample_period=0.0025, history=[0.0, 0.005],
        weights=[rng.normal(size=(3, 4)), np.zeros(3), rng.normal(size=(1, 3)),
                 np.zeros(1)],
        input_mean=np.zeros(4), input_std=np.ones(4), output_mean=0.0,
        output_std=1.0, effort_limit=10.0, train_rms=0.1, validation_rms=0.1
    ).Save(folder)


def _Primitives(tmp):
    """dmp_good/, dmp_nan/ (a NaN weight) and dmp_text/ (not JSON)."""
    from drakeloop.systems.primitives.discrete_dmp import Imitate
    t = np.arange(0.0, 1.0, 0.01)
    data = Imitate(t, t ** 2 * (3 - 2 * t), 5).ToJson() | dict(
        signals=["stand_joint/position"], units=["rad"])
    for name in ("dmp_good", "dmp_nan", "dmp_text"):
        (tmp / name).mkdir()
    (tmp / "dmp_good" / "dmp.json").write_text(json.dumps(data))
    data["weights"][0][2] = float("nan")
    (tmp / "dmp_nan" / "dmp.json").write_text(json.dumps(data))
    (tmp / "dmp_text" / "dmp.json").write_text("weights: 1, 2\n")


def _BadModel(tmp, name, change):
    folder = tmp / name
    _Model(folder)
    meta = json.loads((folder / "metadata.json").read_text())
    if change == "truncated":
        data = (folder / "weights.npz").read_bytes()
        (folder / "weights.npz").write_bytes(data[:len(data) // 2])
        return
    if change == "nan_weights":
        with np.load(folder / "weights.npz") as archive:
            arrays = dict(archive)
        arrays["layer0_W"][0, 0] = np.nan
        np.savez(folder / "weights.npz", **arrays)
        return
    if change == "not_json":
        (folder / "metadata.json").write_text("{format: ")
        return
    meta.update(change)
    (folder / "metadata.json").write_text(json.dumps(meta))


@pytest.fixture(scope="module")
def inputs(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("inputs")
    files = {"tmp": tmp}
    (tmp / "stand.yaml").write_text(
        "setup: !JointStation\n  robot: test_stand/test_stand.urdf\n"
        "  controller: {position_gain: [40.0], velocity_gain: [8.0], "
        "effort_gain: [1.0], output_limit: [40.0]}\n"
        "  reference: {offset: [0.3], amplitude: [0.6]}\n  duration: 1.0\n")
    files["stand"] = tmp / "stand.yaml"
    t = np.arange(0.0, 3.0, 0.001)
    q = 0.3 + 0.6 * np.sin(2 * np.pi * 0.5 * t)
    pd.DataFrame(dict(t=t, q=q, v=np.gradient(q, t), tau=np.cos(t))).to_csv(
        tmp / "run.csv", index=False)
    sidecar = dict(columns=dict(
        q=dict(signal="stand_joint/position", unit="rad", role="measurement"),
        v=dict(signal="stand_joint/velocity", unit="rad/s", role="measurement"),
        tau=dict(signal="stand_joint/effort", unit="N·m", role="input")))
    (tmp / "run.yaml").write_text(yaml.safe_dump(sidecar))
    files["log"] = tmp / "run.csv"
    bad_sidecar = dict(columns=dict(qq=sidecar["columns"]["q"]))
    (tmp / "bad_sidecar.yaml").write_text(yaml.safe_dump(bad_sidecar))
    pd.DataFrame(dict(time=t, q=q)).to_csv(tmp / "no_time.csv", index=False)
    (tmp / "no_time.yaml").write_text(yaml.safe_dump(dict(columns=dict(
        q=sidecar["columns"]["q"]))))
    words = pd.DataFrame(dict(t=t[:5], q=["1", "2", "lots", "4", "5"]))
    words.to_csv(tmp / "words.csv", index=False)
    (tmp / "words.yaml").write_text(yaml.safe_dump(dict(columns=dict(
        q=sidecar["columns"]["q"]))))
    (tmp / "empty.csv").write_text("")
    (tmp / "empty.yaml").write_text(yaml.safe_dump(sidecar))
    (tmp / "cut.mat").write_bytes(b"MATLAB 5.0 MAT-file" + b"\0" * 40)
    (tmp / "cut.yaml").write_text(yaml.safe_dump(sidecar))
    (tmp / "run.txt").write_text("t,q\n0,1\n")
    (tmp / "run_txt.yaml").write_text(yaml.safe_dump(sidecar))
    (tmp / "not_a_urdf.urdf").write_text("this is not XML <")
    for name, text in {**OVERLAYS, **SCENARIOS, **PARAMS}.items():
        (tmp / f"{name}.yaml").write_text(text)
        files[name] = tmp / f"{name}.yaml"
    _Model(tmp / "model")
    files["model"] = tmp / "model"
    for name, change in (("model_inf_period", {"sample_period": math.inf}),
                         ("model_zero_std", {"input_std": [1.0, 0.0, 1.0, 1.0]}),
                         ("model_history_text", {"history": ["0", "lots"]}),
                         ("model_history_fraction", {"history": [0.0, 0.003]}),
                         ("model_not_json", "not_json"),
                         ("model_truncated", "truncated"),
                         ("model_nan_weights", "nan_weights"),
                         ("model_list", None)):
        if change is None:
            (tmp / name).mkdir()
            (tmp / name / "metadata.json").write_text("[1, 2]")
            (tmp / name / "weights.npz").write_bytes(b"")
        else:
            _BadModel(tmp, name, change)
        files[name] = tmp / name
    (tmp / "plain.txt").write_text("a file, not a folder\n")
    files["file"] = tmp / "plain.txt"
    (tmp / "full").mkdir()
    (tmp / "full" / "earlier.txt").write_text("an earlier result\n")
    files["full"] = tmp / "full"
    (tmp / "existing.parquet").write_text("an earlier log\n")
    files["existing"] = tmp / "existing.parquet"
    (tmp / "existing.csv").write_text("steps,wall_s,mean_reward\n")
    files["existing_csv"] = tmp / "existing.csv"
    (tmp / "torn").mkdir()
    (tmp / "torn" / "trials.jsonl").write_text('{"a": 1}\n{"torn\n{"b": 2}\n')
    (tmp / "other").mkdir()
    (tmp / "other" / "trials.jsonl").write_text("")
    (tmp / "other" / "run.json").write_text(json.dumps(dict(controller="qp")))
    (tmp / "no_policy").mkdir()
    _Primitives(tmp)
    _MbrlInputs(tmp, files)
    _EvalFolders(tmp, files)
    (tmp / "untrained").mkdir()
    (tmp / "untrained" / "policy.json").write_text(json.dumps(dict(residual=False)))
    return files


def _MbrlInputs(tmp, files):
    """A model whose weights.npz is torch's zip with a pickle payload (it would create
    `pwned` beside it), one of an unknown kind, and a run made with seed 5."""
    import torch

    from drakeloop.learning.mbrl.dynamics import MlpDynamics
    MlpDynamics(16, 8, (4,)).Save(tmp / "mbrl_pickle")
    torch.save([_Payload(tmp / "pwned")], tmp / "mbrl_pickle" / "weights.npz")
    MlpDynamics(16, 8, (4,)).Save(tmp / "mbrl_kind")
    record = json.loads((tmp / "mbrl_kind" / "model.json").read_text())
    (tmp / "mbrl_kind" / "model.json").write_text(json.dumps(dict(record, kind="gp")))
    (tmp / "mbrl_other").mkdir()
    (tmp / "mbrl_other" / "run.json").write_text(json.dumps(dict(seed=5)))
    for name in ("mbrl_pickle", "mbrl_kind", "mbrl_other"):
        files[name] = tmp / name


def _EvalFolders(tmp, files):
    """Tables of `insertion eval`: eval_a, eval_other (another friction drawn in
    episode 1), eval_nan (a NaN peak force) and eval_no_peak (no peak_force)."""
    rows = dict(episode=[0, 1], success=[True, True], time=[5.0, 6.0],
                peak_force=[45.0, 50.0], **{"fixture.friction": [0.2, 0.3]})
    changes = {"eval_a": {}, "eval_other": {"fixture.friction": [0.2, 0.4]},
               "eval_nan": {"peak_force": [45.0, float("nan")]}}
    for name, change in changes.items():
        (tmp / name).mkdir()
        pd.DataFrame(rows | change).to_csv(tmp / name / "episodes.csv", index=False)
        files[name] = tmp / name
    (tmp / "eval_no_peak").mkdir()
    pd.DataFrame({k: v for k, v in rows.items() if k != "peak_force"}).to_csv(
        tmp / "eval_no_peak" / "episodes.csv", index=False)
    files["eval_no_peak"] = tmp / "eval_no_peak"


class _Payload:
    def __init__(self, path):
        self.path = str(path)

    def __reduce__(self):
        return (Path.touch, (Path(self.path),))


CASES = [
    # simulate: names, overrides, scenario files, overlays, outputs
    (["simulate", "nowhere"], "unknown scenario 'nowhere'"),
    (["simulate", "{stand}", "--duration", "-1"], "duration must be > 0, got -1"),
    (["simulate", "{stand}", "--duration", "nan"], "duration must be > 0, got nan"),
    (["simulate", "{stand}", "--duration", "0"], "duration must be > 0"),
    (["simulate", "{stand}", "--duration", "1e300"], "duration must be <= 100000 s"),
    (["simulate", "{stand}", "--duration", "0.0001"], "shorter than one controller_period"),
    (["simulate", "{stand}", "--set", "duration=abc"], "override duration"),
    (["simulate", "{stand}", "--set", "controller.gainz=1"], "gainz"),
    (["simulate", "{stand}", "--set", "noequals"], "'noequals' is not KEY=VALUE"),
    (["simulate", "{stand}", "--set", "controller.velocity_gain=[-8]"],
     "controller.velocity_gain[0] must be >= 0"),
    (["simulate", "{stand}", "--scenario-text", "{duration: [1"], "--scenario-text"),
    (["simulate", "{stand}", "--scenario-text", "{unknown_field: 1}"], "unknown_field"),
    (["simulate", "{tmp}/missing.yaml"], "scenario file not found"),
    (["simulate", "{scenario_syntax}"], "scenario_syntax.yaml"),
    (["simulate", "{scenario_kind}"], "kind 'walker'"),
    (["simulate", "{scenario_tag}"], "WalkerStation"),
    (["simulate", "{scenario_negative_gain}"], "controller.position_gain[0] must be >= 0"),
    (["simulate", "{scenario_robot_missing}"], "'nope.urdf' is neither a file nor"),
    (["simulate", "{scenario_robot_not_urdf}"], "cannot be read as a URDF"),
    (["simulate", "{scenario_field_type}"], "duration"),
    (["simulate", "{scenario_unknown_field}"], "durration"),
    (["simulate", "{scenario_period}"], "controller_period must be a whole multiple"),
    (["simulate", "{scenario_gravity}"], "gravity must have 3 entries"),
    (["simulate", "{scenario_net_without_model}"], "actuator.model"),
    (["simulate", "{scenario_actuator_kind}"], "actuator.kind must be one of"),
    (["simulate", "{scenario_empty}"], "scenario_empty.yaml"),
    (["simulate", "{scenario_list}"], "a scenario is a mapping"),
    (["simulate", "{stand}", "--effects", "{tmp}/none.yaml"], "effects overlay not found"),
    (["simulate", "{stand}", "--effects", "{overlay_syntax}"], "not YAML"),
    (["simulate", "{stand}", "--effects", "{overlay_not_list}"], "needs a list 'effects'"),
    (["simulate", "{stand}", "--effects", "{overlay_type}"],
     "effects[0].parameters.force must be a number, got 'lots'"),
    (["simulate", "{stand}", "--effects", "{overlay_misspelt}"], "did you mean 'force'"),
    (["simulate", "{stand}", "--effects", "{overlay_negative}"],
     "parameters.force of coulomb_friction must be >= 0, got -2"),
    (["simulate", "{stand}", "--effects", "{overlay_unknown_effect}"],
     "unknown effect 'coulomb_frictoin' (did you mean 'coulomb_friction'?)"),
    (["simulate", "{stand}", "--effects", "{overlay_unknown_joint}"],
     "effects[0].target: no joint 'elbow'"),
    (["simulate", "{stand}", "--effects", "{overlay_missing_parameter}"],
     "viscous_friction needs 'coefficient'"),
    (["simulate", "{stand}", "--effects", "{overlay_nan}"], "must be a finite number"),
    (["simulate", "{stand}", "--effects", "{overlay_extra_key}"], "unknown key(s) ['when']"),
    (["simulate", "neato", "--effects", "{overlay_negative}"],
     "a DiffDriveBase takes no effects overlay"),
    (["simulate", "neato"], "scenario of kind DiffDriveBase"),
    (["simulate", "{stand}", "--out", "{file}"], "is a file; give a folder"),
    (["simulate", "{stand}", "--out", "{full}"], "is not empty; not overwriting it"),
    (["simulate", "{stand}", "--out", "{file}/under"], "is a file, not a folder"),
    # gap: logs, sidecars, settings, outputs
    (["gap", "--scenario", "{stand}", "--log", "{tmp}/none.csv"], "log not found"),
    (["gap", "--scenario", "{stand}", "--log", "{log}", "--sidecar", "{tmp}/x.yaml"],
     "sidecar not found"),
    (["gap", "--scenario", "{stand}", "--log", "{log}", "--sidecar",
      "{tmp}/bad_sidecar.yaml"], "column 'qq'"),
    (["gap", "--scenario", "{stand}", "--log", "{tmp}/no_time.csv"], "'t'"),
    (["gap", "--scenario", "{stand}", "--log", "{tmp}/words.csv"], "words.csv"),
    (["gap", "--scenario", "{stand}", "--log", "{tmp}/empty.csv"], "empty.csv"),
    (["gap", "--scenario", "{stand}", "--log", "{tmp}/cut.mat"], "cut.mat"),
    (["gap", "--scenario", "{stand}", "--log", "{tmp}/run.txt", "--sidecar",
      "{tmp}/run_txt.yaml"], "unknown log suffix"),
    (["gap", "--scenario", "{stand}", "--log", "{log}", "--filter-cutoff", "5000"],
     "Nyquist"),
    (["gap", "--scenario", "{stand}", "--log", "{log}", "--filter-cutoff", "-1"],
     "argument --filter-cutoff: must be a finite number > 0"),
    (["gap", "--scenario", "{stand}", "--log", "{log}", "--effects", "frictoin"],
     "unknown effect(s) ['frictoin']"),
    (["gap", "--scenario", "{stand}", "--log", "{log}", "--workers", "0"],
     "argument --workers: must be >= 1"),
    (["gap", "--scenario", "{stand}", "--log", "{log}", "--mode", "forward"],
     "argument --mode: invalid choice"),
    (["gap", "--scenario", "crawler_ideal", "--log", "{log}"],
     "scenario of kind CrawlerStation"),
    (["gap", "--scenario", "{stand}", "--log", "{log}", "--out", "{full}"],
     "is not empty"),
    (["gap", "--scenario", "{stand}", "--log", "{log}", "--set", "duration=-2"],
     "duration must be > 0"),
    # gap design
    (["gap", "design", "--scenario", "{stand}", "--report", "{tmp}/none.json"],
     "none.json: no such file"),
    (["gap", "design", "--scenario", "{stand}", "--report", "{tmp}/run.txt"],
     "not JSON"),
    (["gap", "design", "--scenario", "crawler_ideal", "--report", "{tmp}/run.txt"],
     "scenario of kind CrawlerStation"),
    (["gap", "design", "--scenario", "{stand}", "--report", "{tmp}/run.txt",
      "--duration", "0"], "argument --duration"),
    # gap twist
    (["gap", "twist", "--fit", "{tmp}/none.mat", "--held-out", "{tmp}/cut.mat"],
     "none.mat: no such recording"),
    (["gap", "twist", "--fit", "{tmp}/cut.mat", "--held-out", "{tmp}/cut.mat"],
     "cut.mat: not a readable .mat file"),
    (["gap", "twist", "--fit", "{tmp}/cut.mat", "--held-out", "{tmp}/cut.mat",
      "--out", "{full}"], "is not empty; not overwriting it"),
    (["gap", "twist", "--fit", "{tmp}/cut.mat"], "--held-out"),
    # actuator-net
    (["actuator-net", "collect", "--rate", "0"], "argument --rate: must be a finite"),
    (["actuator-net", "collect", "--duration", "-5"], "argument --duration"),
    (["actuator-net", "collect", "--out", "{existing}"], "not overwriting it"),
    (["actuator-net", "collect", "--sea", "spring_stiffness=lots"],
     "--sea 'spring_stiffness=lots' is not PARAM=NUMBER"),
    (["actuator-net", "collect", "--sea", "spring_stifness=100", "--out",
      "{tmp}/new.parquet"], "spring_stifness"),
    (["actuator-net", "collect", "--out", "{tmp}/new.txt"],
     "give a file name ending in one of ['.parquet', '.csv']"),
    (["actuator-net", "collect", "--scenario", "{stand}", "--sea", "x=1"],
     "--sea sets the stand's SEA"),
    (["actuator-net", "collect", "--scenario", "nowhere"], "unknown scenario 'nowhere'"),
    (["actuator-net", "collect", "--scenario", "neato"], "scenario of kind DiffDriveBase"),
    (["actuator-net", "train", "--log", "{tmp}/none.parquet"], "log not found"),
    (["actuator-net", "train"], "give --log (repeatable) or --anymal"),
    (["actuator-net", "train", "--log", "{log}", "--history", "0,abc"], "--history"),
    (["actuator-net", "train", "--log", "{log}", "--epochs", "0"],
     "argument --epochs: must be >= 1"),
    (["actuator-net", "eval", "--model", "{tmp}/no_model", "--log", "{log}"],
     "metadata.json not found"),
    (["actuator-net", "eval", "--model", "{model_inf_period}", "--log", "{log}"],
     "sample_period must be a finite number > 0, got inf"),
    (["actuator-net", "eval", "--model", "{model_zero_std}", "--log", "{log}"],
     "input_std must be > 0"),
    (["actuator-net", "eval", "--model", "{model_history_text}", "--log", "{log}"],
     "history must be a list of delays"),
    (["actuator-net", "eval", "--model", "{model_history_fraction}", "--log", "{log}"],
     "not a whole number"),
    (["actuator-net", "eval", "--model", "{model_not_json}", "--log", "{log}"],
     "not JSON"),
    (["actuator-net", "eval", "--model", "{model_truncated}", "--log", "{log}"],
     "weights.npz: not a readable .npz"),
    (["actuator-net", "eval", "--model", "{model_nan_weights}", "--log", "{log}"],
     "layer0_W has values that are not finite"),
    (["actuator-net", "eval", "--model", "{model_list}", "--log", "{log}"],
     "a JSON object of fields"),
    (["actuator-net", "fidelity", "--model", "{model}", "--scenario", "neato"],
     "scenario of kind DiffDriveBase"),
    (["actuator-net", "fidelity", "--model", "{model}", "--duration", "-1"],
     "argument --duration: must be a finite number > 0"),
    (["actuator-net", "fidelity", "--model", "{model}", "--set", "duration=-1"],
     "duration must be > 0"),
    # tune
    (["tune", "contact-1d", "--beta", "nan"], "beta must be a finite number > 0"),
    (["tune", "contact-1d", "--randomise", "contact_1d"],
     "contact_1d.yaml: the scenario has no randomise entries"),
    (["tune", "contact-1d", "--randomise", "insertion"],
     "insertion.yaml: randomise.hole.offset_x: ContactStation has no field 'hole'"),
    (["tune", "contact-1d", "--randomise", "contact_1d_randomised"],
     "--randomise needs --repeats >= 2"),
    (["tune", "contact-1d", "--budget", "0"], "argument --budget: must be >= 1"),
    (["tune", "contact-1d", "--recheck", "0"], "argument --recheck: must be >= 1"),
    (["tune", "contact-1d", "--duration", "-1"], "argument --duration"),
    (["tune", "contact-1d", "--initial", "20", "--budget", "5"],
     "budget 5 is smaller than the initial design"),
    (["tune", "contact-1d", "--acquisition", "ei"], "argument --acquisition"),
    (["tune", "contact-1d", "--out", "{full}"], "pass --resume to continue its run"),
    (["tune", "contact-1d", "--resume", "--out", "{tmp}/torn"],
     "trials.jsonl:2: not a JSON record"),
    (["tune", "contact-1d", "--resume", "--out", "{tmp}/other"],
     "--resume with other settings"),
    # crawler
    (["crawler", "eval", "--policy", "ivk", "--grid", "0"], "argument --grid: must be >= 1"),
    (["crawler", "eval", "--policy", "ivk", "--env", "moon"], "argument --env"),
    (["crawler", "eval", "--policy", "{tmp}/no_policy"], "policy.json does not exist"),
    (["crawler", "eval", "--policy", "ivk", "--checkpoint", "100"],
     "a checkpoint of 'ivk'"),
    (["crawler", "eval", "--policy", "ivk", "--against", "{tmp}/no_policy"],
     "evaluation.json"),
    (["crawler", "reward", "--policy", "{tmp}/untrained", "--out", "{existing_csv}"],
     "not overwriting it"),
    (["crawler", "reward", "--policy", "{tmp}/untrained"], "no training.csv in it"),
    (["crawler", "export", "--policy", "{tmp}/no_policy"], "policy.json does not exist"),
    (["crawler", "export", "--policy", "{tmp}/untrained"],
     "policy.pt does not exist; SB3's zips are never read"),
    (["crawler", "log", "--out", "{existing}"], "not overwriting it"),
    (["crawler", "log", "--duration", "0"], "argument --duration"),
    (["crawler", "train", "--steps", "0"], "argument --steps: must be >= 1"),
    (["crawler", "train", "--steps", "10", "--workers", "0"], "argument --workers"),
    # dmp: demonstrations, primitive files, goals and spans
    (["dmp", "fit", "--log", "{tmp}/missing.csv"], "log not found"),
    (["dmp", "fit", "--log", "{log}", "--signals", "stand_joint/positon"],
     "did you mean 'stand_joint/position'?"),
    (["dmp", "fit", "--log", "{log}", "--weights", "1"], "--weights must be at least 2"),
    (["dmp", "fit", "--log", "{log}", "--weights", "0"], "argument --weights"),
    (["dmp", "fit", "--log", "{log}", "--method", "gpr"], "argument --method"),
    (["dmp", "fit", "--log", "{log}", "--out", "{full}"], "is not empty"),
    (["dmp", "fit", "--log", "{tmp}/words.csv"], "row 2: 'lots' is not a number"),
    (["dmp", "rollout", "--dmp", "{tmp}/no_policy"], "dmp.json does not exist"),
    (["dmp", "rollout", "--dmp", "{tmp}/dmp_nan"], "dmp.json: weights must be finite"),
    (["dmp", "rollout", "--dmp", "{tmp}/dmp_text"], "dmp.json: not JSON"),
    (["dmp", "rollout", "--dmp", "{tmp}/dmp_good", "--goal", "1,2"],
     "--goal needs 1 comma-separated numbers"),
    (["dmp", "rollout", "--dmp", "{tmp}/dmp_good", "--goal", "nan"],
     "--goal 'nan' must be finite"),
    (["dmp", "rollout", "--dmp", "{tmp}/dmp_good", "--goal", "far"],
     "--goal 'far' is not a number"),
    (["dmp", "rollout", "--dmp", "{tmp}/dmp_good", "--tau", "0"], "argument --tau"),
    (["dmp", "rollout", "--dmp", "{tmp}/dmp_good", "--span", "1e9"], "10 million"),
    (["dmp", "rollout", "--dmp", "{tmp}/dmp_good", "--out", "{file}"], "is a file"),
    (["dmp", "improve", "--task", "strike", "--method", "annealing"], "argument --method"),
    (["dmp", "improve", "--task", "putt"], "argument --task"),
    (["dmp", "improve", "--task", "strike", "--batch", "1"], "--batch must be >= 2"),
    (["dmp", "improve", "--task", "strike", "--scenario", "arm6_joints"],
     "this verb takes StrikeStation"),
    (["dmp", "improve", "--task", "strike", "--set", "exploration=-1"],
     "exploration must be > 0"),
    (["dmp", "improve", "--task", "strike", "--set", "improved_joints=[0, 7]"],
     "improved_joints[1] must be a distinct joint index 0..5, got 7"),
    (["dmp", "improve", "--task", "strike", "--set", "tee=[0, 0, 0.01]"],
     "tee[2] (0.01 m) must be above the ball's radius"),
    (["dmp", "improve", "--task", "strike", "--out", "{full}"], "--resume"),
    # demo, experiment and compare
    (["demo", "gap", "--workers", "0"], "argument --workers: must be >= 1"),
    (["demo", "gap", "--out", "{full}"], "is not empty"),
    (["demo", "gap", "--out", "{file}"], "is a file; give a folder"),
    (["experiment", "contact-1d", "--params", "{tmp}/none.yaml"], "does not exist"),
    (["experiment", "contact-1d", "--params", "{params_negative}"],
     "impedance.stiffness[2] must be >= 0, got -3"),
    (["experiment", "contact-1d", "--params", "{params_syntax}"], "params_syntax.yaml"),
    (["experiment", "contact-1d", "--params", "{params_short}"],
     "impedance.damping must have 6 entries"),
    (["experiment", "contact-1d", "--controller", "lqr"], "argument --controller"),
    (["experiment", "contact-1d", "--duration", "-3"], "duration must be > 0"),
    (["experiment", "contact-1d", "--set", "impedance.use_braking=maybe"],
     "override impedance.use_braking"),
    (["experiment", "contact-1d", "--out", "{full}"], "is not empty"),
    (["compare", "contact-1d", "--duration", "inf"], "duration must be"),
    (["compare", "contact-1d", "--controllers", "impedance,lqr"], "lqr"),
    # mbrl: options, scenarios, outputs, resumes, models (a pickle never runs)
    (["mbrl", "train", "--env", "drakeloop/Walker-v0"], "argument --env"),
    (["mbrl", "train", "--hidden", "0"], "argument --hidden"),
    (["mbrl", "train", "--planner", "mppi"], "argument --planner"),
    (["mbrl", "train", "--sequences", "0"], "argument --sequences"),
    (["mbrl", "train", "--scenario", "{stand}"], "scenario of kind JointStation"),
    (["mbrl", "train", "--set", "friction=-1"], "friction must be >= 0"),
    (["mbrl", "train", "--set", "time_step=1"], "time_step (1.0 s) must be <="),
    (["mbrl", "train", "--set", "supply_pressure=nan"], "supply_pressure"),
    (["mbrl", "train", "--out", "{full}"], "is not empty"),
    (["mbrl", "train", "--resume", "--out", "{full}"], "no run.json, nothing to resume"),
    (["mbrl", "train", "--resume", "--out", "{mbrl_other}"],
     "the run was made with other settings"),
    (["mbrl", "eval", "--model", "{full}"], "neither a model folder"),
    (["mbrl", "eval", "--model", "{mbrl_pickle}"], "holds more than tensors; not loaded"),
    (["mbrl", "eval", "--model", "{mbrl_kind}"], "kind 'gp'"),
    (["mbrl", "eval", "--model", "{mbrl_pickle}", "--episodes", "0"],
     "argument --episodes"),
    # insertion: options, scenarios, randomisation, outputs
    (["insertion", "eval", "--episodes", "0"], "argument --episodes"),
    (["insertion", "eval", "--policy", "ppo"], "ppo/policy.json does not exist"),
    (["insertion", "eval", "--stiffness-scale", "-1"], "argument --stiffness-scale"),
    (["insertion", "eval", "--friction", "nan"], "--friction must be a finite"),
    (["insertion", "eval", "--scenario", "{stand}"], "scenario of kind JointStation"),
    (["insertion", "eval", "--set", "hole.clearance=0"], "hole.clearance must be > 0"),
    (["insertion", "eval", "--set", "search.drop=0.05"], "search.drop must be less"),
    (["insertion", "eval", "--set", "hole.offset_z=1"], "hole.offset_z"),
    (["insertion", "eval", "--scenario", "insertion_gear", "--set", "gear.pin_radius=0.002"],
     "gear.pin_radius: two pins"),
    (["insertion", "eval", "--set", "part=sun_gear"], "robot: 'arm6_peg' does not hold"),
    (["insertion", "eval", "--stiffness-scale", "1e300"],
     "fixture.hydroelastic_modulus must be a finite number"),
    (["insertion", "eval", "--out", "{full}"], "is not empty"),
    (["insertion", "eval", "--out", "{eval_a}", "--resume"],
     "run.json does not exist; nothing to resume"),
    (["insertion", "eval", "--out", "{eval_a}", "--resume", "--force"],
     "--force and --resume: give one"),
    (["insertion", "eval", "--policy", "{full}"], "not a policy trained by"),
    (["insertion", "eval", "--policy", "{mbrl_kind}"], "not a policy trained by"),
    (["insertion", "compare", "--baseline", "{eval_a}"], "--candidate"),
    (["insertion", "compare", "--baseline", "{eval_a}", "--candidate", "{full}"],
     "full/episodes.csv does not exist"),
    (["insertion", "compare", "--baseline", "{eval_a}", "--candidate", "{eval_other}"],
     "column 'fixture.friction', episode 1: 0.3 in"),
    (["insertion", "compare", "--baseline", "{eval_nan}", "--candidate", "{eval_a}"],
     "column 'peak_force', episode 1: not a finite number"),
    (["insertion", "compare", "--baseline", "{eval_a}", "--candidate",
      "{eval_no_peak}"], "eval_no_peak/episodes.csv: no column 'peak_force'"),
    (["insertion", "compare", "--baseline", "{eval_a}", "--candidate", "{eval_a}",
      "--out", "{full}"], "is not empty"),
    (["insertion", "train", "--steps", "-1"], "argument --steps"),
    (["insertion", "train", "--steps", "0"], "--steps 0: only with --demonstrator"),
    (["insertion", "train", "--steps", "10", "--scenario", "contact_1d"],
     "--scenario 'contact_1d': a scenario of kind ContactStation"),
    (["insertion", "train", "--steps", "10", "--scenario", "no_such"], "--scenario: "),
    (["insertion", "train", "--steps", "10", "--demonstrator", "teleoperation"],
     "argument --demonstrator"),
    (["insertion", "train", "--steps", "10", "--demonstration-episodes", "4"],
     "--demonstration-episodes: only with --demonstrator"),
    (["insertion", "train", "--steps", "10", "--exploration-std", "0"],
     "argument --exploration-std"),
    (["insertion", "train", "--steps", "10", "--workers", "0"], "argument --workers"),
    (["insertion", "train", "--steps", "10", "--curriculum-rate", "0.9"],
     "--curriculum-rate: only with --curriculum"),
    (["insertion", "train", "--steps", "10", "--curriculum", "--curriculum-rate", "1.5"],
     "--curriculum-rate: curriculum rate must be in (0, 1]"),
    (["insertion", "train", "--steps", "10", "--curriculum-exempt", "hole.offset_x"],
     "--curriculum-exempt: only with --curriculum"),
    (["insertion", "train", "--steps", "10", "--curriculum", "--curriculum-exempt",
      "hole.offset_q"],
     "--curriculum-exempt: curriculum exempt 'hole.offset_q': not a randomise entry"),
    (["insertion", "train", "--steps", "10", "--curriculum-penalties", "fixed"],
     "--curriculum-penalties: only with --curriculum"),
    (["insertion", "train", "--steps", "10", "--curriculum", "--curriculum-penalties",
      "halved"], "argument --curriculum-penalties"),
    (["insertion", "train", "--steps", "10", "--force-penalty", "-1"],
     "argument --force-penalty"),
    (["insertion", "train", "--steps", "10", "--peak-force-penalty", "nan"],
     "argument --peak-force-penalty"),
]


def _Digest(folder):
    return {p.relative_to(folder): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(folder.rglob("*")) if p.is_file()}


def _Fill(argv, files, out):
    names = {k: str(v) for k, v in files.items()} | {"out": str(out)}
    filled = []
    for a in argv:
        for key, value in names.items():
            a = a.replace("{" + key + "}", value)
        filled.append(a)
    return filled


@pytest.mark.parametrize("argv, message", CASES,
                         ids=[f"{i:03d}-{' '.join(c[0][:2])}" for i, c in enumerate(CASES)])
def test_bad_input_is_one_named_error_and_nothing_changes(inputs, tmp_path, capsys,
                                                           argv, message):
    out = tmp_path / {"collect": "out.parquet", "log": "out.parquet",
                      "reward": "out.csv"}.get(argv[1], "out")
    argv = _Fill(argv, inputs, out)
    if "--out" not in argv and argv[:2] != ["crawler", "export"]:
        argv += ["--out", str(out)]
    before = _Digest(inputs["tmp"])
    try:
        code = main(argv)
    except SystemExit as e:  # argparse's own errors
        code = e.code
    err = capsys.readouterr().err
    assert code == 2, err
    assert message in err, err
    assert "Traceback" not in err
    if not err.startswith("usage:"):
        assert err.strip().count("\n") == 0, err  # one line
    assert _Digest(inputs["tmp"]) == before  # no input changed
    assert not out.exists()  # no output begun


def test_the_matrix_covers_every_verb():
    verbs = {c[0][0] if c[0][0] not in ("actuator-net", "crawler") else
             " ".join(c[0][:2]) for c in CASES}
    assert {"simulate", "gap", "demo", "tune", "experiment", "compare",
            "actuator-net collect",
            "actuator-net train", "actuator-net eval", "actuator-net fidelity",
            "crawler eval", "crawler reward", "crawler export", "crawler log",
            "crawler train", "dmp", "mbrl", "insertion"} <= verbs
    assert len(CASES) >= 80
