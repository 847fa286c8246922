"""One small interface for parallel work (DESIGN.md rule 5).

`MakeExecutor(workers)` gives an object with `map(fn, items, progress=None)`
(results in the order of `items`; `progress(done)` after each) and `close()`:
inline for one worker, a local process pool otherwise (forked, so large
read-only inputs set by `initializer` are inherited, not pickled; one BLAS thread
per worker, so two workers on two cores do not fight). Other back ends (a Ray
cluster) implement the same two methods.
"""

import multiprocessing
from concurrent.futures import ProcessPoolExecutor, as_completed


class SerialExecutor:
    def __init__(self, initializer=None, initargs=()):
        if initializer is not None:
            initializer(*initargs)

    def map(self, fn, items, progress=None):
        out = []
        for item in items:
            out.append(fn(item))
            if progress is not None:
                progress(len(out))
        return out

    def close(self):
        pass


_LIMITS = []


def _OneThread(initializer, initargs):
    from threadpoolctl import threadpool_limits
    _LIMITS.append(threadpool_limits(limits=1))  # kept for the worker's life
    if initializer is not None:
        initializer(*initargs)


class ProcessExecutor:
    def __init__(self, workers, initializer=None, initargs=()):
        self._pool = ProcessPoolExecutor(
            max_workers=workers, mp_context=multiprocessing.get_context("fork"),
            initializer=_OneThread, initargs=(initializer, initargs))

    def map(self, fn, items, progress=None):
        futures = {self._pool.submit(fn, item): i for i, item in enumerate(items)}
        out = [None] * len(futures)
        for done, future in enumerate(as_completed(futures), start=1):
            out[futures[future]] = future.result()
            if progress is not None:
                progress(done)
        return out

    def close(self):
        self._pool.shutdown()


def MakeExecutor(workers: int = 1, *, initializer=None, initargs=()):
    if workers < 1:
        raise ValueError(f"workers must be >= 1, got {workers}")
    if workers == 1:
        return SerialExecutor(initializer, initargs)
    return ProcessExecutor(workers, initializer, initargs)
