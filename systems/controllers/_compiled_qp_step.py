"""The operational-space QP controller's step, compiled: pinocchio's terms, the
QP's assembly and the warm-started proxsuite solve in one C++ call
(`operational_space_qp_step.cpp`, `operational_space_qp_terms.cpp`).

Ours because neither library has it and the Python step is measurably too slow:
through pinocchio's and proxsuite's Python bindings the step cost twice the bare
solve it contains (`benchmarks/qp_controller_cost.py`), the issue's target 1.5×.
The assembly is not written twice: casadi generates its C from the function the
controller traces from its own Python (`_traced.TracedFunction`).

Built with the system's C++ compiler (`CXX`, default g++) against the headers
and libraries the pin and proxsuite wheels ship (Eigen from casadi's), once per
machine for the C++ part (40 s on 2 cores) and once per controller configuration
for the generated C (a second), cached as `compiled_function.Build` says.
"""

import ctypes
import functools
from pathlib import Path

import numpy as np

from drakeloop.systems.compiled_function import GeneratedLibrary
from drakeloop.systems.pinocchio_native import PinocchioLibrary, RobotDescription

SOURCES = (Path(__file__).with_name("operational_space_qp_terms.cpp"),
           Path(__file__).with_name("operational_space_qp_step.cpp"))


@functools.cache
def _StepLibrary() -> ctypes.CDLL:
    import proxsuite
    library = ctypes.CDLL(str(PinocchioLibrary(
        "operational_space_qp_step", SOURCES, f"proxsuite {proxsuite.__version__}")))
    library.drakeloop_qp_step_create.restype = ctypes.c_void_p
    library.drakeloop_qp_step_create.argtypes = [
        ctypes.c_void_p, ctypes.c_void_p, ctypes.c_int, ctypes.c_void_p,
        ctypes.c_longlong, ctypes.c_longlong, ctypes.c_void_p, ctypes.c_longlong,
        ctypes.c_void_p]
    library.drakeloop_qp_step_run.restype = ctypes.c_int
    library.drakeloop_qp_step_run.argtypes = [ctypes.c_void_p]
    library.drakeloop_qp_step_error.restype = ctypes.c_char_p
    return library


_REVOLUTE = {"JointModelRX", "JointModelRY", "JointModelRZ", "JointModelRevoluteUnaligned"}


def StepDescription(model, frame: int) -> np.ndarray:
    """What the step's C++ builds its robot from: `RobotDescription`, then the
    task frame's joint and placement (`operational_space_qp_terms.hpp`).

    Raises:
        ValueError: a joint other than a revolute one (the step is tested on
            revolute arms only).
    """
    for i in range(1, model.njoints):
        if model.joints[i].shortname() not in _REVOLUTE:
            raise ValueError(f"joint {model.names[i]!r}: the compiled QP step builds "
                             f"revolute joints, not {model.joints[i].shortname()}; "
                             "pass compiled=False")
    task = model.frames[frame]
    return np.array([*RobotDescription(model), task.parentJoint,
                     *task.placement.rotation.ravel(), *task.placement.translation],
                    dtype=float)


class CompiledQpStep:
    """The compiled step of one controller.

    Args:
        model: the robot's pinocchio Model.
        frame: the task frame's index.
        H: (nz, nz), the QP's constant Hessian.
        max_iterations: of proxsuite.
        assemble: the controller's `TracedFunction` (inputs crba, h, J, drift,
            q, v first, the assembly's five results).
        effort_limit: where τ's bound starts in the traced function's inputs.

    The caller writes q, v and the rest of the traced function's arguments;
    the step writes crba, h, J, drift there. `Run` returns whether the QP was
    solved with a finite solution; then `solve_time` (µs), and views `x`
    (z = [q̈; τ; s]), `torque` (τ clipped to its bound) and `task_acceleration`
    (J q̈ + J̇q̇, [a; ω̇] in W).
    Like Drake's Python systems, it is never freed (DESIGN.md).
    """

    def __init__(self, model, frame: int, H, max_iterations: int, assemble,
                 effort_limit: int):
        description = StepDescription(model, frame)  # refused before any build
        function = assemble.function
        self._assembly, sizes = GeneratedLibrary(function)
        if sizes[:2] != [1, 5]:
            raise ValueError(f"{function.name()}: the step passes 1 argument and 5 "
                             f"results, the generated code wants "
                             f"{sizes[0]} and {sizes[1]}")
        self._library = _StepLibrary()
        self._inputs = assemble.inputs
        nz = H.shape[0]
        n = (nz - 6) // 2
        self._outputs = np.zeros(4 + nz + n + 6)
        self._H = np.ascontiguousarray(H, dtype=float)
        self._step = self._library.drakeloop_qp_step_create(
            description.ctypes.data, self._H.ctypes.data, max_iterations,
            ctypes.cast(getattr(self._assembly, function.name()), ctypes.c_void_p),
            sizes[2], sizes[3], self._inputs.ctypes.data, effort_limit,
            self._outputs.ctypes.data)
        if not self._step:
            raise RuntimeError("the compiled QP step could not be made: "
                               + self._library.drakeloop_qp_step_error().decode())
        self._run = self._library.drakeloop_qp_step_run
        self.x = self._outputs[4:4 + nz]
        self.torque = self._outputs[4 + nz:4 + nz + n]
        self.task_acceleration = self._outputs[4 + nz + n:]

    def Run(self) -> bool:
        """One step; True if it solved the QP (see the class)."""
        code = self._run(self._step)
        if code < 0:
            raise RuntimeError("the compiled QP step failed: "
                               + self._library.drakeloop_qp_step_error().decode())
        return code == 0

    @property
    def solve_time(self) -> float:
        return float(self._outputs[1])
