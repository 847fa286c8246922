"""Logs with hidden effects from a generator that shares no code with drakeloop.

The gap workflow's own synthetic logs come from Drake diagrams with the effect
library's blocks in them: a test on them checks the library against itself. Here
each stand's equations of motion and each effect are written out by hand and
integrated with a fixed-step RK4 (numpy and the standard library only; the URDF
the model reads is written from the same numbers). `tests/optimisation/gap` and
`benchmarks/gap_confusion.py` draw their cases from it.

Conventions, as on a real machine: a PD law with gravity feed-forward runs at
`RATE` Hz on the measured (motor-side) position and velocity; its command is held
over the next period (zero-order hold) and logged as `<joint>/effort`; the motor
side is what the log's position and velocity are (a geared joint with a compliant
or loose gear has its link behind the motor). Stands:

- `pendulum`: one revolute joint about a horizontal axis, a 2 kg arm (centre of
  mass 0.15 m, 0.02 kg·m² about it), a rotor of 0.018 kg·m² reflected, a massless
  `tool` frame 0.3 m out;
- `turntable`: the same arm about a vertical axis (no gravity load);
- `cart`: a 5 kg carriage on a prismatic axis inclined 30° (gravity loads it);
- `two_link`: a planar arm in a vertical plane, links 0.4 m / 3 kg and 0.3 m /
  1.5 kg, rotors 0.02 and 0.01 kg·m² reflected, `tool` at the second link's end.
"""

import math
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
import pandas as pd

RATE = 1000.0  # Hz, the drive's control and logging rate
SUBSTEPS = 2  # RK4 steps per control period
# Near a reversal, dry friction's slope (its peak over FRICTION_SMOOTHING) makes
# the link's velocity a time constant of ~0.2 ms, under RK4's half-period step:
# periods that start slower than REVERSAL_SPEED take REVERSAL_SUBSTEPS steps.
REVERSAL_SPEED = 0.2  # rad/s or m/s
REVERSAL_SUBSTEPS = 32
G = 9.81  # m/s²
FRICTION_SMOOTHING = 0.005  # rad/s or m/s: tanh width of dry friction
CONTACT_STIFFNESS = 5.0e3  # N·m/rad, of a loose gear's teeth in contact
CONTACT_DAMPING = 3.0  # N·m·s/rad, while in contact

# Noise levels: position (rad or m) and velocity (rad/s or m/s) standard deviations.
NOISE = {"none": (0.0, 0.0), "low": (1e-5, 1e-4), "high": (1e-4, 1e-3)}


@dataclass(frozen=True)
class Link:
    mass: float  # kg
    com: float  # m from the joint along the link
    inertia: float  # kg·m² about the centre of mass (revolute links)
    length: float  # m, joint to the next joint or the tool
    rotor: float  # kg·m² (or kg) reflected through the gear


@dataclass(frozen=True)
class Stand:
    name: str
    kind: str  # "revolute" or "prismatic"
    links: tuple
    gains: tuple  # (kp, kd) per joint
    offset: tuple  # reference offset per joint (rad or m)
    amplitude: tuple  # reference amplitude per joint
    incline: float = 0.0  # rad, prismatic axis above the horizontal
    vertical_axis: bool = False  # a revolute joint whose axis is along gravity

    @property
    def joints(self) -> list[str]:
        return [f"joint{i + 1}" for i in range(len(self.links))]


STANDS = {
    "pendulum": Stand("pendulum", "revolute",
                      (Link(2.0, 0.15, 0.02, 0.3, 0.018),), gains=((30.0, 1.5),),
                      offset=(0.3,), amplitude=(0.6,)),
    # The same arm turning about a vertical axis: its gear's load reverses with
    # the motion (a gravity-loaded gear never opens its play).
    "turntable": Stand("turntable", "revolute",
                       (Link(2.0, 0.15, 0.02, 0.3, 0.018),), gains=((30.0, 1.5),),
                       offset=(0.3,), amplitude=(0.6,), vertical_axis=True),
    "cart": Stand("cart", "prismatic", (Link(5.0, 0.0, 0.0, 0.0, 0.0),),
                  gains=((900.0, 40.0),), offset=(0.0,), amplitude=(0.15,),
                  incline=math.radians(30.0)),
    "two_link": Stand("two_link", "revolute",
                      (Link(3.0, 0.2, 0.04, 0.4, 0.02), Link(1.5, 0.15, 0.01, 0.3, 0.01)),
                      gains=((80.0, 4.0), (30.0, 1.5)), offset=(0.2, 0.4),
                      amplitude=(0.4, 0.5)),
}

