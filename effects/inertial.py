"""Mass-model errors: a payload nobody entered (a point mass on a body), a body
whose mass and centre of mass the URDF has wrong as gravity sees them, a body
whose inertial parameters the URDF has wrong, and an arm whose inertial
parameters the URDF has wrong on every body at once."""

import numpy as np
from pydrake.math import RigidTransform
from pydrake.multibody.tree import SpatialInertia, UnitInertia

from drakeloop.effects.base import ContextSetter, Effect, Parameter
from drakeloop.errors import ScenarioError


class PayloadMass(Effect):
    """A point mass at the origin of a body's frame (a tool, a load on a cart)."""

    name = "payload_mass"
    stage = "load"
    target_kind = "body"
    parameters = (Parameter("mass", "kg", 0.0, np.inf, linear=True),)
    signature = "high_acceleration"
    exposed_by = "acceleration"

    @classmethod
    def Targets(cls, problem):
        return list(problem.payload_bodies)

    def Columns(self, problem, values, motion):
        return problem.model.PointMassEffort(self.target, motion)[:, :, None]

    def Units(self, problem):
        return {"mass": "kg"}

    def ModifyPlant(self, parts):
        plant = parts.plant
        body = plant.AddRigidBody(
            f"payload_{self.target}", parts.model_instance,
            SpatialInertia(1e-9, np.zeros(3), UnitInertia(1e-6, 1e-6, 1e-6)))
        plant.WeldFrames(plant.GetBodyByName(self.target).body_frame(),
                         body.body_frame(), RigidTransform())
        self._body_name = body.name()
        parts.payloads.add(body.name())

    def Insert(self, parts):
        body = parts.plant.GetBodyByName(self._body_name)
        return ContextSetter(parts.plant, lambda context, values: body.SetMass(
            context, max(values["mass"], 1e-9)))


RIDGE = 1e-4  # relative pull of each parameter towards the URDF's value
GRAVITY_NAMES = ("mass", "first_moment_x", "first_moment_y", "first_moment_z")
MASS_CHANGE = (0.5, 1.0)  # the largest loss and gain of mass, of the URDF's


class _BodyError(Effect):
    """A change of a body's inertial parameters `names` (those of
    `INERTIAL_NAMES` it has), linear, pulled towards the URDF's by `RIDGE`."""

    stage = "load"
    target_kind = "body"
    names: tuple

    @classmethod
    def Targets(cls, problem):
        return problem.model.JointBodies()

    def Units(self, problem):
        return {p.name: p.unit for p in self.parameters}

    def Ridge(self):
        return dict.fromkeys(self.names, RIDGE)

    def InertiaBodies(self):
        return (self.target,)

    def _Joint(self, problem) -> int:
        return problem.model.JointBodies().index(self.target)


class GravityError(_BodyError):
    """The URDF's static mass model of a body is wrong: a change of its mass and
    first moment m·c (in the body frame), fitted on the effort gravity needs
    (pinocchio's regressor at zero velocity and acceleration), what the posture
    cannot see held at the URDF's value (`RIDGE`), within bounds that keep it
    the URDF's body (`Bounds`). It enters the diagram as the body's mass and
    centre of mass in the Context, its rotational inertia about the centre of
    mass kept as the URDF has it, so any positive mass is a physical body
    (pseudo-inertia positive semidefinite).

    Gravity alone, not the full `InertialError`: on the KUKA LWR4+ recordings a
    fit of all ten parameters through the measured accelerations doubles the
    held-out error on most joints (it fits the accelerations' noise), while the
    gravity share carries over to a new trajectory; the dynamic share of the
    same change moves the held-out errors by a few points (README)."""

    name = "gravity_error"
    names = GRAVITY_NAMES
    parameters = (Parameter("mass", "kg", -np.inf, np.inf, linear=True),
                  *(Parameter(n, "kg·m", -np.inf, np.inf, linear=True)
                    for n in GRAVITY_NAMES[1:]))
    signature = "position_range"
    exposed_by = "position"

    def Columns(self, problem, values, motion):
        j = self._Joint(problem)
        static = type(motion)(motion.q, np.zeros_like(motion.v), np.zeros_like(motion.a))
        return problem.model.Regressor(static)[:, :, 10 * j:10 * j + 4]

    def Bounds(self, problem):
        """The mass within −50 %…+100 % of the URDF's, each first moment within
        the URDF's mass times the body's size (its radius of gyration, at least
        5 cm): a body that is still the URDF's body, not one 30 m long."""
        scale = _Scales(problem.model.JointInertia(self.target))
        mass, moment = scale[0], scale[1]
        return {"mass": (-MASS_CHANGE[0] * mass, MASS_CHANGE[1] * mass),
                **{n: (-moment, moment) for n in GRAVITY_NAMES[1:]}}

    def Insert(self, parts):
        body = parts.plant.GetBodyByName(self.target)

        def Set(context, values):  # the URDF's mass and first moment plus the change
            nominal = body.default_spatial_inertia()
            com = nominal.get_com()
            central = nominal.Shift(com).CalcRotationalInertia()
            mass = nominal.get_mass() + values["mass"]
            if not mass > 0.0:
                raise ScenarioError(
                    f"effects: gravity_error on {self.target}: parameters.mass "
                    f"{values['mass']:g} kg leaves the body {mass:g} kg (the URDF's "
                    f"{nominal.get_mass():g} kg); a body's mass must stay positive")
            h = nominal.get_mass() * com + np.array(
                [values[n] for n in GRAVITY_NAMES[1:]])
            body.SetSpatialInertiaInBodyFrame(context, SpatialInertia.MakeFromCentralInertia(
                mass, h / mass, central))
        return ContextSetter(parts.plant, Set)


