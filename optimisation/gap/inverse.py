"""The inverse model of a logged motion: the effort the model says it takes.

`InverseDynamicsModel` wraps pinocchio's recursive Newton–Euler algorithm
(pinocchio, not Drake, because it runs 4–5× faster from Python, DESIGN.md) with the
joints' reflected rotor inertia read from the URDF's `drake:rotor_inertia` and
`drake:gear_ratio`, so it agrees with the Drake plant the replays run on.

`InverseProblem` is the measured side: time, the motion (positions; velocities and
accelerations from the log or from zero-phase filtering and differentiation), the
measured effort, which joints are compared, and the rows the fit uses.
"""

import functools
from pathlib import Path
from typing import NamedTuple

import numpy as np
import pinocchio as pin
from scipy.signal import butter, sosfiltfilt

from drakeloop.errors import InputError
from drakeloop.systems.compiled_function import Compiler
from drakeloop.systems.compiled_rnea import CompiledRnea
from drakeloop.systems.robot_dynamics import PinocchioRobot


class Motion(NamedTuple):
    """(N, n) arrays. `a_motor` is the rotor-side acceleration where a
    transmission effect separates rotor and link (None: the same as `a`)."""

    q: np.ndarray
    v: np.ndarray
    a: np.ndarray
    a_motor: np.ndarray | None = None

    def At(self, rows) -> "Motion":
        """The motion at `rows` (a None field stays None)."""
        return Motion(*(None if x is None else x[rows] for x in self))


class InverseDynamicsModel:
    """τ = RNEA(q, v, a) + armature·a_motor for a fixed-base robot from a URDF.

    Args:
        urdf: the robot (meshes are not needed).
        gravity: (3,) m/s² in the world frame.
    """

    def __init__(self, urdf: Path, gravity=(0.0, 0.0, -9.81)):
        robot = PinocchioRobot(urdf, gravity)
        self.model, self.data = robot.model, robot.data
        self.joints, self.armature = robot.joints, robot.armature
        self._point_mass_models = {}
        self._regressors = {}
        self._compiled = {}  # id of self.model or a point-mass model → CompiledRnea
        self._compile = Compiler() is not None

    def _Rnea(self, model, data, motion: Motion) -> np.ndarray:
        """RNEA of every sample: compiled (`CompiledRnea`: the same numbers, 0.5
        instead of 5 µs a sample on a 7-joint arm) where there is a C++ compiler,
        else pinocchio's from Python, sample by sample."""
        compiled = self._compiled.get(id(model))
        if compiled is None and self._compile:
            compiled = self._compiled[id(model)] = CompiledRnea(model)
        if compiled is not None:
            return compiled(motion.q, motion.v, motion.a)
        out = np.empty_like(motion.q)
        for i in range(len(out)):
            out[i] = pin.rnea(model, data, motion.q[i], motion.v[i], motion.a[i])
        return out

    def Effort(self, motion: Motion) -> np.ndarray:
        """(N, n) effort, N or N·m per joint."""
        a_motor = motion.a if motion.a_motor is None else motion.a_motor
        return self._Rnea(self.model, self.data, motion) + self.armature * a_motor

    def PointMassEffort(self, body: str, motion: Motion) -> np.ndarray:
        """(N, n) effort per kg of a point mass at the origin of `body`'s frame."""
        if body not in self._point_mass_models:
            if not self.model.existFrame(body):
                raise InputError(f"payload target '{body}' is not a frame of the "
                                 "model")
            frame = self.model.frames[self.model.getFrameId(body)]
            loaded = self.model.copy()
            joint = frame.parentJoint
            loaded.inertias[joint] = loaded.inertias[joint] + pin.Inertia(
                1.0, frame.placement.translation, np.zeros((3, 3)))
            self._point_mass_models[body] = (loaded, loaded.createData())
        loaded, data = self._point_mass_models[body]
        return (self._Rnea(loaded, data, motion)
                - self._Rnea(self.model, self.data, motion))

    def Regressor(self, motion: Motion) -> np.ndarray:
        """(N, n, 10·n) effort per unit of each joint body's ten inertial
        parameters (pinocchio's joint torque regressor: mass, first moment,
        rotational inertia about the joint frame's origin [xx, xy, yy, xz, yz,
        zz], in the joint's frame; the rotor's armature is not among them).
        The last few are kept (a fit calls it on the same rows many times)."""
        key = hash((motion.q.tobytes(), motion.v.tobytes(), motion.a.tobytes()))
        if key not in self._regressors:
            out = np.empty((len(motion.q), self.model.nv, 10 * self.model.nv))
            for i in range(len(out)):
                out[i] = pin.computeJointTorqueRegressor(
                    self.model, self.data, motion.q[i], motion.v[i], motion.a[i])
            if len(self._regressors) >= 8:
                self._regressors.pop(next(iter(self._regressors)))
            self._regressors[key] = out
        return self._regressors[key]

    def JointBodies(self) -> list[str]:
        """Per joint, the body it moves (the URDF's child link): the targets of
        an inertial-parameter error."""
        names = []
        for j in range(1, self.model.njoints):
            names.append(next(f.name for f in self.model.frames
                              if f.type == pin.FrameType.BODY and f.parentJoint == j))
        return names

    def JointInertia(self, body: str) -> np.ndarray:
        """The ten inertial parameters of `body`'s joint (all it carries), as
        `Regressor` orders them."""
        j = self.model.frames[self.model.getFrameId(body)].parentJoint
        return self.model.inertias[j].toDynamicParameters()

    def LinkInertia(self, j: int, q=None) -> float:
        """The link-side inertia of joint j (no rotor), kg·m² or kg, at q (default
        zeros)."""
        q = np.zeros(self.model.nq) if q is None else q
        return float(pin.crba(self.model, self.data, q)[j, j])

    def Bodies(self) -> list[str]:
        """Frames a payload can sit on: the child link of each joint and what is
        welded after the last joint."""
        names = []
        for frame in self.model.frames:
            if frame.type == pin.FrameType.BODY and frame.parentJoint > 0:
                names.append(frame.name)
        return names


