"""What every effect of the library is (DESIGN.md rule 4).

An effect has a name, a target (a joint, a body or a measured signal), bounded
parameters with units, the operating condition whose residual suggests it, and two
ways in:

- into the inverse model of the gap workflow (`optimisation.gap.inverse`), at one
  of three stages: `motion` (it changes the motion the dynamics see: a position
  bias, a gear's play or compliance), `load` (it adds effort linear in its linear
  parameters: friction, offsets, a payload) or `command` (it changes the commanded
  effort on its way to the joint: delay, lag, saturation);
- into a Drake diagram (`diagrams.joint.joint_loop`): `ModifyPlant` before the plant is
  finalised (a payload body, a rotor), `Insert` after (a block or a plant
  parameter), returning a handle whose `Set(context, values)` changes the effect's
  parameters in a Context, so one built diagram serves every trial.

The same classes generate test data with a hidden effect and repair a model.
"""

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from drakeloop.urdf import UnitsOf


@dataclass(frozen=True)
class Parameter:
    """A bounded effect parameter. `unit` may contain {e} (effort: N or N·m) and
    {p} (position: m or rad), resolved for the target joint."""

    name: str
    unit: str
    lower: float
    upper: float
    linear: bool = False
    log_scale: bool = False
    default: float | None = None  # a value configs may leave out (None: required)
    grid: int = 12  # points of a nonlinear parameter in the effect's starting grid


def Unit(template: str, joint_type: str) -> str:
    units = UnitsOf(joint_type)
    return template.format(e=units.effort, p=units.position)


class Effect:
    """Base class; subclasses set the class variables and the hooks they need."""

    name: ClassVar[str]
    stage: ClassVar[str]  # "motion" | "load" | "command"
    # "joint" | "joints" (comma-separated) | "body" | "bodies" | "position"
    target_kind: ClassVar[str] = "joint"
    parameters: ClassVar[tuple[Parameter, ...]]
    signature: ClassVar[str]  # the operating condition that exposes it
    exposed_by: ClassVar[str]  # variable to plot the residual against
    description: ClassVar[str] = ""
    # Load columns that are not smooth in the filtered motion (dry friction's
    # sign): the gap's inverse model low-passes them like the measured effort.
    filtered_columns: ClassVar[bool] = False
    # Effects no motion of the robot can tell from this one (they predict the
    # same efforts for every motion, not only this log's): where one is named,
    # the others are reported as ambiguous with it, and `gap design` needs
    # another experiment than an excitation to separate them.
    indistinguishable_from: ClassVar[tuple[str, ...]] = ()

    def __init__(self, target: str):
        self.target = target

    @property
    def key(self) -> str:
        return f"{self.name}@{self.target}"

    @classmethod
    def ParametersOf(cls, target: str) -> tuple[Parameter, ...]:
        """The parameters of the effect on `target` (default: the class's; an
        effect on several bodies has some per body)."""
        return cls.parameters

    @property
    def linear_names(self) -> list[str]:
        return [p.name for p in self.parameters if p.linear]

    @property
    def nonlinear_names(self) -> list[str]:
        return [p.name for p in self.parameters if not p.linear]

    @classmethod
    def Targets(cls, problem) -> list[str]:
        """The targets this effect can take in `problem` (default: compared joints)."""
        return [problem.joints[j] for j in problem.compared]

    def JointIndex(self, problem) -> int:
        return problem.joints.index(self.target)

    def JointIndices(self, problem) -> list[int]:
        """The joints the effect acts on (default its one)."""
        return [self.JointIndex(problem)]

    def Bounds(self, problem) -> dict[str, tuple[float, float]]:
        """Bounds per parameter; subclasses scale some by the data."""
        return {p.name: (p.lower, p.upper) for p in self.parameters}

    def Grid(self, problem) -> list[dict[str, float]]:
        """Starting points for the nonlinear parameters (a coarse grid)."""
        names = self.nonlinear_names
        if not names:
            return [{}]
        bounds = self.Bounds(problem)
        axes = []
        for p in self.parameters:
            if p.linear:
                continue
            lo, hi = bounds[p.name]
            axes.append(np.geomspace(lo, hi, p.grid) if p.log_scale
                        else np.linspace(lo, hi, p.grid))
        mesh = np.meshgrid(*axes, indexing="ij")
        return [dict(zip(names, point)) for point in
                np.stack([m.ravel() for m in mesh], axis=1)]

    def Units(self, problem) -> dict[str, str]:
        joint_type = problem.JointType(self.target) \
            if self.target_kind not in ("body", "bodies") \
            else "revolute"
        return {p.name: Unit(p.unit, joint_type) for p in self.parameters}

    def Ridge(self) -> dict[str, float]:
        """Linear parameters pulled towards 0 where the data barely sees them:
        name → weight relative to the column's norm (default none)."""
        return {}

    def Pull(self, problem) -> dict[str, float]:
        """Linear parameters pulled towards 0 by (β/σ)² per residual entry, so
        that a change of σ costs as much as a relative RMS error of 1 (in each
        joint's spread): name → σ (default none)."""
        return {}

    def InertiaBodies(self) -> tuple[str, ...]:
        """Bodies whose spatial inertia the effect sets in the Context, from the
        URDF's: two such effects on one body are not one model (the later would
        overwrite the earlier in the diagram, and only one of them holds the body
        physical in the fit), so a structure or a scenario has at most one per
        body (default none)."""
        return ()

    def Cones(self, problem) -> list[tuple[np.ndarray, dict[int, np.ndarray]]]:
        """Linear matrix inequalities on the linear parameters β (in the order
        of `linear_names`): (F0, {k: F_k}) each, F0 + Σ β_k·F_k ⪰ 0 (default
        none)."""
        return []

    def Physical(self, problem, values, rows=None) -> dict | None:
        """`values` as a physical effect that predicts the same on the data
        (default: as they are)."""
        return values

    def Describe(self, problem, values) -> dict[str, str]:
        """What `values` make, in words, per part (an effect of many
        parameters: an arm's bodies, URDF → fitted), for the report and the
        summary in place of the parameters one by one; default none."""
        return {}

    def Unresolved(self, problem, values) -> str | None:
        """Why `values` cannot be told from the log (a delay under one sample), or
        None (default)."""
        return None

    # Inverse-model hooks (arrays are (N, n): samples × model joints).
    def Motion(self, problem, values, motion):
        return motion

    def Columns(self, problem, values, motion) -> np.ndarray:
        """(N, n, k) effort per unit of each linear parameter."""
        return np.zeros((len(motion.q), len(problem.joints), 0))

    def Command(self, problem, values, effort):
        return effort

    # Diagram hooks.
    def ModifyPlant(self, parts):
        pass

    def Insert(self, parts):
        raise NotImplementedError(f"{self.name} cannot enter a diagram")


class ContextSetter:
    """The handle `Insert` returns: `Set(root_context, values)` calls
    `set(context, values)` with `system`'s own Context in `root_context`."""

    def __init__(self, system, set):
        self._system = system
        self._set = set

    def Set(self, root_context, values):
        self._set(self._system.GetMyMutableContextFromRoot(root_context), values)


def JointColumn(problem, joint_index: int, values: np.ndarray) -> np.ndarray:
    """(N, n, 1) with `values` (N,) in the joint's column, zeros elsewhere."""
    out = np.zeros((len(values), len(problem.joints), 1))
    out[:, joint_index, 0] = values
    return out
