"""Releases the proxsuite solvers that controllers hold before the interpreter
exits: Drake never frees Python LeafSystems (DESIGN.md), so their solvers would
outlive it and nanobind would report each one as a leak."""

import atexit
import weakref

_HOLDERS = weakref.WeakSet()


def ReleaseAtExit(system):
    """Registers `system`, whose `_qp` attribute holds a solver."""
    _HOLDERS.add(system)


@atexit.register
def _Release():
    for system in list(_HOLDERS):
        system._qp = None
