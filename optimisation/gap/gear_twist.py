"""The gap between a gear's two encoders: where a drive measures both its motor
and its link (the KUKA KR300 of Weigand et al., IROS 2021: a motor encoder and
a secondary, link-side encoder on axes 1–3), the gear's twist
δ = q_motor − q_link (both at the link, rad) is the signal compared. A rigid
gear's twist is an encoder offset (one per log: each run references its
encoders anew); what it leaves is named among:

- `link_channel_delay`: the link encoder's reading is late by d (s):
  q_link,logged(t) = q_link(t − d), so a rigid gear shows δ ≈ q̇·d. Fitted on a
  1 ms grid within ±20 ms, then a 0.1 ms one about the best, by interpolating
  the link signal.
- `gear_elasticity`: δ = τ_t / k, τ_t the torque the gear passes, from the
  motor's: τ_t = u·(τ_m − J_m·u·q̈_motor) (N·m at the link; u the ratio, J_m
  the rotor's inertia), k (N·m/rad) by least squares.
- `gear_backlash`: the teeth rest on the side the motion drives them to,
  δ = (b/2)·tanh(q̇_motor/ε): width b (rad) by least squares, ε on a grid.

Each model is fitted on the fitting logs and scored on held-out logs (their
offset fitted, nothing else): the error is the RMS of the measured less the
model's twist over the RMS of the measured twist about its mean (1 is the
rigid gear). The candidate with the lowest held-out error is named if it
lowers the rigid gear's by `NAME_GAIN`; each further one if it lowers the
error by `ADD_GAIN` more with physical values (k > 0, b > 0). An axis whose
link encoder does not move has no twist to compare: not observable.

Ours, beside the gap workflow (`workflow.RunGap`), which compares efforts
through a URDF's dynamics: the twist needs no model of the arm, only the gear's
ratio and rotor inertia, and the KR300 has no published URDF.
"""

import itertools
from pathlib import Path
from typing import NamedTuple

import numpy as np
from scipy.signal import savgol_filter

from drakeloop.errors import InputError

EFFECTS = ("link_channel_delay", "gear_elasticity", "gear_backlash")
COARSE_DELAYS = np.round(np.arange(-0.020, 0.02001, 0.001), 6)  # s
FINE_DELAYS = np.round(np.arange(-0.001, 0.00101, 0.0001), 6)  # s, about the best
BACKLASH_EPSILONS = (0.003, 0.01, 0.03, 0.1)  # rad/s
NAME_GAIN = 0.30  # a first effect must lower the held-out error by 30 %
ADD_GAIN = 0.10  # each further one by 10 % of what is left
FLAT = 1e-9  # rad: a link encoder that moves less does not measure
EDGE = 0.08  # s trimmed at each end (the delay's interpolation, the derivative)


class GearRecording(NamedTuple):
    """One log of a drive with motor- and link-side encoders, per axis
    (columns): t (s), q_motor and q_link (rad, at the link), v_motor (rad/s,
    at the link), torque (N·m at the motor); ratio u and rotor_inertia (kg·m²,
    at the motor) per axis; name, for messages."""

    name: str
    t: np.ndarray
    q_motor: np.ndarray
    q_link: np.ndarray
    v_motor: np.ndarray
    torque: np.ndarray
    ratio: np.ndarray
    rotor_inertia: np.ndarray


KR300_FIELDS = dict(
    rec=("time_cont", "act_pos_mot_deg", "act_pos_se_deg", "act_vel_mot_deg_per_s",
         "act_torque_abs_nm"),
    para=("u", "J_mr"))