INERTIAL_NAMES = ("mass", "first_moment_x", "first_moment_y", "first_moment_z",
                  "inertia_xx", "inertia_xy", "inertia_yy", "inertia_xz",
                  "inertia_yz", "inertia_zz")
UNSEEN = 1e-3  # singular value, of the largest, under which the motion sees nothing
KEPT = 0.8  # of the fitted effort change a physical body must keep to be named


class InertialError(_BodyError):
    """The URDF's mass model of a body is wrong: a change of its ten inertial
    parameters (mass; first moment m·c; rotational inertia about the body frame's
    origin), in the body's frame, linear in the joint torque regressor. What the
    motion cannot see is held at the URDF's value (a ridge, `RIDGE`), then
    completed so that the body is physical (`Physical`: its pseudo-inertia
    positive semidefinite, so no negative mass, no inertia breaking the triangle
    inequalities); a correction no physical body comes close to is not named
    (`Unresolved`). Written here rather than taken from an identification
    library: the fit is the gap workflow's own linear one, and the consistency a
    small SLSQP on the 4×4 pseudo-inertia after it; `MassModelError` instead
    holds every body physical in the fit itself (a semidefinite program)."""

    name = "inertial_error"
    names = INERTIAL_NAMES
    parameters = tuple(
        Parameter(n, "kg" if n == "mass" else "kg·m" if n.startswith("first")
                  else "kg·m²", -np.inf, np.inf, linear=True) for n in INERTIAL_NAMES)
    signature = "high_acceleration"
    exposed_by = "acceleration"

    def Columns(self, problem, values, motion):
        j = self._Joint(problem)
        return problem.model.Regressor(motion)[:, :, 10 * j:10 * j + 10]

    def Unresolved(self, problem, values):
        physical = self.Physical(problem, values)
        if physical is None:
            return (f"no physical {self.target} comes within {KEPT:.0%} of the "
                    "effort change the motion shows")
        return None

    def Physical(self, problem, values, rows=None):
        """A physical body (pseudo-inertia positive semidefinite) for `values`:
        first by moving what the motion cannot see (directions of the body's
        regressor columns on `rows`, default the problem's, with singular values
        under `UNSEEN` of the largest) as little as possible relative to the
        body's size, which leaves the predicted effort unchanged; failing that,
        the physical body whose effort on the data is closest to the fit's, if it
        keeps `KEPT` of the effort change (the selection scored the unconstrained
        fit; the reported errors are the physical body's). None otherwise. SLSQP
        both times."""
        from scipy.optimize import minimize

        nominal = problem.model.JointInertia(self.target)
        change = np.array([values[n] for n in INERTIAL_NAMES])
        rows = problem.rows if rows is None else rows
        columns = self.Columns(problem, values, problem.Subset(rows))
        _, singular, vt = np.linalg.svd(columns.reshape(-1, 10), full_matrices=False)
        unseen = vt[singular < UNSEEN * singular[0]].T  # (10, k)
        scale = _Scales(nominal)

        def Lowest(z):
            theta = nominal + change + (unseen @ z if unseen.size else 0.0)
            return float(np.min(np.linalg.eigvalsh(PseudoInertia(theta))))

        # A strictly physical body is asked for (margin) and one within round-off
        # of the boundary accepted (floor), in units of the pseudo-inertia's size.
        size = float(scale[-1])
        floor, margin = -1e-6 * size, 1e-4 * size
        if Lowest(np.zeros(unseen.shape[1])) >= floor and IsBody(nominal + change):
            return dict(values)
        if not unseen.size:
            return None
        weights = (unseen / scale[:, None]).T @ (unseen / scale[:, None])
        found = minimize(lambda z: float(z @ weights @ z), np.zeros(unseen.shape[1]),
                         method="SLSQP", constraints=[dict(
                             type="ineq", fun=lambda z: Lowest(z) - margin)],
                         options=dict(maxiter=200, ftol=1e-12))
        if Lowest(found.x) >= floor and IsBody(nominal + change + unseen @ found.x):
            completed = change + unseen @ found.x
            return {n: float(v) for n, v in zip(INERTIAL_NAMES, completed)}
        # No completion of what the motion cannot see will do: the physical body
        # whose effort on the data is closest to the fit's, if it keeps `KEPT`
        # of the effort change the fit makes.
        # The fit's effort change A·change lies in A's range, so the distance of
        # A·d from it is that of R·d from R·change (A = QR): a 10 × 10 product per
        # evaluation instead of one over every row.
        R = np.linalg.qr(columns.reshape(-1, 10), mode="r")
        fitted = R @ change
        start = change

        def Cost(d):
            return float(np.sum((R @ d - fitted) ** 2)
                         + 1e-9 * np.sum(((d - change) / scale) ** 2))

        found = minimize(Cost, start, method="SLSQP", constraints=[dict(
            type="ineq", fun=lambda d: float(np.min(np.linalg.eigvalsh(
                PseudoInertia(nominal + d)))) - margin)],
            options=dict(maxiter=300, ftol=1e-14))
        physical = float(np.min(np.linalg.eigvalsh(PseudoInertia(nominal + found.x))))
        lost = np.linalg.norm(R @ found.x - fitted) / max(np.linalg.norm(fitted), 1e-300)
        if physical < floor or lost > 1.0 - KEPT or not IsBody(nominal + found.x):
            return None
        return {n: float(v) for n, v in zip(INERTIAL_NAMES, found.x)}

    def Insert(self, parts):
        body = parts.plant.GetBodyByName(self.target)
        return ContextSetter(parts.plant, lambda context, values: _SetChange(
            body, context, [values[n] for n in INERTIAL_NAMES]))


