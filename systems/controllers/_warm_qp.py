"""A proxsuite dense QP that the controllers solve every step, warm-started.

The first `Solve` initialises it; later ones update the problem and start from the
previous result. Its solver is released before the interpreter exits: Drake never
frees Python LeafSystems (DESIGN.md), so a solver held by one would outlive the
interpreter and nanobind would report it as a leak.
"""

import atexit
import weakref

import proxsuite

_ALL = weakref.WeakSet()


class WarmStartedQp:
    """min ½zᵀHz + gᵀz s.t. Az = b, l_box ≤ z ≤ u_box over `n` variables with
    `n_eq` equalities (problems as keyword dicts: H, g, A, b, l_box, u_box)."""

    def __init__(self, n: int, n_eq: int, *, max_iterations=None, timings=False):
        self._shape = (n, n_eq)
        self._max_iterations, self._timings = max_iterations, timings
        self._qp = None
        _ALL.add(self)

    def Solve(self, problem: dict, changed: dict | None = None):
        """Solves `problem`; returns proxsuite's results (x, info). `changed`:
        the entries of `problem` that may differ from the previous call's, the
        only ones given to proxsuite's update (default: all)."""
        if self._qp is None:
            self._qp = proxsuite.proxqp.dense.QP(*self._shape, 0, True)
            if self._max_iterations is not None:
                self._qp.settings.max_iter = self._max_iterations
            self._qp.settings.compute_timings = self._timings
            self._qp.init(**problem)
            self._qp.solve()
            # only now: warm-starting before a first result crashes proxsuite 0.8
            self._qp.settings.initial_guess = \
                proxsuite.proxqp.InitialGuess.WARM_START_WITH_PREVIOUS_RESULT
        else:
            self._qp.update(**(problem if changed is None else changed))
            self._qp.solve()
        return self._qp.results


@atexit.register
def _Release():
    for solver in list(_ALL):
        solver._qp = None
