"""The latency of the foreshortening march's chain, from dependent chains of operations.

Run with `.venv/bin/python benchmarks/chain_latency.py`. A case at a time, the march
(``slider_crank.foreshortening._lane``) waits at every mass on the last one's d2v through
six dependent operations: three fused multiply-adds (P, A', T), T/m - R (a multiply and
a subtraction) and the product by g. Each chain below repeats one kind of link many times,
each link waiting on the last, so that its time a link is that operation's latency; the
last row adds them up for one mass of the march and for the nine masses of n = 9
(``docs/model.md``, Section 10, "What one case would need to reach 1.5").
"""

from __future__ import annotations

import time

from numba import njit

from flexmech.core.arith import fma

LINKS = 50_000_000


@njit(cache=False)
def _fma_chain(x, k):
    s = 0.0
    for _ in range(k):
        s = fma(s, x, 1.0)
    return s


@njit(cache=False)
def _mul_chain(x, k):
    s = 1.0
    for _ in range(k):
        s = s * x
    return s


@njit(cache=False)
def _add_chain(x, k):
    s = 0.0
    for _ in range(k):
        s = s + x
    return s


def per_link(chain):
    """Best of five: ns a link of ``chain``, after a warm-up that compiles it."""
    chain(0.999999, 10)
    best = float("inf")
    for _ in range(5):
        t0 = time.perf_counter()
        chain(0.999999, LINKS)
        best = min(best, time.perf_counter() - t0)
    return 1e9 * best / LINKS


def main():
    f, m, a = (per_link(c) for c in (_fma_chain, _mul_chain, _add_chain))
    mass = 3 * f + 2 * m + a
    print("ns a link of a dependent chain (best of five)")
    print(f"  fused multiply-add  {f:6.2f}")
    print(f"  multiply            {m:6.2f}")
    print(f"  add                 {a:6.2f}")
    print(f"the march's chain, 3 fma, 2 multiplies and an add: {mass:.2f} ns a mass")
    print(f"  nine masses (n = 9): {9 * mass:.0f} ns")


if __name__ == "__main__":
    main()
