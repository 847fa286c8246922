"""The trained actuator net as numbers: weights, scales and metadata.

Saved as `weights.npz` (arrays only, read with `allow_pickle=False`) and
`metadata.json`; loading never executes code from the files. Inference is numpy
(on this CPU it is faster than torch for a net this small; DESIGN.md).
"""

import json
import math
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from drakeloop.errors import InputError, ModelFileError

FORMAT = "drakeloop-actuator-net/1"
METADATA_KEYS = {"format", "sample_period", "history", "inputs", "sign_convention",
                 "units", "effort_limit", "hidden", "activation", "input_mean",
                 "input_std", "output_mean", "output_std", "train_rms",
                 "validation_rms", "logs", "seed", "epochs"}


def HistorySteps(history_s, period) -> list[int]:
    """History delays in samples; refuses delays that are not whole samples."""
    steps = []
    for d in history_s:
        k = d / period
        if abs(k - round(k)) > 1e-3:
            raise InputError(f"history delay {d} s is not a whole number of "
                             f"{period:g} s samples")
        steps.append(int(round(k)))
    return steps


def Softsign(x):
    return x / (1.0 + np.abs(x))


@dataclass
class ActuatorNetModel:
    sample_period: float  # s
    history: list[float]  # s
    weights: list[np.ndarray]  # W₀, b₀, W₁, b₁, ... (W: out × in)
    input_mean: np.ndarray
    input_std: np.ndarray
    output_mean: float
    output_std: float
    effort_limit: float  # N·m
    train_rms: float = float("nan")
    validation_rms: float = float("nan")
    logs: list[str] = field(default_factory=list)
    seed: int = 0
    epochs: int = 0
    inputs: tuple = ("position_error", "velocity")

    def Predict(self, X: np.ndarray) -> np.ndarray:
        """Torque (N·m) for features X (N, 2·len(history)), clipped to the limit."""
        h = (np.asarray(X, float) - self.input_mean) / self.input_std
        layers = len(self.weights) // 2
        for i in range(layers):
            W, b = self.weights[2 * i], self.weights[2 * i + 1]
            h = h @ W.T + b
            if i < layers - 1:
                h = Softsign(h)
        tau = h[:, 0] * self.output_std + self.output_mean
        return np.clip(tau, -self.effort_limit, self.effort_limit)

    def Save(self, folder) -> Path:
        folder = Path(folder)
        folder.mkdir(parents=True, exist_ok=True)
        np.savez(folder / "weights.npz",
                 **{f"layer{i // 2}_{'W' if i % 2 == 0 else 'b'}": w
                    for i, w in enumerate(self.weights)})
        meta = dict(
            format=FORMAT, sample_period=self.sample_period, history=self.history,
            inputs=list(self.inputs),
            sign_convention="position_error = position_command − position; "
                            "velocity = measured joint velocity; torque out",
            units=dict(position_error="rad", velocity="rad/s", torque="N·m",
                       history="s", sample_period="s"),
            effort_limit=self.effort_limit,
            hidden=[int(w.shape[0]) for w in self.weights[0:-2:2]],
            activation="softsign", input_mean=self.input_mean.tolist(),
            input_std=self.input_std.tolist(), output_mean=self.output_mean,
            output_std=self.output_std, train_rms=self.train_rms,
            validation_rms=self.validation_rms, logs=self.logs, seed=self.seed,
            epochs=self.epochs)
        (folder / "metadata.json").write_text(json.dumps(meta, indent=2))
        return folder


def _IsNumber(value) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool) and \
        math.isfinite(value)