FREQUENCIES = (0.17, 0.43, 1.1, 2.3)  # Hz, the reference's tones


@dataclass(frozen=True)
class Hidden:
    """One effect the model lacks: `name` as the library calls it (only to name
    the truth), a joint index or "tool", and its parameters."""

    name: str
    joint: int = 0
    parameters: dict = field(default_factory=dict)


# Cases the tests and the benchmark draw from: per effect, the stands it applies
# to and a draw of its parameters (ranges of a small geared joint module).
def _U(rng, lo, hi, signed=False):
    value = float(rng.uniform(lo, hi))
    return value * float(rng.choice([-1.0, 1.0])) if signed else value


DRAWS = {
    "coulomb_friction": lambda r, s: dict(force=_U(r, 0.4, 1.2) * s),
    "viscous_friction": lambda r, s: dict(coefficient=_U(r, 0.3, 1.2) * s),
    "stribeck_friction": lambda r, s: dict(coulomb=_U(r, 0.5, 0.9) * s,
                                           static_excess=_U(r, 0.8, 1.5) * s,
                                           stribeck_velocity=_U(r, 0.05, 0.12)),
    "effort_offset": lambda r, s: dict(offset=_U(r, 0.3, 1.0, True) * s),
    "actuator_delay": lambda r, s: dict(delay=_U(r, 0.005, 0.02)),
    "actuator_lag": lambda r, s: dict(time_constant=_U(r, 0.005, 0.025)),
    "effort_saturation": lambda r, s: dict(limit=_U(r, 0.6, 0.8)),  # × peak
    "payload_mass": lambda r, s: dict(mass=_U(r, 0.3, 1.5) * s),
    "sensor_bias": lambda r, s: dict(bias=_U(r, 0.03, 0.08, True)),
    "joint_elasticity": lambda r, s: dict(stiffness=_U(r, 80.0, 200.0),
                                          damping=_U(r, 1.0, 2.0)),
    "backlash": lambda r, s: dict(width=_U(r, 0.01, 0.03)),
    "rotor_inertia": lambda r, s: dict(inertia=_U(r, 0.01, 0.03) * s),
    "effort_scale": lambda r, s: dict(scale=_U(r, 1.08, 1.2) if r.uniform() < 0.5
                                      else _U(r, 0.8, 0.92)),
    "load_dependent_friction": lambda r, s: dict(coulomb=_U(r, 0.1, 0.3) * s,
                                                 drive=_U(r, 0.1, 0.25),
                                                 backdrive=_U(r, 0.2, 0.4)),
    "torque_ripple": lambda r, s: dict(period=_U(r, 0.15, 0.3),
                                       cos1=_U(r, 0.2, 0.5, True) * s,
                                       sin1=_U(r, 0.2, 0.5, True) * s,
                                       cos2=_U(r, 0.05, 0.15, True) * s,
                                       sin2=_U(r, 0.05, 0.15, True) * s),
}
REVOLUTE_ONLY = {"joint_elasticity", "backlash"}
# Stands each effect is drawn on where it is observable at all: a loose gear shows
# only where its load reverses (not under gravity), a position sensor's bias only
# where gravity's torque changes with position (not on the turntable, nor on the
# cart, whose inclined axis has the same load everywhere).
STANDS_FOR = {"backlash": ("turntable",),
              "sensor_bias": ("pendulum", "two_link")}


