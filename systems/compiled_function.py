"""Compiling C and C++ for the systems' hot paths: one build per machine and
source, cached, and the C casadi generates from a Function.

Built with the system's C++ compiler (`CXX`, default g++) into a cache folder
keyed by the sources' hash: `DRAKELOOP_CACHE`, default ~/.cache/drakeloop.
"""

import ctypes
import fcntl
import hashlib
import os
import shutil
import subprocess
import tempfile
from pathlib import Path

import casadi


def CacheFolder() -> Path:
    return Path(os.environ.get("DRAKELOOP_CACHE", Path.home() / ".cache" / "drakeloop"))


def Compiler() -> str | None:
    """The C++ compiler's path, or None where there is none."""
    return shutil.which(os.environ.get("CXX", "g++"))


def Build(name: str, sources: list[Path], compile: list[str],
          link: list[str] = (), versions: str = "") -> Path:
    """Compiles `sources` (in parallel, one process each) and links them into
    CacheFolder()/<name>-<hash>.so unless it is there (under a file lock, in a
    temporary folder, then renamed: concurrent callers build it once). The hash
    covers the sources, the headers beside them, the commands and `versions` (of
    the libraries linked)."""
    compiler = Compiler()
    if compiler is None:
        raise RuntimeError(f"no C++ compiler (CXX, default g++) to build {name}; "
                           "pass compiled=False to run the Python version")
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


def GeneratedLibrary(function: casadi.Function) -> tuple[ctypes.CDLL, list[int]]:
    """The C casadi generates for `function`, compiled (-O1, cached like
    `Build`), and its work sizes [arguments, results, integer work, real work].
    The library's `<name>(const double** arg, double** res, long long* iw,
    double* w, int mem)` runs it."""
    with tempfile.TemporaryDirectory() as work:
        generator = casadi.CodeGenerator(f"{function.name()}.c")
        generator.add(function)
        generator.generate(work + "/")
        code = Path(work) / f"{function.name()}.c"
        library = ctypes.CDLL(str(Build(function.name(), [code], [
            "-x", "c", "-O1", "-fPIC"])))
    sizes = [ctypes.c_longlong() for _ in range(4)]
    getattr(library, f"{function.name()}_work")(*map(ctypes.byref, sizes))
    return library, [size.value for size in sizes]


class CompiledFunction:
    """A casadi Function of one flat argument, run as compiled C instead of in
    casadi's virtual machine: the same numbers to round-off, in less time (the
    impedance controller's tick 4 µs instead of 17 µs, the actuator net's
    sample 43 µs instead of 180 µs). Built on first use (about a second; needs
    `Compiler()`).

    Args:
        function: the casadi Function (SX or MX), one input, k outputs.
        inputs: the C-contiguous float array each call reads (kept, not copied).
        results: k C-contiguous float arrays each call writes.
    """

    def __init__(self, function: casadi.Function, inputs, results):
        library, (n_arg, n_res, n_iw, n_w) = GeneratedLibrary(function)
        self._keep = [inputs, *results]  # the buffers the pointers name
        self._arg = (ctypes.c_void_p * max(n_arg, 1))(inputs.ctypes.data)
        self._res = (ctypes.c_void_p * max(n_res, len(results)))(
            *[r.ctypes.data for r in results])
        self._iw = (ctypes.c_longlong * max(n_iw, 1))()
        self._w = (ctypes.c_double * max(n_w, 1))()
        self._run = getattr(library, function.name())
        self._run.restype = ctypes.c_int
        self._run.argtypes = [ctypes.c_void_p] * 4 + [ctypes.c_int]
        self._name = function.name()

    def __call__(self):
        """Runs the function on `inputs`, writing `results`."""
        if self._run(self._arg, self._res, self._iw, self._w, 0):
            raise RuntimeError(f"{self._name}: the compiled function failed")