def ReadKr300(path) -> GearRecording:
    """A recording of `../shared/data/kuka_kr300` (`rec_*.mat`: the `rec`
    struct's motor- and link-side positions and velocities in degrees at the
    link, the motor torque; `para`'s ratios and rotor inertias).

    Raises:
        InputError: not such a file, naming the file and the missing field.
    """
    import scipy.io
    path = Path(path)
    try:
        mat = scipy.io.loadmat(path, squeeze_me=True, struct_as_record=False)
    except Exception as e:  # scipy's reader raises what a torn file makes it
        raise InputError(f"{path}: not a readable .mat file "
                         f"({type(e).__name__}: {e})") from None
    for struct, fields in KR300_FIELDS.items():
        if struct not in mat:
            raise InputError(f"{path}: no '{struct}' struct (a KR300 recording has "
                             f"{sorted(KR300_FIELDS)})")
        missing = [f for f in fields if not hasattr(mat[struct], f)]
        if missing:
            raise InputError(f"{path}: '{struct}' lacks {missing}")
    rec, para = mat["rec"], mat["para"]
    t = np.asarray(rec.time_cont, float)
    columns = [np.radians(np.asarray(getattr(rec, f), float)).T for f in
               ("act_pos_mot_deg", "act_pos_se_deg", "act_vel_mot_deg_per_s")]
    torque = np.asarray(rec.act_torque_abs_nm, float).T
    for name, x in zip(KR300_FIELDS["rec"][1:], [*columns, torque]):
        if x.shape != (len(t), 6) or not np.all(np.isfinite(x)):
            raise InputError(f"{path}: rec.{name} must be 6 finite rows of "
                             f"{len(t)} samples, got shape {x.shape[::-1]}")
    if len(t) < 100 or not np.all(np.diff(t) > 0):
        raise InputError(f"{path}: rec.time_cont must increase over 100 samples or more")
    return GearRecording(path.stem, t, *columns, torque,
                         np.asarray(para.u, float), np.asarray(para.J_mr, float))


class AxisModel(NamedTuple):
    """A fitted model of one axis' twist: its effects and their values
    ({effect: {parameter: value}}), and the held-out error of each log."""

    effects: tuple
    values: dict
    held_out: dict


class AxisGap(NamedTuple):
    """One axis: `observable` (its link encoder moves), the rigid gear's and
    the named model's held-out errors per log, the named effects and their
    values, and every candidate model tried (`AxisModel`s)."""

    axis: int
    observable: bool
    rigid: dict
    named: AxisModel | None
    tried: list