def DrawCase(name: str, stand: str, rng) -> Hidden:
    """A random case of effect `name` on a random joint of `stand` (scaled to the
    stand: N for the cart's 5 kg where N·m for the arms)."""
    s = STANDS[stand]
    scale = 10.0 if s.kind == "prismatic" else 1.0
    if name == "payload_mass":
        scale = 1.0
    joint = int(rng.integers(len(s.links)))
    return Hidden(name, "tool" if name == "payload_mass" else joint,
                  DRAWS[name](rng, scale))


def _Smoothed(v):
    return math.tanh(v / FRICTION_SMOOTHING)


class _Dynamics:
    """M(q) q̈ + h(q, v) = τ for a stand (link side), written out by hand."""

    def __init__(self, stand: Stand, payload: float, links=None):
        self.stand = stand
        links = list(links or stand.links)
        if payload:
            last = links[-1]
            mass = last.mass + payload
            com = (last.mass * last.com + payload * last.length) / mass
            inertia = (last.inertia + last.mass * (last.com - com) ** 2
                       + payload * (last.length - com) ** 2)
            links[-1] = Link(mass, com, inertia, last.length, last.rotor)
        self.links = links

    def MassAndBias(self, q, v):
        """(M, h) with h the Coriolis and gravity terms (lists of floats)."""
        s = self.stand
        if s.kind == "prismatic":
            m = self.links[0].mass
            return [[m]], [m * G * math.sin(s.incline)]
        if len(self.links) == 1:
            k = self.links[0]
            inertia = k.inertia + k.mass * k.com ** 2
            # The arm along x at q = 0 turns about y: its centre of mass is at
            # height −com·sin q, V = −m·g·com·sin q, h = dV/dq.
            if s.vertical_axis:
                return [[inertia]], [0.0]
            return [[inertia]], [-k.mass * G * k.com * math.cos(q[0])]
        a, b = self.links
        c2, s2 = math.cos(q[1]), math.sin(q[1])
        m11 = (a.inertia + b.inertia + a.mass * a.com ** 2
               + b.mass * (a.length ** 2 + b.com ** 2 + 2 * a.length * b.com * c2))
        m12 = b.inertia + b.mass * (b.com ** 2 + a.length * b.com * c2)
        m22 = b.inertia + b.mass * b.com ** 2
        w = b.mass * a.length * b.com * s2
        c1, c12 = math.cos(q[0]), math.cos(q[0] + q[1])
        g1 = -G * (a.mass * a.com * c1 + b.mass * (a.length * c1 + b.com * c12))
        g2 = -G * b.mass * b.com * c12
        h1 = -w * (2 * v[0] * v[1] + v[1] ** 2) + g1
        h2 = w * v[0] ** 2 + g2
        return [[m11, m12], [m12, m22]], [h1, h2]

    def Gravity(self, q):
        return self.MassAndBias(q, [0.0] * len(q))[1]


def _Solve(M, r):
    if len(r) == 1:
        return [r[0] / M[0][0]]
    det = M[0][0] * M[1][1] - M[0][1] * M[1][0]
    return [(M[1][1] * r[0] - M[0][1] * r[1]) / det,
            (M[0][0] * r[1] - M[1][0] * r[0]) / det]


