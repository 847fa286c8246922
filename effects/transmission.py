"""The gear between motor and link: compliance and play.

In a diagram the joint gets a rotor of its own (the joint's reflected rotor
inertia moves from the link to it), coupled to the link by a
`TransmissionCoupling`; the drive measures and commands the rotor, as real drives
with motor-side encoders do.

In the inverse model the link lags the measured (motor) position by the gear's
twist δ, q_link = q_motor − δ, with δ from the torque τ_link the gear transmits
(the link-side dynamics of the measured motion, to first order in δ):
elasticity I·δ̈ + c·δ̇ + k·δ = τ_link, I the link's inertia about the joint (the
link's own acceleration is the motor's less δ̈; the change of gravity with δ is
neglected). For backlash, the link is replayed behind the measured motor
(`ReplayLink`): across the gap of width b the teeth pass no torque and the link
moves on its own load, in contact it follows the motor (the teeth are rigid
within the analysis band); a gear whose load never reverses, a gravity-loaded
joint, never opens its gap and shows no backlash. The effort is then the link's dynamics at the
link's motion plus the rotor's inertia at the motor's.
"""

import numpy as np
from pydrake.multibody.tree import RevoluteJoint, SpatialInertia, UnitInertia
from scipy.signal import lfilter, lfiltic

from drakeloop.effects.base import ContextSetter, Effect, Parameter
from drakeloop.errors import InputError
from drakeloop.systems.effects.transmission_coupling import TransmissionCoupling

BACKLASH_STIFFNESS = 2.0e3  # N·m/rad, of the gear's teeth once in contact
BACKLASH_DAMPING = 2.0  # N·m·s/rad
MAXIMUM_DAMPING_RATIO = 1.0  # of a gear's compliance that is still named one
RANGE_END_MARGIN = 1.01  # a parameter within 1 % of its range's end (softest, widest) is at it
FREE_RESPONSE_DECAYS = 8.0  # time constants of the gear's free response fitted
FREE_RESPONSE_ROWS = 100  # at most this many rows fit it (it has two unknowns)


class _Transmission(Effect):
    stage = "motion"

    @classmethod
    def Targets(cls, problem):
        return [problem.joints[j] for j in problem.compared
                if problem.JointType(problem.joints[j]) == "revolute"
                and j not in problem.link_measured]

    def _LinkMotion(self, problem, values, motion, twist):
        j = self.JointIndex(problem)
        q_link = motion.q[:, j] - twist
        q = motion.q.copy()
        v = motion.v.copy()
        a = motion.a.copy()
        q[:, j] = q_link
        v[:, j] = np.gradient(q_link, problem.t)
        a[:, j] = np.gradient(v[:, j], problem.t)
        a_motor = motion.a if motion.a_motor is None else motion.a_motor
        return motion._replace(q=q, v=v, a=a, a_motor=a_motor)

    def ModifyPlant(self, parts):
        plant = parts.plant
        joint = plant.GetJointByName(self.target)
        if not isinstance(joint, RevoluteJoint):
            raise InputError(f"{self.name}: joint '{self.target}' is not revolute")
        inertia = parts.TakeRotorInertia(self.target)
        rotor = plant.AddRigidBody(
            f"rotor_{self.target}", parts.model_instance,
            SpatialInertia(1.0, np.zeros(3), UnitInertia(inertia, inertia, inertia)))
        self._rotor_joint = plant.AddJoint(RevoluteJoint(
            f"rotor_joint_{self.target}", joint.frame_on_parent(),
            rotor.body_frame(), joint.revolute_axis()))
        parts.rotors[self.target] = (rotor.name(), self._rotor_joint.name())

    def Insert(self, parts):
        plant = parts.plant
        block = parts.builder.AddSystem(TransmissionCoupling(
            plant.num_positions(), plant.num_velocities(),
            self._rotor_joint.velocity_start(),
            plant.GetJointByName(self.target).velocity_start()))
        block.set_name(f"{self.name}_{self.target}")
        parts.builder.Connect(plant.get_state_output_port(), block.get_input_port())
        parts.AddGeneralizedForce(block.get_output_port())
        return ContextSetter(block, lambda context, values: block.SetCoupling(
            context, **self._Coupling(values)))


