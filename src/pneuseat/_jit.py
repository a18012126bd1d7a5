"""How the compiled kernel is compiled: :func:`kernel`, numba's ``njit`` for the functions on the integrator's
hot path (docs/design.md, "Compiled kernel").

Numba counts references to every array (its runtime, NRT): an array passed to a compiled function that is not
inlined is increfed and decrefed with atomic instructions, and on this kind of machine those dominated the
right-hand side (524 ns a call, more than 80 % of it in ``NRT_incref``/``NRT_decref``; 138 ns without them,
``benchmarks/README.md``). The kernel's hot functions allocate nothing (the integrator allocates its work
arrays once, in :func:`pneuseat.solve.dopri.integrate`, and hands them down), so they need no reference counts:
:func:`kernel` compiles them without the runtime. A function that allocates cannot be compiled so (numba
refuses it at compile time), which keeps the rule checked.
"""

from numba import njit


def kernel(fn=None, **options):
    """``njit(cache=True)`` without numba's reference counting, for functions that allocate no arrays; use as
    ``@kernel`` or ``@kernel(inline="always")``."""
    opts = dict(cache=True, _nrt=False, **options)
    if fn is None:
        return njit(**opts)
    return njit(**opts)(fn)