def Simulate(stand_name: str, hidden=(), *, duration=20.0, noise="low", seed=0,
             frequencies=FREQUENCIES, amplitude=None, velocity=True, link_side=False):
    """Simulates the stand with `hidden` effects; returns (table, columns) as
    `drakeloop.logs.WriteLog` takes them, columns as plain dicts. `link_side`
    logs the link's position and velocity (an encoder after the gear) where the
    drive's are otherwise; the drive is controlled on its own either way. `amplitude`
    (per joint) replaces the stand's reference amplitude."""
    s = STANDS[stand_name]
    if amplitude is not None:
        s = replace(s, amplitude=tuple(amplitude))
    n = len(s.links)
    effects = {e.name: e for e in hidden}
    payload = effects["payload_mass"].parameters["mass"] if "payload_mass" in effects \
        else 0.0
    # A mass-model error: the true link has other mass, centre of mass, inertia.
    wrong = {e.joint: e.parameters for e in hidden if e.name == "inertial_error"}
    # The whole machine heavier or lighter than its drawings by one factor (its
    # links and rotors; a payload is weighed, not drawn).
    factor = 1.0 + sum(e.parameters["change"] for e in hidden if e.name == "mass_scale")
    drawn = [replace(k, **wrong.get(j, {})) for j, k in enumerate(s.links)]
    true = _Dynamics(s, payload, [replace(k, mass=factor * k.mass, inertia=factor * k.inertia)
                                  for k in drawn])
    nominal = _Dynamics(s, 0.0)
    # A rotor the URDF does not know of (or heavier than it says).
    rotor = [factor * k.rotor + sum(e.parameters["inertia"] for e in hidden
                                    if e.name == "rotor_inertia" and e.joint == j)
             for j, k in enumerate(s.links)]
    two_inertia = {e.joint: e for e in hidden
                   if e.name in ("joint_elasticity", "backlash")}
    rng = np.random.default_rng(seed)
    phases = rng.uniform(0, 2 * np.pi, (n, len(frequencies)))
    h = 1.0 / RATE
    steps = int(round(duration * RATE)) + 1

    def Reference(t):
        r, dr = [], []
        for j in range(n):
            amp = s.amplitude[j] / len(frequencies)
            r.append(s.offset[j] + sum(amp * math.sin(2 * math.pi * f * t + p)
                                       for f, p in zip(frequencies, phases[j])))
            dr.append(sum(amp * 2 * math.pi * f * math.cos(2 * math.pi * f * t + p)
                          for f, p in zip(frequencies, phases[j])))
        return r, dr

    def Friction(j, v):
        out = 0.0
        for e in hidden:
            if e.joint != j:
                continue
            p = e.parameters
            if e.name == "coulomb_friction":
                out += p["force"] * _Smoothed(v)
            elif e.name == "viscous_friction":
                out += p["coefficient"] * v
            elif e.name == "stribeck_friction":
                out += (p["coulomb"] + p["static_excess"] * math.exp(
                    -(v / p["stribeck_velocity"]) ** 2)) * _Smoothed(v)
            elif e.name == "effort_offset":
                out += p["offset"]
        return out

    def Ripple(j, q):
        """A torque periodic in the link's angle that the drive must supply."""
        out = 0.0
        for e in hidden:
            if e.name == "torque_ripple" and e.joint == j:
                p = e.parameters
                w = 2 * math.pi * q / p["period"]
                out += (p["cos1"] * math.cos(w) + p["sin1"] * math.sin(w)
                        + p["cos2"] * math.cos(2 * w) + p["sin2"] * math.sin(2 * w))
        return out

    def TightSpot(j, q, v):
        """A tight spot in a gear (an effect the library has no form for): dry
        friction `force` more while the joint is within `width` of `centre`."""
        out = 0.0
        for e in hidden:
            if e.name == "tight_spot" and e.joint == j:
                p = e.parameters
                if abs(q - p["centre"]) < p["width"]:
                    out += p["force"] * _Smoothed(v)
        return out

    def PassedOn(j, u, v):
        """The drive's effort u after a gear whose dry friction grows with what
        it passes on, y = u − (Fc + μ·|y|)·tanh(v/ε) (μ: drive while y·v ≥ 0,
        backdrive otherwise), solved for y case by case."""
        for e in hidden:
            if e.name != "load_dependent_friction" or e.joint != j:
                continue
            p = e.parameters
            sm = _Smoothed(v)
            free = u - p["coulomb"] * sm
            for y_sign in (1.0, -1.0):
                mu = p["drive"] if y_sign * v >= 0 else p["backdrive"]
                y = free / (1.0 + mu * sm * y_sign)
                if y * y_sign >= 0:
                    return y
        return u

    def GearTorque(j, dq, dv):
        """Torque the gear of joint j passes on for a twist dq (motor − link)."""
        e = two_inertia[j]
        if e.name == "joint_elasticity":
            return e.parameters["stiffness"] * dq + e.parameters["damping"] * dv
        half = 0.5 * e.parameters["width"]
        if abs(dq) <= half:
            return 0.0
        return CONTACT_STIFFNESS * (dq - math.copysign(half, dq)) + CONTACT_DAMPING * dv

    # State: motor q, v per joint; link q, v for two-inertia joints; lag states.
    lag = effects.get("actuator_lag")
    delay = effects.get("actuator_delay")
    limit = effects.get("effort_saturation")

    def Derivative(x, applied):
        qm, vm = x[0:n], x[n:2 * n]
        ql, vl = list(qm), list(vm)
        for j in two_inertia:
            ql[j], vl[j] = x[2 * n + 2 * j], x[2 * n + 2 * j + 1]
        tau = list(applied)
        if lag is not None:
            j = lag.joint
            tau[j] = x[-1]
        tau = [PassedOn(j, tau[j], vl[j]) for j in range(n)]
        M, bias = true.MassAndBias(ql, vl)
        link_force = [0.0] * n  # what each gear passes to its link
        dx = [0.0] * len(x)
        rigid = [j for j in range(n) if j not in two_inertia]
        for j in range(n):
            if j in two_inertia:
                gear = GearTorque(j, qm[j] - ql[j], vm[j] - vl[j])
                link_force[j] = gear
                dx[n + j] = (tau[j] - gear) / rotor[j]
        # Rigid joints: the rotor rides with the link (M + rotor on the diagonal).
        Mr = [row[:] for row in M]
        r = []
        for j in range(n):
            if j in rigid:
                Mr[j][j] += rotor[j]
                r.append(tau[j] - bias[j] - Friction(j, vl[j]) - Ripple(j, ql[j])
                         - TightSpot(j, ql[j], vl[j]))
            else:
                r.append(link_force[j] - bias[j] - Friction(j, vl[j]) - Ripple(j, ql[j])
                         - TightSpot(j, ql[j], vl[j]))
        accel = _Solve(Mr, r)
        for j in range(n):
            dx[j] = vm[j]
            if j in rigid:
                dx[n + j] = accel[j]
            else:
                dx[2 * n + 2 * j] = vl[j]
                dx[2 * n + 2 * j + 1] = accel[j]
        if lag is not None:
            j = lag.joint
            dx[-1] = (applied[j] - x[-1]) / lag.parameters["time_constant"]
        return dx

    r0, _ = Reference(0.0)
    x = list(r0) + [0.0] * n + [0.0] * (2 * n) + [0.0]
    for j in two_inertia:
        x[2 * n + 2 * j] = r0[j]
    x[-1] = nominal.Gravity(r0)[lag.joint] if lag is not None else 0.0
    if "backlash" in [e.name for e in hidden] or "joint_elasticity" in effects:
        # Start with the gear wound up by gravity's static torque.
        g = true.Gravity(r0)
        for j, e in two_inertia.items():
            if e.name == "joint_elasticity":
                x[2 * n + 2 * j] = r0[j] - g[j] / e.parameters["stiffness"]
            else:
                half = 0.5 * e.parameters["width"]
                x[2 * n + 2 * j] = r0[j] - (g[j] / CONTACT_STIFFNESS
                                            + math.copysign(half, g[j]))
    sigma_q, sigma_v = NOISE[noise]
    bias = effects["sensor_bias"].parameters["bias"] if "sensor_bias" in effects \
        else 0.0
    bias_joint = effects["sensor_bias"].joint if "sensor_bias" in effects else 0
    peak = None
    if limit is not None:
        # The limit is a fraction of the peak command of the same run without it.
        clean = Simulate(stand_name, [e for e in hidden if e.name != "effort_saturation"],
                         duration=duration, noise="none", seed=seed,
                         frequencies=frequencies, amplitude=s.amplitude,
                         velocity=False)[0]
        peak = float(np.max(np.abs(clean[f"effort{limit.joint}"])))
    dry = [e.joint for e in hidden
           if e.name in ("coulomb_friction", "stribeck_friction", "load_dependent_friction",
                         "tight_spot")]
    link_velocity = [2 * n + 2 * j + 1 if j in two_inertia else n + j for j in dry]
    commands = []
    out = {"t": np.arange(steps) * h}
    log_q = np.zeros((steps, n))
    log_v = np.zeros((steps, n))
    log_u = np.zeros((steps, n))
    log_r = np.zeros((steps, n))
    delay_s = delay.parameters["delay"] if delay is not None else 0.0
    switch = delay_s % h
    pieces = [(0.0, h)] if switch < 1e-12 or h - switch < 1e-12 else \
        [(0.0, switch), (switch, h)]
    for k in range(steps):
        t = k * h
        q_meas = [x[j] + rng.normal(0, sigma_q) if sigma_q else x[j] for j in range(n)]
        v_meas = [x[n + j] + rng.normal(0, sigma_v) if sigma_v else x[n + j]
                  for j in range(n)]
        if bias:
            q_meas[bias_joint] += bias
        r, dr = Reference(t)
        g = nominal.Gravity(q_meas)
        u = [s.gains[j][0] * (r[j] - q_meas[j]) + s.gains[j][1] * (dr[j] - v_meas[j])
             + g[j] for j in range(n)]
        commands.append(u)
        log_q[k], log_v[k], log_u[k], log_r[k] = q_meas, v_meas, u, r
        if link_side:
            for j in two_inertia:
                log_q[k, j] = x[2 * n + 2 * j] + (rng.normal(0, sigma_q) if sigma_q else 0.0)
                log_v[k, j] = x[2 * n + 2 * j + 1] + (rng.normal(0, sigma_v) if sigma_v
                                                      else 0.0)
        if k == steps - 1:
            break
        for start, stop in pieces:
            # The applied effort is constant over each piece (a delayed command
            # switches inside the period), so RK4 never steps over a switch.
            a = list(u)
            if delay is not None:
                back = int(math.floor((t + 0.5 * (start + stop) - delay_s) / h))
                a[delay.joint] = commands[max(0, min(back, k))][delay.joint]
            if limit is not None:
                L = limit.parameters["limit"] * peak
                a[limit.joint] = max(-L, min(L, a[limit.joint]))
            for e in hidden:  # a torque constant off: the joint gets k × command
                if e.name == "effort_scale":
                    a[e.joint] *= e.parameters["scale"]
            substeps = REVERSAL_SUBSTEPS if any(
                abs(x[i]) < REVERSAL_SPEED for i in link_velocity) else SUBSTEPS
            count = max(1, int(math.ceil(substeps * (stop - start) / h - 1e-9)))
            dt = (stop - start) / count
            for _ in range(count):
                k1 = Derivative(x, a)
                k2 = Derivative([p + 0.5 * dt * d for p, d in zip(x, k1)], a)
                k3 = Derivative([p + 0.5 * dt * d for p, d in zip(x, k2)], a)
                k4 = Derivative([p + dt * d for p, d in zip(x, k3)], a)
                x = [p + dt / 6 * (b + 2 * c + 2 * d + e)
                     for p, b, c, d, e in zip(x, k1, k2, k3, k4)]
        if not all(math.isfinite(p) for p in x):
            raise FloatingPointError(f"{stand_name} diverged at t = {t:.4f} s")
    columns = {}
    unit_p, unit_e = ("m", "N") if s.kind == "prismatic" else ("rad", "N·m")
    for j, joint in enumerate(s.joints):
        out[f"q{j}"] = log_q[:, j]
        out[f"r{j}"] = log_r[:, j]
        out[f"effort{j}"] = log_u[:, j]
        side = "link_" if link_side else ""
        columns[f"q{j}"] = dict(signal=f"{joint}/{side}position", unit=unit_p,
                                role="measurement")
        columns[f"r{j}"] = dict(signal=f"{joint}/position_reference", unit=unit_p,
                                role="reference")
        columns[f"effort{j}"] = dict(signal=f"{joint}/effort", unit=unit_e,
                                     role="input")
        if velocity:
            out[f"v{j}"] = log_v[:, j]
            columns[f"v{j}"] = dict(signal=f"{joint}/{side}velocity", unit=f"{unit_p}/s",
                                    role="measurement")
    return pd.DataFrame(out), columns