@functools.lru_cache(maxsize=16)
def _Butterworth(order: int, normalised_cutoff: float) -> np.ndarray:
    return butter(order, normalised_cutoff, output="sos")


def ZeroPhaseLowPass(x: np.ndarray, cutoff: float, h: float, order: int = 4):
    """Butterworth low-pass run forwards and backwards (no phase lag), along axis 0."""
    nyquist = 0.5 / h
    if cutoff >= nyquist:
        return np.array(x, float)
    return sosfiltfilt(_Butterworth(order, cutoff / nyquist), x, axis=0)


TIMINGS = ("held", "preceding", "sample")
# Smoothed one-joint columns kept per problem: enough for every grid point of
# every dry-friction candidate of a seven-joint arm (7 × (12 + 48)).
SMOOTHED_CACHE = 1024


def AlignedEffort(u: np.ndarray, timing: str) -> np.ndarray:
    """The effort the motion's central differences see at each stamp t[k].

    A drive's command is held over the period after its stamp (zero-order hold,
    `"held"`); the second difference of positions about t[k] (and the central
    difference of a logged velocity) averages the acceleration over the periods
    either side, so the effort they see is the mean (u[k−1] + u[k]) / 2: half a
    sample later than the stamp, the delay a clean log would otherwise show. A
    mean over the period before each stamp (`"preceding"`) is seen as
    (u[k] + u[k+1]) / 2; a sensor's sample (`"sample"`) as itself. The result is
    the box mean of the effort over [t[k] − h, t[k] + h]: piecewise linear between
    stamps, so a fractional delay of it is exact by linear interpolation.
    """
    if timing not in TIMINGS:
        raise InputError(f"effort timing must be one of {TIMINGS}, got '{timing}'")
    out = np.array(u, float)
    if timing == "held" and len(u) > 1:
        out[1:] = 0.5 * (u[1:] + u[:-1])
    elif timing == "preceding" and len(u) > 1:
        out[:-1] = 0.5 * (u[1:] + u[:-1])
    return out