def _Signals(log: GearRecording, axis: int, delay: float):
    """(twist, v_motor, transmitted torque) of one axis, the link read `delay`
    s later, EDGE trimmed at both ends."""
    t = log.t
    keep = (t >= t[0] + EDGE) & (t <= t[-1] - EDGE)
    q_link = np.interp(t + delay, t, log.q_link[:, axis]) if delay else \
        log.q_link[:, axis]
    twist = log.q_motor[:, axis] - q_link
    v = log.v_motor[:, axis]
    window = min(15, len(t) // 2 * 2 - 1)
    a = savgol_filter(v, window, 2, deriv=1, delta=float(np.median(np.diff(t))))
    u, inertia = log.ratio[axis], log.rotor_inertia[axis]
    transmitted = u * (log.torque[:, axis] - inertia * u * a)
    return twist[keep], v[keep], transmitted[keep]


def _Columns(effects, v, transmitted, epsilon):
    columns = []
    if "gear_elasticity" in effects:
        columns.append(transmitted)  # × 1/k
    if "gear_backlash" in effects:
        columns.append(np.tanh(v / epsilon))  # × b/2
    return columns


def _Fit(fit, held_out, axis, effects):
    """The least-squares model of `effects` over the fitting logs (an offset
    per log) at the best delay and ε of their grids, scored on `held_out`."""
    if "link_channel_delay" not in effects:
        return _FitOnGrid(fit, held_out, axis, effects, (0.0,))
    coarse = _FitOnGrid(fit, held_out, axis, effects, COARSE_DELAYS, score=False)
    delay = coarse.values["link_channel_delay"]["delay"]
    return _FitOnGrid(fit, held_out, axis, effects, np.round(delay + FINE_DELAYS, 6))


def _FitOnGrid(fit, held_out, axis, effects, delays, score=True):
    epsilons = BACKLASH_EPSILONS if "gear_backlash" in effects else (None,)
    best = None
    for delay, epsilon in itertools.product(delays, epsilons):
        signals = [_Signals(log, axis, delay) for log in fit]
        rows = sum(len(s[0]) for s in signals)
        blocks, targets = [], []
        for i, (twist, v, transmitted) in enumerate(signals):
            offsets = np.zeros((len(twist), len(fit)))
            offsets[:, i] = 1.0
            blocks.append(np.column_stack(
                [offsets, *_Columns(effects, v, transmitted, epsilon)]))
            targets.append(twist)
        X, y = np.vstack(blocks), np.concatenate(targets)
        theta, *_ = np.linalg.lstsq(X, y, rcond=None)
        cost = float(np.sum((y - X @ theta) ** 2)) / rows
        if best is None or cost < best[0]:
            best = (cost, delay, epsilon, theta[len(fit):])
    _, delay, epsilon, gains = best
    values, k = {}, 0
    if "link_channel_delay" in effects:
        values["link_channel_delay"] = dict(delay=float(delay))
    if "gear_elasticity" in effects:
        values["gear_elasticity"] = dict(
            stiffness=float(1.0 / gains[k]) if gains[k] else float("inf"))
        k += 1
    if "gear_backlash" in effects:
        values["gear_backlash"] = dict(width=float(2.0 * gains[k]),
                                       epsilon=float(epsilon))
    model = AxisModel(tuple(effects), values, {})
    if score:
        for log in held_out:
            _, measured, predicted = ModelTwist(log, axis, model)
            residual = measured - predicted
            model.held_out[log.name] = float(
                np.sqrt(np.mean((residual - residual.mean()) ** 2)) / np.std(measured))
    return model


def ModelTwist(log: GearRecording, axis: int, model: AxisModel | None):
    """(t, the measured twist, the model's) of one axis of `log` (rad, EDGE
    trimmed; the model's about the measured mean: its offset fitted); None
    or no effects: the rigid gear."""
    t = log.t[(log.t >= log.t[0] + EDGE) & (log.t <= log.t[-1] - EDGE)]
    measured = _Signals(log, axis, 0.0)[0]
    values = {} if model is None else model.values
    delay = values.get("link_channel_delay", {}).get("delay", 0.0)
    twist, v, transmitted = _Signals(log, axis, delay)
    predicted = measured - twist  # what the late channel adds
    if "gear_elasticity" in values:
        predicted = predicted + transmitted / values["gear_elasticity"]["stiffness"]
    if "gear_backlash" in values:
        backlash = values["gear_backlash"]
        predicted = predicted + backlash["width"] / 2 * np.tanh(v / backlash["epsilon"])
    return t, measured, predicted - predicted.mean() + measured.mean()


def _Physical(model: AxisModel) -> bool:
    elastic = model.values.get("gear_elasticity", {}).get("stiffness", 1.0)
    backlash = model.values.get("gear_backlash", {}).get("width", 1.0)
    return elastic > 0 and backlash > 0


def _Mean(model: AxisModel) -> float:
    return float(np.mean(list(model.held_out.values())))


def CompareTwist(fit: list[GearRecording], held_out: list[GearRecording],
                 axes=None) -> list[AxisGap]:
    """Per axis (default: all), the rigid gear's held-out twist error and the
    effects named (see the module's docstring).

    Raises:
        InputError: no fitting or no held-out log, or logs of other axes.
    """
    if not fit or not held_out:
        raise InputError("the twist comparison needs fitting logs and held-out logs")
    n = fit[0].q_motor.shape[1]
    for log in [*fit, *held_out]:
        if log.q_motor.shape[1] != n:
            raise InputError(f"{log.name}: {log.q_motor.shape[1]} axes, the first "
                             f"log {n}")
    results = []
    for axis in range(n) if axes is None else axes:
        if any(np.std(log.q_link[:, axis]) < FLAT for log in [*fit, *held_out]):
            results.append(AxisGap(axis, False, {}, None, []))
            continue
        rigid = _Fit(fit, held_out, axis, ())
        tried = [_Fit(fit, held_out, axis, combination)
                 for size in range(1, len(EFFECTS) + 1)
                 for combination in itertools.combinations(EFFECTS, size)]
        named, error = None, _Mean(rigid)
        for size in range(1, len(EFFECTS) + 1):
            gain = NAME_GAIN if named is None else ADD_GAIN
            candidates = [m for m in tried if len(m.effects) == size and _Physical(m)
                          and (named is None or set(named.effects) < set(m.effects))]
            if not candidates:
                break
            best = min(candidates, key=_Mean)
            if _Mean(best) > (1.0 - gain) * error:
                break
            named, error = best, _Mean(best)
        results.append(AxisGap(axis, True, rigid.held_out, named, tried))
    return results