def Urdf(stand_name: str) -> str:
    """The stand's nominal model as URDF text (what the model side knows)."""
    s = STANDS[stand_name]
    parts = ['<?xml version="1.0"?>',
             f'<robot name="{s.name}" xmlns:drake="http://drake.mit.edu">',
             '  <link name="base"/>']
    parent = "base"
    origin = "0 0 0"
    for j, (joint, k) in enumerate(zip(s.joints, s.links)):
        link = f"link{j + 1}"
        if s.kind == "prismatic":
            inertial = (f'<inertial><mass value="{k.mass}"/><inertia ixx="0.01" '
                        'iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>')
            c, sn = math.cos(s.incline), math.sin(s.incline)
            axis = f"{c:.17g} 0 {sn:.17g}"
            kind = "prismatic"
        else:
            inertial = (f'<inertial><origin xyz="{k.com} 0 0"/><mass value="{k.mass}"/>'
                        f'<inertia ixx="1e-4" iyy="{k.inertia}" izz="{k.inertia}" '
                        'ixy="0" ixz="0" iyz="0"/></inertial>')
            axis = "0 1 0"
            kind = "revolute"
        parts.append(f'  <link name="{link}">{inertial}</link>')
        parts.append(
            f'  <joint name="{joint}" type="{kind}"><parent link="{parent}"/>'
            f'<child link="{link}"/><origin xyz="{origin}"/><axis xyz="{axis}"/>'
            '<limit lower="-10" upper="10" velocity="20" effort="1000"/></joint>')
        if k.rotor:
            gear = 50.0
            parts.append(
                f'  <transmission name="{joint}_tr"><type>transmission_interface/'
                f'SimpleTransmission</type><joint name="{joint}"><hardwareInterface>'
                'EffortJointInterface</hardwareInterface></joint><actuator '
                f'name="{joint}_motor"><drake:rotor_inertia value="{k.rotor / gear ** 2!r}"/>'
                f'<drake:gear_ratio value="{gear}"/></actuator></transmission>')
        parent, origin = link, f"{k.length} 0 0"
    parts.append('  <link name="tool"/>')
    parts.append(f'  <joint name="tool_joint" type="fixed"><parent link="{parent}"/>'
                 f'<child link="tool"/><origin xyz="{origin}"/></joint>')
    parts.append("</robot>")
    return "\n".join(parts) + "\n"


