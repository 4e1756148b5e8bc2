"""Floating-point operations that numba does not offer: the fused multiply-add.

Kernels are compiled without fastmath (``slider_crank.coupler``), so LLVM never fuses a
multiply and an add of its own accord; ``fma`` asks for the fusion where a kernel wants
it: one rounding instead of two, one instruction instead of two, and on a chain of
dependent operations (the march of ``slider_crank.foreshortening``, from mass to mass)
the latency of one.
"""

from __future__ import annotations

from numba import types
from numba.extending import intrinsic


@intrinsic
def fma(typingctx, a, b, c):
    """a * b + c rounded once (IEEE 754 fusedMultiplyAdd), for float64 a, b, c.

    LLVM's ``llvm.fma.f64``: correctly rounded, so the same bits whether a loop runs
    scalar or vectorised, and on a CPU without the instruction (where LLVM calls the C
    library's ``fma``: slower, the same number). A zero product leaves c as it is (but
    for the sign of a zero c): a term that vanishes at rest changes nothing there.

    Parameters
    ----------
    typingctx : numba typing context
        Numba's, passed by the intrinsic mechanism: a kernel calls ``fma(a, b, c)``.
    a, b, c : float64
        The factors and the addend, in any units whose product and sum agree.

    Returns
    -------
    float64
        a * b + c, rounded once; outside a compiled function ``fma`` is not callable.
    """
    f64 = types.float64
    if not all(t == f64 for t in (a, b, c)):
        return None

    def codegen(context, builder, signature, args):
        """The LLVM instruction: ``llvm.fma.f64`` of the three arguments."""
        return builder.fma(*args)

    return f64(f64, f64, f64), codegen
