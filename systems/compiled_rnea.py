"""The inverse dynamics of many samples in one compiled call: pinocchio's RNEA
looped in C++ (`batch_rnea.cpp`).

Ours because pinocchio's Python `rnea` takes one sample a call, and the call
costs most of it: about 5 µs a sample on a 7-joint arm from Python, against
about 0.5 µs here. The gap workflow computes a whole log's effort again for each
trial value of an effect that changes the motion (an elasticity, a backlash, a
sensor bias), so this is most of its time on an arm. Needs a C++ compiler
(`compiled_function.Compiler`); built once per machine, as `PinocchioLibrary`
says.
"""

import ctypes
import functools
from pathlib import Path

import numpy as np

from drakeloop.systems.pinocchio_native import PinocchioLibrary, RobotDescription

SOURCE = Path(__file__).with_name("batch_rnea.cpp")


@functools.cache
def _Library() -> ctypes.CDLL:
    library = ctypes.CDLL(str(PinocchioLibrary("batch_rnea", (SOURCE,))))
    library.drakeloop_rnea_create.restype = ctypes.c_void_p
    library.drakeloop_rnea_create.argtypes = [ctypes.c_void_p]
    library.drakeloop_rnea_run.restype = None
    library.drakeloop_rnea_run.argtypes = [ctypes.c_void_p, ctypes.c_longlong] + [
        ctypes.c_void_p] * 4
    library.drakeloop_rnea_error.restype = ctypes.c_char_p
    return library


class CompiledRnea:
    """τ = RNEA(q, v, a) of a pin.Model of one-DoF joints (its numbers copied
    when made: a later change of the Model is not seen), for (N, n) arrays.
    Never freed, like Drake's Python systems (DESIGN.md).

    Raises:
        ValueError: a joint the C++ does not build (`RobotDescription`).
    """

    def __init__(self, model):
        description = np.array(RobotDescription(model), dtype=float)
        self._library = _Library()
        self._batch = self._library.drakeloop_rnea_create(description.ctypes.data)
        if not self._batch:
            raise RuntimeError("the compiled RNEA could not be made: "
                               + self._library.drakeloop_rnea_error().decode())
        self._n = model.nv

    def __call__(self, q, v, a) -> np.ndarray:
        q, v, a = (np.ascontiguousarray(x, dtype=float) for x in (q, v, a))
        if not q.shape == v.shape == a.shape == (len(q), self._n):
            raise ValueError(f"q, v, a must be (N, {self._n}), got {q.shape}, "
                             f"{v.shape}, {a.shape}")
        tau = np.empty_like(q)
        self._library.drakeloop_rnea_run(self._batch, len(q), q.ctypes.data,
                                         v.ctypes.data, a.ctypes.data, tau.ctypes.data)
        return tau