class InverseProblem:
    """The measured side of an inverse comparison.

    Args:
        t: (N,) s, uniformly sampled.
        motion: the measured motion (filtered), (N, n) each.
        effort: (N, n) measured effort (columns of joints not compared are unused).
            It is aligned with the motion (`AlignedEffort`, by `timing`) and
            low-passed with the same zero-phase filter as the positions
            ("parallel filtering": both sides of the comparison see the same
            band); `raw_effort` keeps it as logged.
        model: the inverse model.
        joint_types: "revolute" | "prismatic" per joint.
        compared: indices of the joints whose effort is measured.
        cutoff: Hz, of the zero-phase filter used on positions (and by `Smooth`).
        rows: indices of the samples the fit and the scores use.
        segments: (start, stop) index ranges of the logs stacked in `t` (filters
            run within each, never across); default one.
        commanded: the compared joints whose effort is the command sent to the
            actuator (a drive's reported command), not a torque sensor's reading
            after it; only those can show actuator effects. Default: all.
        timing: per joint, how its effort column relates to its stamps
            (`AlignedEffort`); default "sample" for all.
        link_measured: the joints whose position is measured on the link, after
            the gear (the gear's twist cannot show in their motion). Default none.
    """

    def __init__(self, t, motion, effort, model, joint_types, compared, cutoff, rows,
                 segments=None, commanded=None, timing=None, link_measured=()):
        self.t = t
        self.segments = segments or [(0, len(t))]
        self.h = float(np.median(np.diff(t)))
        self.duration = float(t[-1] - t[0])
        self.motion = motion
        self.cutoff = cutoff
        self.raw_effort = effort
        self.timing = list(timing or ["sample"] * effort.shape[1])
        self.effort = self.Smooth(self.Align(effort))
        self.model = model
        self.joints = model.joints
        self.joint_types = joint_types
        self.compared = list(compared)
        self.commanded = list(compared if commanded is None else commanded)
        self.link_measured = list(link_measured)
        self.rows = rows
        speed = np.quantile(np.abs(motion.v[rows]), 0.99, axis=0)
        self.speed_scale = np.maximum(speed, 1e-6)
        self.payload_bodies = model.Bodies()[-1:]
        self.spread = np.maximum(np.std(self.effort[rows], axis=0), 1e-9)
        self.noise_floor = self._NoiseFloor()
        self._base = np.full(effort.shape, np.nan)
        self._smoothed = {}
        self._link = None

    def _NoiseFloor(self) -> np.ndarray:
        """(n,) the effort noise within the compared band (below `cutoff`), per
        joint, in units of its spread: the aligned effort's power density between
        twice the cutoff and 0.8 × Nyquist (where robot excitation has no power,
        so what is there is noise: sensor, quantisation, the loop's answer to
        encoder noise), taken as white down into the band (Welch, median over the
        band)."""
        from scipy.signal import welch

        aligned = self.Align(self.raw_effort)
        nyquist = 0.5 / self.h
        out = np.zeros(aligned.shape[1])
        if 2 * self.cutoff >= 0.8 * nyquist:
            return out
        for j in range(aligned.shape[1]):
            density = []
            for a, b in self.segments:
                x = aligned[a:b, j]
                f, p = welch(x - np.mean(x), fs=1.0 / self.h,
                             nperseg=min(len(x), 1024))
                band = (f >= 2 * self.cutoff) & (f <= 0.8 * nyquist)
                density.append(np.median(p[band]))
            out[j] = np.sqrt(np.mean(density) * self.cutoff) / self.spread[j]
        return out

    def LinkTorque(self) -> np.ndarray:
        """(N, n) the link-side effort of the measured motion (no rotor inertia),
        at every sample (cached): what a gear transmits."""
        if self._link is None:
            m = self.motion
            self._link = self.model.Effort(m) - self.model.armature * m.a
        return self._link

    def BaseEffort(self, rows) -> np.ndarray:
        """The nominal model's effort at `rows` (cached)."""
        missing = rows[np.isnan(self._base[rows, 0])]
        if len(missing):
            self._base[missing] = self.model.Effort(self.Subset(missing))
        return self._base[rows]

    def JointType(self, joint: str) -> str:
        return self.joint_types[self.joints.index(joint)]

    def SpeedScale(self, j: int) -> float:
        return float(self.speed_scale[j])

    def Sign(self, v: np.ndarray, j: int) -> np.ndarray:
        """sign(v), smoothed over 0.1 % of the joint's speed range (dry friction
        columns are low-passed afterwards, so the sign may be sharp: a wider one
        would blur a Stribeck peak)."""
        return np.tanh(v / (0.001 * self.speed_scale[j]))

    def Align(self, effort: np.ndarray, joints=None) -> np.ndarray:
        """(N, n) `effort` as the motion sees it at the stamps (`AlignedEffort` per
        joint and log); only `joints` (indices, default all) are aligned, the
        others are returned as given."""
        out = np.array(effort, dtype=float)
        for a, b in self.segments:
            for j in range(effort.shape[1]) if joints is None else joints:
                out[a:b, j] = AlignedEffort(effort[a:b, j], self.timing[j])
        return out

    def SmoothedColumn(self, effect, values, motion, rows, moved) -> np.ndarray:
        """(R, n, k) the load columns of a one-joint effect computed at every
        sample, low-passed like the effort, at `rows`; cached for the problem's
        own motion (`moved` False) and the effect's nonlinear values."""
        key = (effect.key, tuple(sorted((n, float(values[n]))
                                        for n in effect.nonlinear_names)))
        j = effect.JointIndex(self)
        column = None if moved else self._smoothed.get(key)
        if column is None:
            column = self.Smooth(effect.Columns(self, values, motion)[:, j, :])
            if not moved:
                if len(self._smoothed) >= SMOOTHED_CACHE:
                    self._smoothed.pop(next(iter(self._smoothed)))
                self._smoothed[key] = column
        out = np.zeros((len(rows), len(self.joints), column.shape[1]))
        out[:, j, :] = column[rows]
        return out

    def Smooth(self, x: np.ndarray) -> np.ndarray:
        """The zero-phase low-pass of the positions, applied log by log."""
        return np.concatenate([ZeroPhaseLowPass(x[a:b], self.cutoff, self.h)
                               for a, b in self.segments])

    def Subset(self, rows) -> Motion:
        return self.motion.At(rows)


def MotionFromPositions(t, q, cutoff, v=None, a=None) -> Motion:
    """Filters positions with a zero-phase low-pass at `cutoff` Hz and
    differentiates (central differences) what the log does not give."""
    h = float(np.median(np.diff(t)))
    q_f = ZeroPhaseLowPass(q, cutoff, h)
    if v is None:
        v = np.gradient(q_f, t, axis=0)
    if a is None:
        a = np.gradient(ZeroPhaseLowPass(v, cutoff, h), t, axis=0)
    return Motion(q_f, v, a)