def LoadModel(folder) -> ActuatorNetModel:
    """Reads a model folder, checking every field and array.

    Raises:
        ModelFileError: naming the file and the field or array at fault.
    """
    folder = Path(folder)
    meta_path, weights_path = folder / "metadata.json", folder / "weights.npz"
    for path in (meta_path, weights_path):
        if not path.is_file():
            raise ModelFileError(f"{path} not found")
    try:
        meta = json.loads(meta_path.read_text())
    except json.JSONDecodeError as e:
        raise ModelFileError(f"{meta_path}: not JSON: {e}") from e
    if not isinstance(meta, dict):
        raise ModelFileError(f"{meta_path}: a JSON object of fields, got "
                             f"{type(meta).__name__}")
    missing = METADATA_KEYS - set(meta)
    if missing:
        raise ModelFileError(f"{meta_path}: missing field(s) {sorted(missing)}")
    if meta["format"] != FORMAT:
        raise ModelFileError(f"{meta_path}: format must be '{FORMAT}', got "
                             f"'{meta['format']}'")
    if meta["activation"] != "softsign":
        raise ModelFileError(f"{meta_path}: activation '{meta['activation']}' is not "
                             "supported (softsign)")
    if list(meta["inputs"]) != ["position_error", "velocity"]:
        raise ModelFileError(f"{meta_path}: inputs {meta['inputs']} do not match "
                             "this block's command interface [position_error, "
                             "velocity]")
    for key in ("sample_period", "effort_limit"):
        if not (_IsNumber(meta[key]) and meta[key] > 0):
            raise ModelFileError(f"{meta_path}: {key} must be a finite number > 0, "
                                 f"got {meta[key]!r}")
    for key, kind in (("history", float), ("hidden", int)):
        values = meta[key]
        if not (isinstance(values, list) and values and all(
                _IsNumber(v) and v >= 0 and (kind is float or v == int(v))
                for v in values)):
            raise ModelFileError(f"{meta_path}: {key} must be a list of "
                                 f"{'delays >= 0 s' if kind is float else 'layer widths'}"
                                 f", got {values!r}")
    if 0 in meta["hidden"]:
        raise ModelFileError(f"{meta_path}: hidden has a layer of width 0")
    for key in ("output_mean", "output_std"):
        if not _IsNumber(meta[key]):
            raise ModelFileError(f"{meta_path}: {key} must be a finite number, got "
                                 f"{meta[key]!r}")
    if meta["output_std"] <= 0:
        raise ModelFileError(f"{meta_path}: output_std must be > 0, got "
                             f"{meta['output_std']}")
    try:
        HistorySteps(meta["history"], meta["sample_period"])
    except InputError as e:
        raise ModelFileError(f"{meta_path}: history: {e}") from None
    layers = len(meta["hidden"]) + 1
    expected = [f"layer{i}_{k}" for i in range(layers) for k in "Wb"]
    try:
        with np.load(weights_path, allow_pickle=False) as archive:
            names = sorted(archive.files)
            if names != sorted(expected):
                raise ModelFileError(f"{weights_path}: arrays {names}, expected "
                                     f"{sorted(expected)}")
            weights = [np.asarray(archive[name], float) for name in expected]
    except (OSError, ValueError, zipfile.BadZipFile, EOFError) as e:
        if isinstance(e, ModelFileError):
            raise
        raise ModelFileError(f"{weights_path}: not a readable .npz of arrays ({e})") \
            from None
    for name, array in zip(expected, weights):
        if not np.all(np.isfinite(array)):
            raise ModelFileError(f"{weights_path}: {name} has values that are not "
                                 "finite")
    width = 2 * len(meta["history"])
    sizes = [width, *meta["hidden"], 1]
    for i in range(layers):
        W, b = weights[2 * i], weights[2 * i + 1]
        if W.shape != (sizes[i + 1], sizes[i]) or b.shape != (sizes[i + 1],):
            raise ModelFileError(
                f"{weights_path}: layer{i} has W {W.shape}, b {b.shape}; expected "
                f"({sizes[i + 1]}, {sizes[i]}) and ({sizes[i + 1]},)")
    for key in ("input_mean", "input_std"):
        if not (isinstance(meta[key], list) and len(meta[key]) == width
                and all(map(_IsNumber, meta[key]))):
            raise ModelFileError(f"{meta_path}: {key} must be {width} finite numbers")
    if min(meta["input_std"]) <= 0:
        raise ModelFileError(f"{meta_path}: input_std must be > 0 (it divides the "
                             f"inputs), got {meta['input_std']}")
    return ActuatorNetModel(
        float(meta["sample_period"]), list(meta["history"]), weights,
        np.asarray(meta["input_mean"]), np.asarray(meta["input_std"]),
        float(meta["output_mean"]), float(meta["output_std"]),
        float(meta["effort_limit"]), float(meta["train_rms"]),
        float(meta["validation_rms"]), list(meta["logs"]), int(meta["seed"]),
        int(meta["epochs"]))