PULL = 0.01
"""`MassModelError`'s pull towards the URDF: a change as large as the body
itself (its mass; mass × size; mass × size²) costs as much as 1 % more RMS
error, in each joint's spread."""


class MassModelError(Effect):
    """The URDF's mass model of the arm is wrong on every joint body at once: a
    change of each body's ten inertial parameters (`INERTIAL_NAMES`, in its
    joint's frame), the target naming the bodies (comma-separated) and each
    parameter `<body>.<name>`. Fitted in one least squares with every body's
    pseudo-inertia held positive semidefinite (a linear matrix inequality,
    Wensing et al. 2017; solved by Drake's Clarabel, `optimisation.gap.fit`), so
    every body it names is physical, and pulled towards the URDF's values in
    units of each body's size (`PULL`), which holds what the motion cannot see.
    What one body's `gravity_error` or `inertial_error` cannot carry: a
    correction spread over links that the log cannot split between them,
    FloBaRoID's kind of identification."""

    name = "mass_model_error"
    stage = "load"
    target_kind = "bodies"
    signature = "high_acceleration"
    exposed_by = "acceleration"

    def __init__(self, target: str):
        super().__init__(target)
        self.bodies = tuple(target.split(","))
        self.parameters = self.ParametersOf(target)

    @classmethod
    def ParametersOf(cls, target: str) -> tuple:
        return tuple(Parameter(f"{body}.{p.name}", p.unit, -np.inf, np.inf, linear=True)
                     for body in target.split(",") for p in InertialError.parameters)

    @classmethod
    def Targets(cls, problem):
        bodies = problem.model.JointBodies()
        return [",".join(bodies)] if len(bodies) > 1 else []

    def Units(self, problem):
        return {p.name: p.unit for p in self.parameters}

    def InertiaBodies(self):
        return self.bodies

    def _Joints(self, problem) -> list[int]:
        bodies = problem.model.JointBodies()
        return [bodies.index(body) for body in self.bodies]

    def Columns(self, problem, values, motion):
        regressor = problem.model.Regressor(motion)
        return np.concatenate([regressor[:, :, 10 * j:10 * j + 10]
                               for j in self._Joints(problem)], axis=2)

    def Pull(self, problem):
        return {p.name: float(scale) / PULL for p, scale in zip(
            self.parameters, np.concatenate([_Scales(problem.model.JointInertia(b))
                                             for b in self.bodies]))}

    def Cones(self, problem):
        unit = np.eye(10)
        cones = []
        for i, body in enumerate(self.bodies):
            cones.append((PseudoInertia(problem.model.JointInertia(body)),
                          {10 * i + k: PseudoInertia(unit[k]) for k in range(10)}))
        return cones

    def Describe(self, problem, values):
        """Per body: its mass and centre of mass, the URDF's → fitted."""
        out = {}
        for body in self.bodies:
            nominal = problem.model.JointInertia(body)
            fitted = nominal + np.array([values[f"{body}.{n}"] for n in INERTIAL_NAMES])
            com = [theta[1:4] / max(theta[0], 1e-12) for theta in (nominal, fitted)]
            out[body] = (f"mass {nominal[0]:.3f} → {fitted[0]:.3f} kg, centre of mass "
                         + " → ".join("(" + ", ".join(f"{100 * x:.1f}" for x in c) + ")"
                                      for c in com) + " cm")
        return out

    def Insert(self, parts):
        plant = parts.plant
        bodies = [plant.GetBodyByName(body) for body in self.bodies]

        def Set(context, values):
            for body in bodies:
                _SetChange(body, context,
                           [values[f"{body.name()}.{n}"] for n in INERTIAL_NAMES],
                           "mass_model_error")
        return ContextSetter(plant, Set)