def WriteStand(folder: Path, stand_name: str, hidden=(), **kwargs):
    """Writes the stand's URDF, a joint scenario for it and a log with `hidden`;
    returns (scenario path, log path)."""
    from drakeloop.logs import ColumnSpec, WriteLog

    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    s = STANDS[stand_name]
    urdf = folder / f"{stand_name}.urdf"
    urdf.write_text(Urdf(stand_name))
    n = len(s.links)
    unit = "N" if s.kind == "prismatic" else "N·m"
    scenario = folder / f"{stand_name}.yaml"
    gravity = [0.0, -G, 0.0] if s.vertical_axis else [0.0, 0.0, -G]
    scenario.write_text(
        "setup: !JointStation\n"
        f"  robot: {urdf}\n"
        f"  gravity: {gravity}\n"
        "  controller:\n"
        f"    position_gain: {[float(g[0]) for g in s.gains]}\n"
        f"    velocity_gain: {[1.0] * n}\n"
        f"    effort_gain: {[float(g[1]) for g in s.gains]}\n"
        f"    output_limit: {[1000.0] * n}\n"
        f"    output_unit: {unit}\n"
        "  reference:\n"
        f"    offset: {list(s.offset)}\n"
        f"    amplitude: {list(kwargs.get('amplitude', s.amplitude))}\n"
        f"    frequencies: {list(kwargs.get('frequencies', FREQUENCIES))}\n"
        f"  duration: {kwargs.get('duration', 20.0)}\n")
    table, columns = Simulate(stand_name, hidden, **kwargs)
    log = WriteLog(table, folder / "log.parquet",
                   {k: ColumnSpec(**v) for k, v in columns.items()})
    return scenario, log
