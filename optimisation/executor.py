"""One small interface for parallel work (DESIGN.md rule 5).

`MakeExecutor(workers)` gives an object with `map(fn, items)` (results in the order
of `items`) and `close()`: inline for one worker, a local process pool otherwise
(forked, so large read-only inputs set by `initializer` are inherited, not
pickled; one BLAS thread per worker). Other back ends (a Ray cluster) implement the
same two methods.
"""

import multiprocessing
import os
from concurrent.futures import ProcessPoolExecutor


class SerialExecutor:
    def __init__(self, initializer=None, initargs=()):
        if initializer is not None:
            initializer(*initargs)

    def map(self, fn, items):
        return [fn(item) for item in items]

    def close(self):
        pass


def _OneThread(initializer, initargs):
    for name in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ[name] = "1"
    if initializer is not None:
        initializer(*initargs)


class ProcessExecutor:
    def __init__(self, workers, initializer=None, initargs=()):
        self._pool = ProcessPoolExecutor(
            max_workers=workers, mp_context=multiprocessing.get_context("fork"),
            initializer=_OneThread, initargs=(initializer, initargs))

    def map(self, fn, items):
        return list(self._pool.map(fn, items))

    def close(self):
        self._pool.shutdown()


def MakeExecutor(workers: int = 1, *, initializer=None, initargs=()):
    if workers < 1:
        raise ValueError(f"workers must be >= 1, got {workers}")
    if workers == 1:
        return SerialExecutor(initializer, initargs)
    return ProcessExecutor(workers, initializer, initargs)
