"""Every joint body's gravity parameters with each joint's viscous and Coulomb
friction and offset, fitted at once by linear least squares: what the gap
workflow's `gravity_error`, `viscous_friction`, `coulomb_friction` and
`effort_offset` families can do together on an arm, the reference against
which the greedy selection of `RunGap` is judged in `gap_lwr4.py` and
`gap_panda.py`. Not the selection: nothing here is significant or named, and
the bounds of `GravityError` are not applied."""

import numpy as np

from drakeloop.effects.inertial import GRAVITY_NAMES, RIDGE


def JointColumns(problem, rows) -> np.ndarray:
    """(R, n, 4n + 3n): each joint body's gravity columns (mass and first moment,
    pinocchio's regressor at rest), then per joint q̇, sign(q̇) (low-passed like
    the effort) and 1."""
    motion = problem.Subset(rows)
    at_rest = type(motion)(motion.q, np.zeros_like(motion.v), np.zeros_like(motion.a))
    regressor = problem.model.Regressor(at_rest)
    n, k = regressor.shape[1], len(GRAVITY_NAMES)
    gravity = np.concatenate([regressor[:, :, 10 * b:10 * b + k] for b in range(n)], 2)
    v = problem.motion.v
    sign = problem.Smooth(np.stack([problem.Sign(v[:, j], j) for j in range(n)], 1))
    friction = np.zeros((len(rows), n, 3 * n))
    for j in range(n):
        friction[:, j, 3 * j:3 * j + 3] = np.stack(
            [v[rows, j], sign[rows, j], np.ones(len(rows))], 1)
    return np.concatenate([gravity, friction], 2)


def JointLeastSquares(fitted) -> np.ndarray:
    """The parameters of `JointColumns` fitted at once on `fitted` ((problem,
    rows) pairs) to the effort the nominal model misses, each joint scaled by
    its RMS effort, the gravity parameters pulled towards the URDF's by the
    library's `RIDGE` (relative to their columns' norms)."""
    columns = [JointColumns(p, r) for p, r in fitted]
    scale = np.sqrt(np.mean(np.concatenate([p.effort[r] for p, r in fitted]) ** 2, 0))
    A = np.concatenate([(c / scale[None, :, None]).reshape(-1, c.shape[2])
                        for c in columns])
    y = np.concatenate([((p.effort[r] - p.model.Effort(p.Subset(r))) / scale).ravel()
                        for p, r in fitted])
    gram = A.T @ A
    pull = np.zeros(len(gram))
    pull[:len(GRAVITY_NAMES) * len(scale)] = RIDGE
    return np.linalg.solve(gram + np.diag(pull * np.diag(gram) + 1e-12 * np.trace(gram)),
                           A.T @ y)


def JointRepaired(problem, rows, parameters) -> np.ndarray:
    """(R, n) the nominal model's effort at `rows` with `JointLeastSquares`'
    `parameters` added."""
    return problem.model.Effort(problem.Subset(rows)) + np.einsum(
        "njk,k->nj", JointColumns(problem, rows), parameters)


def JointFriction(parameters, joints: int, j: int, v) -> np.ndarray:
    """Joint j's viscous and Coulomb friction of `parameters` at velocities v."""
    viscous, coulomb, _ = parameters[len(GRAVITY_NAMES) * joints + 3 * j:][:3]
    return viscous * v + coulomb * np.sign(v)