MASS_SCALE_CHANGE = (-0.5, 1.0)  # the whole model at most halved or doubled


class MassScale(Effect):
    """The URDF's whole mass model is off by one factor, 1 + `change`: every
    body's mass and inertia and every rotor's reflected inertia (a drawing's
    material density, or a model of another size), the effort it needs
    (1 + change)·τ_URDF(q, q̇, q̈) with gravity's. No motion of the robot can
    tell it from a torque constant shared by the drives (`effort_scale`, k =
    1 / (1 + change)): both are reported, as ambiguous (`indistinguishable_from`),
    and `gap design` separates them with a known mass fixed to the robot
    (the scenario's `design_mass`), which the one scales and the other does not.
    Tried where two joints or more are compared, as `effort_scale` is."""

    name = "mass_scale"
    stage = "load"
    target_kind = "bodies"
    parameters = (Parameter("change", "1", *MASS_SCALE_CHANGE, linear=True),)
    signature = "high_effort"
    exposed_by = "effort"
    indistinguishable_from = ("effort_scale",)

    def __init__(self, target: str):
        super().__init__(target)
        self.bodies = tuple(target.split(","))

    @classmethod
    def Targets(cls, problem):
        bodies = problem.model.JointBodies()
        return [",".join(bodies)] if len(problem.compared) > 1 else []

    def Units(self, problem):
        return {"change": "1"}

    def InertiaBodies(self):
        return self.bodies

    def Columns(self, problem, values, motion):
        return problem.model.Effort(motion)[:, :, None]

    def Insert(self, parts):
        from pydrake.multibody.tree import BodyIndex
        plant = parts.plant
        bodies = [plant.get_body(BodyIndex(i)) for i in range(1, plant.num_bodies())]
        bodies = [b for b in bodies if b.model_instance() == parts.model_instance
                  and b.name() not in parts.payloads]
        actuators = [plant.get_joint_actuator(i) for i in plant.GetJointActuatorIndices()]

        def Set(context, values):
            factor = 1.0 + values["change"]
            if not factor > 0.0:
                raise ScenarioError(f"effects: mass_scale change {values['change']:g} "
                                    "leaves no mass (it must be > -1)")
            for body in bodies:
                nominal = body.default_spatial_inertia()
                body.SetSpatialInertiaInBodyFrame(context, SpatialInertia(
                    factor * nominal.get_mass(), nominal.get_com(),
                    nominal.get_unit_inertia(), skip_validity_check=True))
            for actuator in actuators:
                actuator.SetRotorInertia(context, factor * actuator.default_rotor_inertia())
        return ContextSetter(plant, Set)


