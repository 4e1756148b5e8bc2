"""The fused multiply-add of ``core.arith``: one rounding, the same bits in every loop."""

import re
from fractions import Fraction

import llvmlite.binding as llvm
import numpy as np
from numba import njit

from flexmech.core.arith import fma


@njit(cache=False)
def _one(a, b, c):
    return fma(a, b, c)


@njit(cache=False, error_model="numpy")
def _loop(a, b, c, out):
    for i in range(a.shape[0]):
        out[i] = fma(a[i], b[i], c[i])


def test_one_rounding():
    # (1 + 2^-30)(1 - 2^-30) - 1 = -2^-60 exactly; rounded twice, the product is 1 and
    # the sum 0.
    e = 2.0**-30
    assert (1 + e) * (1 - e) - 1 == 0.0
    assert _one(1 + e, 1 - e, -1.0) == -(2.0**-60)


def test_zero_product_leaves_the_addend():
    assert _one(0.0, 3.7, 1.25) == 1.25
    assert _one(-0.0, 1e300, -2.5) == -2.5


def test_a_vectorised_loop_gives_each_element_its_scalar_bits():
    # A loop that LLVM vectorises on a CPU with the instruction (packed fused multiply-adds
    # in its machine code), the same numbers as one call each; the exact reference from
    # Python's rationals (a*b + c of the doubles, then rounded once).
    rng = np.random.default_rng(7)
    a, b, c = (rng.uniform(-1, 1, 1000) for _ in range(3))
    out = np.empty(1000)
    _loop(a, b, c, out)
    if llvm.get_host_cpu_features().get("fma"):
        assert re.search(r"vfmadd\w*pd", _loop.inspect_asm(_loop.signatures[0]))
    assert all(out[i] == _one(a[i], b[i], c[i]) for i in range(1000))
    exact = [
        float(Fraction(x) * Fraction(y) + Fraction(z)) for x, y, z in zip(a[:50], b[:50], c[:50])
    ]
    assert np.array_equal(out[:50], exact)
