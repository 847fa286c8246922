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
machine for the C++ part (1.5 min on 2 cores) and once per controller configuration
for the generated C (a second), into a cache folder keyed by the sources' hash:
`DRAKELOOP_CACHE`, default ~/.cache/drakeloop.
"""

import ctypes
import fcntl
import functools
import hashlib
import os
import shutil
import subprocess
import tempfile
from pathlib import Path

import casadi
import numpy as np

SOURCES = [Path(__file__).with_name(f"operational_space_qp_{part}.cpp")
           for part in ("terms", "step")]  # pinocchio's half first: the longer
_DEFINES = ["-DPINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION", "-DBOOST_MPL_LIMIT_LIST_SIZE=30",
            "-DBOOST_MPL_LIMIT_VECTOR_SIZE=30", "-DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS",
            "-DBOOST_FUSION_INVOKE_MAX_ARITY=12"]  # pinocchio's CMake targets'


def CacheFolder() -> Path:
    return Path(os.environ.get("DRAKELOOP_CACHE", Path.home() / ".cache" / "drakeloop"))


def Compiler() -> str | None:
    """The C++ compiler's path, or None where there is none."""
    return shutil.which(os.environ.get("CXX", "g++"))


def _Prefix() -> Path:
    import pinocchio
    return Path(pinocchio.__file__).parents[4]  # <prefix>/lib/python3.x/site-packages


def _Build(name: str, sources: list[Path], compile: list[str],
           link: list[str] = (), versions: str = "") -> Path:
    """Compiles `sources` (in parallel, one process each) and links them into
    CacheFolder()/<name>-<hash>.so unless it is there (under a file lock, in a
    temporary folder, then renamed: concurrent callers build it once). The hash
    covers the sources, the headers beside them, the commands and `versions` (of
    the libraries linked)."""
    compiler = Compiler()
    if compiler is None:
        raise RuntimeError("no C++ compiler (CXX, default g++) to build the compiled "
                           "QP step; pass compiled=False to use the Python one")
    headers = sorted({h for s in sources for h in s.parent.glob("*.hpp")})
    texts = [f.read_text() for f in [*sources, *headers]]
    digest = hashlib.sha256("\0".join([compiler, *compile, *link, versions,
                                       *texts]).encode()
                            ).hexdigest()[:16]
    target = CacheFolder() / f"{name}-{digest}.so"
    if target.exists():
        return target
    target.parent.mkdir(parents=True, exist_ok=True)
    # One build at a time per target: a second process (a test worker beside the
    # first) waits for the first's build and loads it instead of compiling again.
    with open(target.with_suffix(".lock"), "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if not target.exists():
            _Compile(compiler, sources, compile, link, target)
    return target


def _Compile(compiler, sources, compile, link, target):
    with tempfile.TemporaryDirectory(dir=target.parent) as work:
        objects = [Path(work) / f"{i}.o" for i in range(len(sources))]
        jobs = [subprocess.Popen([compiler, *compile, "-c", str(source), "-o",
                                  str(obj)], stderr=subprocess.PIPE, text=True)
                for source, obj in zip(sources, objects)]
        errors = [(source, job.communicate()[1]) for source, job in zip(sources, jobs)
                  if job.wait() != 0]
        partial = Path(work) / target.name
        if not errors:
            run = subprocess.run([compiler, "-shared", *map(str, objects), "-o",
                                  str(partial), *link], capture_output=True, text=True)
            if run.returncode != 0:
                errors = [(target.name, run.stderr)]
        if errors:
            raise RuntimeError(f"building {target.name} failed:\n" + "\n".join(
                f"{source}:\n{text[-4000:]}" for source, text in errors))
        os.replace(partial, target)


@functools.cache
def _StepLibrary() -> ctypes.CDLL:
    import pinocchio
    import proxsuite
    prefix = _Prefix()
    lib = prefix / "lib"
    eigen = Path(casadi.__file__).parent / "include" / "eigen3"
    path = _Build("operational_space_qp_step", SOURCES, [
        "-O2", "-std=c++17", "-fPIC", f"-I{prefix / 'include'}", f"-I{eigen}",
        *_DEFINES], ["-Wl,-Bsymbolic", f"-L{lib}", "-lpinocchio_default",
                     "-lboost_serialization", f"-Wl,-rpath,{lib}"],
        f"pin {pinocchio.__version__}, proxsuite {proxsuite.__version__}, "
        f"casadi {casadi.__version__}")
    library = ctypes.CDLL(str(path))
    library.drakeloop_qp_step_create.restype = ctypes.c_void_p
    library.drakeloop_qp_step_create.argtypes = [
        ctypes.c_char_p, ctypes.c_int, ctypes.c_void_p, ctypes.c_int, ctypes.c_void_p,
        ctypes.c_longlong, ctypes.c_longlong, ctypes.c_void_p, ctypes.c_longlong,
        ctypes.c_void_p]
    library.drakeloop_qp_step_run.restype = ctypes.c_int
    library.drakeloop_qp_step_run.argtypes = [ctypes.c_void_p]
    library.drakeloop_qp_step_error.restype = ctypes.c_char_p
    return library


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
    solved with a finite solution; then `solve_time` (µs), and views `x` (z = [q̈; τ; s]), `torque` (τ
    clipped to its bound) and `task_acceleration` (J q̈ + J̇q̇, [a; ω̇] in W).
    Like Drake's Python systems, it is never freed (DESIGN.md).
    """

    def __init__(self, model, frame: int, H, max_iterations: int, assemble,
                 effort_limit: int):
        function = assemble.function
        with tempfile.TemporaryDirectory() as work:
            generator = casadi.CodeGenerator(f"{function.name()}.c")
            generator.add(function)
            generator.generate(work + "/")
            code = Path(work) / f"{function.name()}.c"
            self._assembly = ctypes.CDLL(str(_Build(function.name(), [code], [
                "-x", "c", "-O1", "-fPIC"])))
        sizes = [ctypes.c_longlong() for _ in range(4)]  # arg, res, iw, w
        getattr(self._assembly, f"{function.name()}_work")(*map(ctypes.byref, sizes))
        if (sizes[0].value, sizes[1].value) != (1, 5):
            raise ValueError(f"{function.name()}: the step passes 1 argument and 5 "
                             f"results, the generated code wants "
                             f"{sizes[0].value} and {sizes[1].value}")
        self._library = _StepLibrary()
        self._inputs = assemble.inputs
        nz = H.shape[0]
        n = (nz - 6) // 2
        self._outputs = np.zeros(4 + nz + n + 6)
        self._H = np.ascontiguousarray(H, dtype=float)
        self._step = self._library.drakeloop_qp_step_create(
            model.saveToString().encode(), frame, self._H.ctypes.data, max_iterations,
            ctypes.cast(getattr(self._assembly, function.name()), ctypes.c_void_p),
            sizes[2].value, sizes[3].value, self._inputs.ctypes.data, effort_limit,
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
