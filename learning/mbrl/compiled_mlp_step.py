"""The MLP dynamics model's step, o + W₂ᵀ relu(W₁ᵀ [o, a] + b₁) + b₂, in one
compiled call (`fused_mlp_step.cpp`), for networks of one hidden layer.

Ours because with torch's step (three thin products through a 1 × 300 network,
the hidden layer written out and read back, per-call overheads) a shooting plan
of the seed's 15,000 sequences × 25 steps took 432–440 ms on the development
machine, over the 333 ms the 3 Hz planner has; with this one, 276–281 ms. The
fused loop keeps the hidden layer in registers, each weight vector serves four
rows, and rows of 0/1 valves start from a table of their pattern's first-layer
terms (256 patterns of 8 valves) instead of summing their actions.
Float32 like the torch step; the sums run in another order, so the two agree to
round-off (about 1e-6 relative), not bit for bit. Built once per machine and CPU
(-O3 -march=native: the CPU's flags are in the cache key) with
`compiled_function.Build`.
"""

import ctypes
import functools
import hashlib
from pathlib import Path

import torch

from drakeloop.systems.compiled_function import Build

SOURCE = Path(__file__).with_name("fused_mlp_step.cpp")
MAX_INPUTS = 64  # observations + actions, the C++ row buffer's size
MAX_OBSERVATIONS = 32  # the C++ sums: four vectors of eight


def _CpuFlags() -> str:
    """The CPU's model and flags (what -march=native compiles for)."""
    try:
        lines = Path("/proc/cpuinfo").read_text().splitlines()
    except OSError:
        return ""
    wanted = [line for line in lines if line.startswith(("model name", "flags"))][:2]
    return hashlib.sha256("\n".join(wanted).encode()).hexdigest()


@functools.cache
def _Library() -> ctypes.CDLL:
    library = ctypes.CDLL(str(Build("fused_mlp_step", [SOURCE], [
        "-O3", "-march=native", "-fPIC", "-std=c++17"], versions=_CpuFlags())))
    library.drakeloop_mlp_create.restype = ctypes.c_void_p
    library.drakeloop_mlp_create.argtypes = [ctypes.c_int] * 3 + [ctypes.c_void_p] * 5
    library.drakeloop_mlp_free.argtypes = [ctypes.c_void_p]
    library.drakeloop_mlp_step.restype = None
    library.drakeloop_mlp_step.argtypes = [ctypes.c_void_p, ctypes.c_longlong] + [
        ctypes.c_void_p] * 3
    return library


class CompiledMlpStep:
    """`Step(o, a)` of folded weights (`dynamics._Fold`'s first_o, first_a,
    first_b, last_w, last_b: float32, transposed for addmm), copied when made.

    Raises:
        ValueError: more than MAX_INPUTS inputs or MAX_OBSERVATIONS observations.
        RuntimeError: no C++ compiler (`compiled_function.Compiler`).
    """

    def __init__(self, first_o, first_a, first_b, last_w, last_b):
        observations, hidden = first_o.shape
        actions = first_a.shape[0]
        if observations + actions > MAX_INPUTS or observations > MAX_OBSERVATIONS:
            raise ValueError(f"the compiled step takes at most {MAX_OBSERVATIONS} "
                             f"observations and {MAX_INPUTS} inputs, got "
                             f"{observations} + {actions}")
        self._library = _Library()
        weights = [w.detach().float().contiguous() for w in
                   (first_o, first_a, first_b, last_w, last_b)]
        self._net = self._library.drakeloop_mlp_create(
            observations, actions, hidden, *[w.data_ptr() for w in weights])
        if not self._net:
            raise MemoryError("the compiled MLP step could not be made")
        self._sizes = observations, actions

    def __del__(self):
        if getattr(self, "_net", None):
            self._library.drakeloop_mlp_free(self._net)

    def __call__(self, o: torch.Tensor, a: torch.Tensor) -> torch.Tensor:
        """(N × observations) next observations of (N × observations) `o` and
        (N × actions) `a`."""
        o = o.float().contiguous()
        a = a.float().contiguous()
        if o.shape[1:] != (self._sizes[0],) or a.shape != (len(o), self._sizes[1]):
            raise ValueError(f"o must be N × {self._sizes[0]} and a N × "
                             f"{self._sizes[1]}, got {tuple(o.shape)}, {tuple(a.shape)}")
        out = torch.empty_like(o)
        self._library.drakeloop_mlp_step(self._net, len(o), o.data_ptr(), a.data_ptr(),
                                         out.data_ptr())
        return out
