"""One small interface for parallel work (DESIGN.md rule 5).

`MakeExecutor(workers)` gives an object with `map(fn, items, progress=None,
on_result=None)` (results in the order of `items`; `progress(done)` and
`on_result(index, result)` as each finishes) and `close()`: inline for one
worker, a local process pool otherwise (forked, so large read-only inputs set by
`initializer` are inherited, not pickled, or spawned while Ray runs in this
process; one BLAS thread per worker, so two workers on two cores do not fight),
or Ray tasks on a cluster (`RayExecutor`).
"""

import multiprocessing
import sys
from concurrent.futures import ProcessPoolExecutor, as_completed

from drakeloop.errors import InputError


def _Finished(out, index, result, progress, on_result):
    out[index] = result
    if on_result is not None:
        on_result(index, result)
    if progress is not None:
        progress(sum(1 for x in out if x is not _PENDING))


_PENDING = object()


class SerialExecutor:
    def __init__(self, initializer=None, initargs=()):
        if initializer is not None:
            initializer(*initargs)

    def map(self, fn, items, progress=None, on_result=None):
        items = list(items)
        out = [_PENDING] * len(items)
        for i, item in enumerate(items):
            _Finished(out, i, fn(item), progress, on_result)
        return out

    def close(self):
        pass


_LIMITS = []


def _OneThread(initializer, initargs):
    from threadpoolctl import threadpool_limits
    _LIMITS.append(threadpool_limits(limits=1))  # kept for the worker's life
    if initializer is not None:
        initializer(*initargs)


def _StartMethod():
    """"fork", unless Ray runs in this process: a child forked from Ray's gRPC
    threads can die in their destructors (SIGSEGV seen in CI), so then "spawn"
    (and the initializer's arguments are pickled)."""
    ray = sys.modules.get("ray")
    if ray is not None and ray.is_initialized():
        return "spawn"
    return "fork"


class ProcessExecutor:
    """The pool starts at the first `map`, so its start method is chosen then."""

    def __init__(self, workers, initializer=None, initargs=()):
        self._args = (workers, initializer, initargs)
        self._pool = None

    def map(self, fn, items, progress=None, on_result=None):
        if self._pool is None:
            workers, initializer, initargs = self._args
            self._pool = ProcessPoolExecutor(
                max_workers=workers,
                mp_context=multiprocessing.get_context(_StartMethod()),
                initializer=_OneThread, initargs=(initializer, initargs))
        futures = {self._pool.submit(fn, item): i for i, item in enumerate(items)}
        out = [_PENDING] * len(futures)
        for future in as_completed(futures):
            _Finished(out, futures[future], future.result(), progress, on_result)
        return out

    def close(self):
        if self._pool is not None:
            self._pool.shutdown()


def StartRay(address=None, workers=None):
    """Ray, connected to the cluster at `address` ("HOST:PORT"), or to a fresh
    local one of `workers` CPUs started here when None (once per process):
    `address="local"`, so that a cluster someone else started on this machine
    (which a bare `ray.init()` attaches to, from Ray's record of the latest one)
    is never used by accident.

    Raises:
        InputError: Ray is not installed.
    """
    try:
        import ray
    except ImportError:
        raise InputError("--backend ray needs Ray: pip install "
                         "'drakeloop[ray]'") from None
    if not ray.is_initialized():
        ray.init(address=address or "local", num_cpus=None if address else workers,
                 include_dashboard=False, log_to_driver=False,
                 configure_logging=False)
    return ray


class RayExecutor:
    """Ray tasks on the cluster at `address` ("HOST:PORT"), or on a local one
    started here when None. Each task runs `initializer(*initargs)` once per
    worker process before its first item, like the pool's initializer."""

    def __init__(self, address=None, initializer=None, initargs=(), workers=None):
        ray = StartRay(address, workers)
        self._ray = ray
        self._remote = ray.remote(num_cpus=1)(_RayTask)
        self._init = (initializer, initargs)

    def map(self, fn, items, progress=None, on_result=None):
        ray = self._ray
        pending = {self._remote.remote(fn, item, *self._init): i
                   for i, item in enumerate(items)}
        out = [_PENDING] * len(pending)
        while pending:
            (ready,), _ = ray.wait(list(pending), num_returns=1)
            _Finished(out, pending.pop(ready), ray.get(ready), progress, on_result)
        return out

    def close(self):
        self._ray.shutdown()


_RAY_INITIALISED = []


def _RayTask(fn, item, initializer, initargs):
    if not _RAY_INITIALISED:
        _OneThread(initializer, initargs)
        _RAY_INITIALISED.append(True)
    return fn(item)


BACKENDS = ("local", "ray")


def MakeBackendExecutor(backend: str, workers: int, *, address=None, initializer=None,
                        initargs=()):
    """`MakeExecutor` for backend "local", `RayExecutor` (at `address`) for "ray"."""
    if backend not in BACKENDS:
        raise InputError(f"--backend '{backend}': use one of {BACKENDS}")
    if backend == "ray":
        return RayExecutor(address, initializer, initargs, workers)
    return MakeExecutor(workers, initializer=initializer, initargs=initargs)


def MakeExecutor(workers: int = 1, *, initializer=None, initargs=()):
    if workers < 1:
        raise InputError(f"workers must be >= 1, got {workers}")
    if workers == 1:
        return SerialExecutor(initializer, initargs)
    return ProcessExecutor(workers, initializer, initargs)
