"""Tracing numpy arithmetic into casadi Functions, for the controllers' hot paths.

A controller's step written with numpy on small arrays costs 20–100 µs of Python
per call (each numpy call ~1 µs); the same function run once on arrays of
`Symbol`s builds a casadi graph, and `TracedFunction` calls it through casadi's
buffer interface on preallocated arrays in ~4 µs. Code to be traced writes its
branches with `Select` (and `Largest`, `Solve`, `Maximum`, `Minimum`), which also
run on floats and AutoDiffXd, so the same function serves both.
"""

import casadi
import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import BasicVector, ValueProducer


class Symbol:
    """A casadi SX scalar that numpy arrays can hold: in mixed arithmetic it
    leaves arrays to numpy, so `symbol * array` stays an array of Symbols (a bare
    SX would swallow the array into one SX matrix)."""

    __slots__ = ("sx",)

    def __init__(self, sx):
        self.sx = sx

    def sqrt(self):
        return Symbol(casadi.sqrt(self.sx))

    def arccos(self):
        return Symbol(casadi.acos(self.sx))

    def sin(self):
        return Symbol(casadi.sin(self.sx))

    def cos(self):
        return Symbol(casadi.cos(self.sx))

    def __abs__(self):
        return Symbol(casadi.fabs(self.sx))

    def __neg__(self):
        return Symbol(-self.sx)


def Sx(value):
    """The casadi expression of a Symbol, or a float as it is."""
    return value.sx if isinstance(value, Symbol) else value


def _SymbolOperator(operator, reflected=False):
    def Apply(self, other):
        if isinstance(other, np.ndarray):
            return NotImplemented
        a, b = (Sx(other), self.sx) if reflected else (self.sx, Sx(other))
        return Symbol(operator(a, b))
    return Apply


for _name, _operator in dict(
        add=lambda a, b: a + b, sub=lambda a, b: a - b, mul=lambda a, b: a * b,
        truediv=lambda a, b: a / b).items():
    setattr(Symbol, f"__{_name}__", _SymbolOperator(_operator))
    setattr(Symbol, f"__r{_name}__", _SymbolOperator(_operator, reflected=True))
for _name, _operator in dict(
        lt=lambda a, b: a < b, gt=lambda a, b: a > b).items():
    setattr(Symbol, f"__{_name}__", _SymbolOperator(_operator))


def Select(condition, if_true, if_false):
    """`if_true if condition else if_false`, for a bool condition (float and
    AutoDiffXd arithmetic) or a Symbol (an if_else node). The branches are
    scalars or equally shaped arrays; both are computed, so neither may divide
    by zero."""
    if not isinstance(condition, Symbol):
        return if_true if condition else if_false
    if isinstance(if_true, np.ndarray):
        return np.array([Select(condition, a, b)
                         for a, b in zip(if_true, if_false)])
    return Symbol(casadi.if_else(condition.sx, Sx(if_true), Sx(if_false)))


def Largest(values):
    """The largest entry of a (k,) array, through `Select`."""
    largest = values[0]
    for value in values[1:]:
        largest = Select(value > largest, value, largest)
    return largest


def Solve(A, b):
    """x with A x = b for a small square A: LAPACK for floats, casadi's
    symbolic QR for Symbols."""
    if A.dtype != object:
        return np.linalg.solve(A, b)
    x = casadi.solve(
        casadi.vertcat(*[casadi.horzcat(*map(Sx, row)) for row in A]),
        casadi.vertcat(*map(Sx, b)))
    return np.array([Symbol(x[i]) for i in range(x.shape[0])])


def Maximum(a, b):
    """The elementwise maximum of two (k,) arrays, through `Select`."""
    return np.array([Select(x > y, x, y) for x, y in np.broadcast(a, b)])


def Minimum(a, b):
    """The elementwise minimum of two (k,) arrays, through `Select`."""
    return np.array([Select(x < y, x, y) for x, y in np.broadcast(a, b)])


def DeclareParameterVector(system, values):
    """Declares each of `values` (arrays) as a numeric parameter of the LeafSystem
    `system`, and a cache entry holding all of them as one vector (refreshed when
    any changes), the form a traced function takes them in.

    Returns:
        (the parameters' indices, the cache entry, their sizes)."""
    values = [np.asarray(value, dtype=float) for value in values]
    indices = [system.DeclareNumericParameter(BasicVector(v)) for v in values]

    def Calc(context, value):
        value.set_value(np.concatenate([
            context.get_numeric_parameter(i).value() for i in indices]))

    cache = system.DeclareCacheEntry("parameters", ValueProducer(
        allocate=lambda: AbstractValue.Make(np.concatenate(values)), calc=Calc),
        {system.all_parameters_ticket()})
    return indices, cache, [v.size for v in values]


class TracedFunction:
    """`function(**inputs) -> tuple of arrays`, traced once and run on floats.

    Args:
        name: the casadi Function's name.
        function: numpy code over `Select` and friends (see the module).
        shapes: input name → shape; `arguments[name]` is the float array (a view
            into one buffer) the caller fills before each call.
        results: optional preallocated C-contiguous float arrays, one per output,
            that the call writes into (default: new arrays of the outputs' shapes);
            `results` holds them.

    `function` is the casadi Function (one input: `inputs`, all the arguments
    in order, each flattened row-major; one output per result, likewise).
    """

    def __init__(self, name, function, shapes: dict, results=None):
        sizes = [int(np.prod(shape)) for shape in shapes.values()]
        symbols = casadi.SX.sym("inputs", sum(sizes))
        flat = np.array([Symbol(symbols[i]) for i in range(sum(sizes))])
        self.inputs = np.zeros(sum(sizes))
        self.arguments, symbolic, start = {}, {}, 0
        for (input_name, shape), size in zip(shapes.items(), sizes):
            symbolic[input_name] = flat[start:start + size].reshape(shape)
            self.arguments[input_name] = self.inputs[start:start + size].reshape(shape)
            start += size
        outputs = [np.asarray(output) for output in function(**symbolic)]
        self.results = results or [np.zeros(output.shape) for output in outputs]
        self.function = casadi.Function(name, [symbols], [
            casadi.vertcat(*[casadi.SX(Sx(e)) for e in output.ravel()])
            for output in outputs])
        self._buffer, self._run = self.function.buffer()
        self._buffer.set_arg(0, memoryview(self.inputs))
        for i, (output, result) in enumerate(zip(outputs, self.results)):
            if result.shape != output.shape or not result.flags.c_contiguous:
                raise ValueError(f"{name}: result {i} must be a C-contiguous "
                                 f"{output.shape} array, got {result.shape}")
            self._buffer.set_res(i, memoryview(result.reshape(-1)))

    def __call__(self):
        """Runs the function on `arguments`, writing `results`."""
        self._run()
