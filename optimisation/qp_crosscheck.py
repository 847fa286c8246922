"""Offline cross-check of a control QP against other solvers through qpsolvers.

In the loop the controllers call proxsuite directly (qpsolvers adds 3–6× overhead
on the same solver, DESIGN.md); offline, the same problem goes to any back end
qpsolvers has here (proxqp, clarabel, osqp) to check that they agree.
"""

import numpy as np
import scipy.sparse as sparse

SOLVERS = ("proxqp", "clarabel", "osqp")


def SolveWith(problem: dict, solver: str) -> np.ndarray:
    """Solves min ½zᵀHz + gᵀz s.t. Az = b, l_box ≤ z ≤ u_box (a `Problem` dict)
    with `solver`; bounds at ±1e9 or beyond are passed as infinite.

    Raises:
        RuntimeError: the solver found no solution.
    """
    import qpsolvers
    if solver not in qpsolvers.available_solvers:
        raise RuntimeError(f"qpsolvers has no '{solver}' here; it has "
                           f"{qpsolvers.available_solvers}")
    lower = np.where(problem["l_box"] <= -1e9, -np.inf, problem["l_box"])
    upper = np.where(problem["u_box"] >= 1e9, np.inf, problem["u_box"])
    options = dict(eps_abs=1e-9, eps_rel=1e-9) if solver == "osqp" else {}
    z = qpsolvers.solve_qp(sparse.csc_matrix(problem["H"]), problem["g"],
                           A=sparse.csc_matrix(problem["A"]), b=problem["b"],
                           lb=lower, ub=upper, solver=solver, **options)
    if z is None:
        raise RuntimeError(f"{solver}: no solution")
    return z


def CrossCheck(problem: dict, solvers=SOLVERS) -> dict[str, np.ndarray]:
    """The solution of every solver in `solvers`, by name."""
    return {name: SolveWith(problem, name) for name in solvers}