def ChangedInertia(nominal, change) -> SpatialInertia:
    """The spatial inertia (body frame) of a body whose URDF inertia is `nominal`
    (a SpatialInertia) changed by `change` (`INERTIAL_NAMES`' ten).

    Raises:
        ScenarioError: the body this makes cannot exist (a mass not positive, or
            a rotational inertia breaking the triangle inequalities: Drake's
            `IsPhysicallyValid`), naming its mass and principal moments.
    """
    m = nominal.get_mass()
    h = m * nominal.get_com()
    G = nominal.CalcRotationalInertia().CopyToFullMatrix3()
    d = np.asarray(change, float)
    dI = np.array([[d[4], d[5], d[7]], [d[5], d[6], d[8]], [d[7], d[8], d[9]]])
    mass = m + d[0]
    if not mass > 0.0:
        raise ScenarioError(f"a mass of {mass:.4g} kg (the URDF's {m:.4g} kg "
                            f"{d[0]:+.4g}): a body's mass must be positive")
    about_origin = (G + dI) / mass
    inertia = SpatialInertia(mass, (h + d[1:4]) / mass, UnitInertia(
        about_origin[0, 0], about_origin[1, 1], about_origin[2, 2],
        about_origin[0, 1], about_origin[0, 2], about_origin[1, 2]), skip_validity_check=True)
    if not inertia.IsPhysicallyValid():
        com = inertia.get_com()
        central = inertia.Shift(com).CalcRotationalInertia().CopyToFullMatrix3()
        moments = np.linalg.eigvalsh(central)
        raise ScenarioError(
            f"mass {mass:.4g} kg with principal moments about its centre of mass "
            f"{', '.join(f'{x:.4g}' for x in moments)} kg·m², which no body has "
            "(none may be negative, nor larger than the other two together)")
    return inertia


def _SetChange(body, context, change, effect="inertial_error"):
    """Sets `body`'s spatial inertia in `context` to the URDF's plus `change`
    (`INERTIAL_NAMES`' ten, in the body frame); refuses a body that cannot exist
    (`ChangedInertia`), naming the effect and the body."""
    try:
        inertia = ChangedInertia(body.default_spatial_inertia(), change)
    except ScenarioError as e:
        raise ScenarioError(f"effects: {effect} on {body.name()} leaves it a body "
                            f"that cannot exist: {e}") from None
    body.SetSpatialInertiaInBodyFrame(context, inertia)


def _Scales(nominal) -> np.ndarray:
    """Sizes of the ten parameters of a body (kg, kg·m, kg·m²), from its mass and
    its extent (at least 5 cm)."""
    mass = max(float(nominal[0]), 1e-3)
    inertia = np.trace(PseudoInertia(nominal)[:3, :3])  # ½tr(I) per axis summed
    length = max(np.sqrt(max(inertia, 0.0) / mass), 0.05)
    return np.array([mass, *[mass * length] * 3, *[mass * length ** 2] * 6])


def IsBody(parameters) -> bool:
    """Whether ten inertial parameters (about the frame's origin) are a body
    Drake accepts (`SpatialInertia.IsPhysicallyValid`)."""
    m, h = float(parameters[0]), np.asarray(parameters[1:4], float)
    if not m > 0.0:
        return False
    xx, xy, yy, xz, yz, zz = np.asarray(parameters[4:10], float) / m
    return SpatialInertia(m, h / m, UnitInertia(xx, yy, zz, xy, xz, yz),
                          skip_validity_check=True).IsPhysicallyValid()


def PseudoInertia(parameters) -> np.ndarray:
    """The 4×4 pseudo-inertia [[½tr(I)·1 − I, h], [hᵀ, m]] of ten inertial
    parameters (Wensing et al. 2017): positive semidefinite exactly when the
    body is physical."""
    m, h = parameters[0], np.asarray(parameters[1:4])
    xx, xy, yy, xz, yz, zz = parameters[4:10]
    inertia = np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])
    out = np.zeros((4, 4))
    out[:3, :3] = 0.5 * np.trace(inertia) * np.eye(3) - inertia
    out[:3, 3] = out[3, :3] = h
    out[3, 3] = m
    return out
