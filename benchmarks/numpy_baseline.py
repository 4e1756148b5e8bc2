"""Baseline right-hand side: the same lumped model written the usual numpy way.

Dense matrices built once (Green's matrix G, difference matrix K), per call vectorised
numpy and one dense solve of m (G + c v x^T) w = EI K v - N. This is what a careful
numpy user would hand to scipy's solve_ivp; the benchmark checks it against the kernel.
"""

from __future__ import annotations

import numpy as np

from flexmech import Mechanism
from flexmech.verification.reference import difference_matrix


def make_rhs(mech: Mechanism):
    n, L2, L3, w2 = mech.n_masses, mech.L2, mech.L3, mech.omega2
    m, M4, EI, lam = mech.M3 / n, mech.M4, mech.EI, mech.length_ratio
    x = (2.0 * np.arange(1, n + 1) - 1.0) * L3 / (2 * n)
    G = np.minimum.outer(x, x) * (L3 - np.maximum.outer(x, x)) / L3
    EIK = EI * difference_matrix(n, L3)
    lower = np.tril(np.ones((n, n)))  # j <= i
    upper = 1.0 - lower  # j > i

    def rhs(t, y):
        v, vd = y[:n], y[n:]
        th2 = w2 * t
        th3 = np.arcsin(-lam * np.sin(th2))
        c2, s2, c3, s3 = np.cos(th2), np.sin(th2), np.cos(th3), np.sin(th3)
        om3 = -lam * w2 * c2 / c3
        al3 = (lam * w2**2 * s2 + om3**2 * s3) / c3
        aAx = -L2 * w2**2 * (c2 * c3 + s2 * s3)
        aAy = L2 * w2**2 * (c2 * s3 - s2 * c3)
        FX = M4 * (L2 * w2**2 * c2 + L3 * om3**2 * c3 + L3 * al3 * s3)
        c = s3 / c3 / L3
        Dx = -m * (aAx - om3**2 * x - al3 * v - 2 * om3 * vd)
        P = v @ Dx
        N = v * FX / c3 + lower @ (v * Dx) - x / L3 * P + v * (upper @ Dx) + c * v * P
        A = m * (G + c * np.outer(v, x))
        w = np.linalg.solve(A, EIK @ v - N)
        return np.concatenate([vd, w - (aAy + al3 * x - om3**2 * v)])

    return rhs