class JointElasticity(_Transmission):
    """A compliant gear (harmonic drive, belt): a spring and damper between motor
    and link."""

    name = "joint_elasticity"
    parameters = (Parameter("stiffness", "N·m/rad", 10.0, 1e5, log_scale=True),
                  Parameter("damping", "N·m·s/rad", 1e-3, 100.0, log_scale=True))
    signature = "high_acceleration"
    exposed_by = "acceleration"

    def Bounds(self, problem):
        inertia = problem.model.LinkInertia(self.JointIndex(problem))
        # Resonances from 2 Hz (a softer arm would not stand) to half the motion
        # filter's cutoff (above it the filtered data cannot show one).
        lo = inertia * (2 * np.pi * 2.0) ** 2
        hi = inertia * (2 * np.pi * max(0.5 * problem.cutoff, 4.0)) ** 2
        return {"stiffness": (lo, hi),
                "damping": (0.02 * np.sqrt(lo * inertia), 4 * np.sqrt(hi * inertia))}

    def Grid(self, problem):
        bounds = self.Bounds(problem)
        inertia = problem.model.LinkInertia(self.JointIndex(problem))
        points = []
        for k in np.geomspace(*bounds["stiffness"], 10):
            for zeta in (0.05, 0.2, 0.7):
                points.append({"stiffness": k,
                               "damping": 2 * zeta * np.sqrt(k * inertia)})
        return points

    def Unresolved(self, problem, values):
        """A compliance damped beyond critical (ζ > `MAXIMUM_DAMPING_RATIO` with
        the link's inertia) is not a gear's spring, whose damping is light: it
        passes the torque as a low-pass filter would, and a lag, a filter in the
        sensing or a mass-model error is the better guess. Nor is one fitted at
        the softest stiffness of its range (a 2 Hz resonance, softer than any arm
        that stands): the fit wants a softer spring than a gear can be, and
        fits something else through it. Nor one fitted at the lightest damping
        of its range (ζ = 0.01 at the softest stiffness, less stiffer): a gear
        damps its resonance, and one that barely decays fits whatever share of
        the residual oscillates at its frequency, a harmonic of a periodic
        exciting trajectory above all."""
        bounds = self.Bounds(problem)
        softest = bounds["stiffness"][0]
        if values["stiffness"] <= RANGE_END_MARGIN * softest:
            return (f"stiffness {values['stiffness']:.3g} N·m/rad at the softest of "
                    f"its range ({softest:.3g} N·m/rad, a 2 Hz resonance): softer "
                    "than a gear of an arm that stands")
        inertia = problem.model.LinkInertia(self.JointIndex(problem))
        zeta = values["damping"] / (2.0 * np.sqrt(values["stiffness"] * inertia))
        lightest = bounds["damping"][0]
        if values["damping"] <= RANGE_END_MARGIN * lightest:
            return (f"damping {values['damping']:.3g} N·m·s/rad at the lightest of "
                    f"its range ({lightest:.3g} N·m·s/rad; ζ = {zeta:.2g} at "
                    f"{values['stiffness']:.3g} N·m/rad): a resonance no gear leaves "
                    "undamped")
        if zeta > MAXIMUM_DAMPING_RATIO:
            return (f"damping ratio {zeta:.2g} (stiffness {values['stiffness']:.3g} "
                    f"N·m/rad, damping {values['damping']:.3g} N·m·s/rad): "
                    "overdamped, no gear's spring")
        return None

    @classmethod
    def Targets(cls, problem):
        """The motor-side joints (`_Transmission`), and the link-side ones whose
        URDF gives a rotor: the gear's twist reaches their effort through the
        rotor's reflected inertia (`_MotorBehindLink`)."""
        return super().Targets(problem) + [
            problem.joints[j] for j in problem.compared if j in problem.link_measured
            and problem.JointType(problem.joints[j]) == "revolute"
            and problem.model.armature[j] > 0]

    def Motion(self, problem, values, motion):
        """The link behind the measured motor by the twist the gear's spring
        and damper take under the torque it passes, log by log. The twist at a
        log's start is not measured: a quasi-static start plus the two free
        responses of the gear, their sizes fitted to the effort while they last
        (`_FreeResponse`), so a log that starts in motion does not read its
        start-up transient as damping. Measured on the link, the motor ahead of
        it instead (`_MotorBehindLink`)."""
        j = self.JointIndex(problem)
        k, c = values["stiffness"], values["damping"]
        if j in problem.link_measured:
            return self._MotorBehindLink(problem, j, k, c, motion)
        inertia = problem.model.LinkInertia(j, np.mean(motion.q, axis=0))
        b, a = GearFilter(inertia, c, k, problem.h)
        torque = problem.LinkTorque()[:, j]
        twist = np.empty_like(torque)
        free = np.zeros((len(torque), 2))
        for start, stop in problem.segments:
            piece = torque[start:stop]
            twist[start:stop] = piece[0] / k + lfilter(b, a, piece - piece[0])
            for i, past in enumerate(([1.0, 0.0], [0.0, 1.0])):
                free[start:stop, i] = lfilter(b, a, np.zeros(stop - start),
                                              zi=lfiltic(b, a, past))[0]
        window = FREE_RESPONSE_DECAYS * 2.0 * inertia / c  # s: e^-8 of the start left
        twist = twist + free @ self._FreeResponse(problem, values, motion, twist,
                                                  free, window)
        return self._LinkMotion(problem, values, motion, twist)

    def _MotorBehindLink(self, problem, j, k, c, motion):
        """The link measured: the motor is ahead of it by the twist δ with
        k·δ + c·δ̇ = τ_link (the torque the link's measured motion needs; the
        spring and damper pass it on), from a quasi-static start, log by log.
        Only the rotor's reflected inertia sees it: the effort holds
        J·(q̈_link + δ̈), so that a stiffer gear shows less, as (J/k)·τ̈_link."""
        K = 2.0 / problem.h  # the bilinear transform of 1 / (c·s + k)
        b, a = np.array([1.0, 1.0]) / (c * K + k), np.array([1.0, (k - c * K) / (c * K + k)])
        torque = problem.LinkTorque()[:, j]
        a_motor = (motion.a if motion.a_motor is None else motion.a_motor).copy()
        for start, stop in problem.segments:
            piece, t = torque[start:stop], problem.t[start:stop]
            twist = piece[0] / k + lfilter(b, a, piece - piece[0])
            a_motor[start:stop, j] += np.gradient(np.gradient(twist, t), t)
        return motion._replace(a_motor=a_motor)

    def _FreeResponse(self, problem, values, motion, twist, free, window):
        """(2,) the sizes of the free responses `free` that best explain the
        compared efforts on the problem's rows (at most `FREE_RESPONSE_ROWS`)
        within `window` s of each log's start: least squares, linearised about
        `twist`, each joint scaled by its spread; zeros where fewer than 10 rows
        are that early. The start is a state of the log, not of the model, so a
        held-out log's own start is fitted too; the efforts of the other effects
        are not subtracted (their share over two decaying modes is small)."""
        starts = np.array([problem.t[a] for a, _ in problem.segments])
        index = np.searchsorted(starts, problem.t[problem.rows], side="right") - 1
        rows = problem.rows[problem.t[problem.rows] - starts[index] < window]
        if len(rows) < 10:
            return np.zeros(2)
        rows = rows[::max(1, len(rows) // FREE_RESPONSE_ROWS)]
        c = problem.compared
        j = self.JointIndex(problem)
        step = 1e-3 * max(float(np.max(np.abs(twist))), 1e-6)
        # The link's motion at the rows alone, by `_LinkMotion`'s central
        # differences (q at r ± 2 gives v at r ± 1 and a at r).
        near = rows[:, None] + np.arange(-2, 3)[None, :]
        sub = motion.At(rows)
        h = problem.h

        def Effort(shift):
            q_link = motion.q[near, j] - twist[near] - shift[near]
            v = (q_link[:, 2:] - q_link[:, :-2]) / (2.0 * h)
            moved = sub._replace(q=sub.q.copy(), v=sub.v.copy(), a=sub.a.copy(),
                                 a_motor=sub.a if sub.a_motor is None else sub.a_motor)
            moved.q[:, j] = q_link[:, 2]
            moved.v[:, j] = v[:, 1]
            moved.a[:, j] = (v[:, 2] - v[:, 0]) / (2.0 * h)
            return problem.model.Effort(moved)[:, c] / problem.spread[c]

        base = Effort(np.zeros_like(twist))
        jacobian = np.stack([(Effort(step * free[:, i]) - base).ravel() / step
                             for i in range(2)], axis=1)
        target = (problem.effort[rows][:, c] / problem.spread[c] - base).ravel()
        return np.linalg.lstsq(jacobian, target, rcond=None)[0]

    def _Coupling(self, values):
        return dict(stiffness=values["stiffness"], damping=values["damping"],
                    backlash=0.0)


def GearFilter(inertia, damping, stiffness, h):
    """(b, a) of 1 / (I·s² + c·s + k) by the bilinear transform at step h, written
    out (scipy's `bilinear` costs 4 ms a call, most of an elasticity's inverse
    model): s = K·(z − 1)/(z + 1), K = 2/h."""
    K = 2.0 / h
    m = inertia * K * K
    a0 = m + damping * K + stiffness
    return (np.array([1.0, 2.0, 1.0]) / a0,
            np.array([1.0, 2.0 * (stiffness - m) / a0,
                      (m - damping * K + stiffness) / a0]))


class Backlash(_Transmission):
    """Play in the gear: the link does not follow the motor until the gap of
    total width `width` is crossed."""

    name = "backlash"
    parameters = (Parameter("width", "rad", 1e-4, 0.2, log_scale=True),)
    signature = "near_velocity_reversal"
    exposed_by = "velocity"

    def Bounds(self, problem):
        span = float(np.ptp(problem.motion.q[:, self.JointIndex(problem)]))
        return {"width": (1e-4, max(2e-4, min(0.2, 0.5 * span)))}

    def Unresolved(self, problem, values):
        """A play at the widest of its range (0.2 rad, 11°, or half the joint's
        travel) is not a gear's: the log wants more play than a gear can have,
        so it is another effect fitted through one (as a sensor bias at the end
        of its range is)."""
        widest = self.Bounds(problem)["width"][1]
        if values["width"] * RANGE_END_MARGIN >= widest:
            return (f"width {values['width']:.3g} rad at the widest of its range "
                    f"({widest:.3g} rad): more play than a gear has")
        return None

    def Grid(self, problem):
        return [{"width": w} for w in np.geomspace(*self.Bounds(problem)["width"], 16)]

    def Motion(self, problem, values, motion):
        """The link replayed behind the measured motor through the gear's play
        (`ReplayLink`), its velocity filtered like the measured motion's."""
        j = self.JointIndex(problem)
        inertia = problem.model.LinkInertia(j, np.mean(motion.q, axis=0))
        # What the link needs besides its own inertia (gravity, Coriolis, the
        # other joints' reaction), at the motor's motion: to first order in the
        # gap, as the elasticity's.
        needed = problem.LinkTorque()[:, j]
        rest = needed - inertia * motion.a[:, j]
        q_link = np.empty(len(problem.t))
        v_link = np.empty(len(problem.t))
        for a, b in problem.segments:
            q_link[a:b], v_link[a:b] = ReplayLink(
                motion.q[a:b, j], motion.v[a:b, j], needed[a:b], rest[a:b], inertia,
                values["width"], problem.h)
        v_link = problem.Smooth(v_link)
        q, v, a = motion.q.copy(), motion.v.copy(), motion.a.copy()
        q[:, j] = q_link
        v[:, j] = v_link
        a[:, j] = np.gradient(v_link, problem.t)
        a_motor = motion.a if motion.a_motor is None else motion.a_motor
        return motion._replace(q=q, v=v, a=a, a_motor=a_motor)

    def _Coupling(self, values):
        return dict(stiffness=BACKLASH_STIFFNESS, damping=BACKLASH_DAMPING,
                    backlash=values["width"])


def ReplayLink(q_motor, v_motor, link_torque, rest, inertia, width, h):
    """(q_link, v_link) of a link of `inertia` (kg·m²) behind the measured motor
    (`q_motor`, `v_motor` every `h` s) through a gap of total `width` (rad).

    The teeth are rigid within the analysis band (their resonance is far above
    the motion filter's cutoff, so a replay that resolved it would ring where
    the filtered data cannot): in contact the link follows the motor at the
    contact side's offset; the teeth part when the torque the link needs
    (`link_torque`, at the motor's motion) would have them pull; the free link
    moves on its load (`rest`: what it needs besides its inertia) until the
    twist reaches either side of the gap, where it takes the motor's velocity
    (a plastic impact). Contact runs are vectorised (where each ends is looked
    up among the samples where the needed torque pulls on either side), the
    free flights a plain Python loop (sequential, and short)."""
    half = 0.5 * width
    n = len(q_motor)
    side = 1.0 if link_torque[0] >= 0 else -1.0
    pulls = {1.0: np.flatnonzero(link_torque < 0.0), -1.0: np.flatnonzero(link_torque > 0.0)}
    qs = np.empty(n)
    vs = np.empty(n)
    qm, vm, load = q_motor.tolist(), v_motor.tolist(), rest.tolist()
    i = 0
    while i < n:
        # In contact from sample i until the torque the link needs would pull.
        k = int(np.searchsorted(pulls[side], i))
        parted = k < len(pulls[side])
        j = int(pulls[side][k]) if parted else n - 1
        qs[i:j + 1] = q_motor[i:j + 1] - side * half
        vs[i:j + 1] = v_motor[i:j + 1]
        if not parted:
            break
        q, v = float(qs[j]), float(vs[j])
        # Free from j + 1 until the twist reaches a side while closing on it.
        i = j + 1
        while i < n:
            v -= load[i] / inertia * h
            q += v * h
            twist = qm[i] - q
            if abs(twist) >= half and (vm[i] - v) * twist > 0.0:
                side = 1.0 if twist > 0 else -1.0
                break
            qs[i], vs[i] = q, v
            i += 1
    return qs, vs
