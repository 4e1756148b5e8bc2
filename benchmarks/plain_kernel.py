"""Baseline kernel: RK4 for ONE slider-crank case, written as a plain single-case code.

The thesis nonlinear model (Çömen 2011, eq. 2.79 with the corrections of
``docs/conventions.md``; ``flexmech.core.slider_crank.coupler``), undamped, on 1-D arrays
of the n stations: fused loops, per-case constants and sums in scalars, no block axis,
no joint forces, no status. It reads the same crank-angle table rows as the package's
``rk4`` (row 2k at the start of step k, 2k + 1 at its midpoint), so that it is the same
discretisation; ``check`` compares its midpoint history with the package's. It is the
baseline of the benchmark's "block of one" table, not part of the package.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from flexmech.core.layout import P_EI, P_L, P_L3, P_M, P_M4, P_OMEGA2


@njit(cache=True)
def plain_rhs(table, row, v, vd, p, dx, z, r, vdd):
    """ddv of the lumped coupler at table row ``row``; dx, z, r are scratch of n."""
    n = v.shape[0]
    om = p[P_OMEGA2]
    w2 = om * om
    a = p[P_L3] * w2
    aAx = table[row, 0] * a
    aAy = table[row, 1] * a
    w33 = table[row, 2] * w2
    al3 = table[row, 3] * w2
    om3 = table[row, 4] * om
    fx = table[row, 5] * p[P_M4] * a
    tan3 = table[row, 6]
    m = p[P_M]
    ll = p[P_L]
    ei = p[P_EI]
    inv2l = 0.5 / ll
    inv_m = 1.0 / m
    inv_l3 = 1.0 / p[P_L3]
    # Axial D'Alembert forces and their sums.
    sdx = 0.0
    pp = 0.0
    for j in range(n):
        xj = (2.0 * j + 1.0) * ll
        d = -m * (aAx - w33 * xj) + m * (al3 * v[j] + 2.0 * om3 * vd[j])
        dx[j] = d
        sdx += d
        pp += v[j] * d
    # N_i and r = EI K v - N, with z = T v formed on the way.
    end_weight = 2.0 if n == 1 else 4.0 / 3.0
    s10 = 0.0
    s11 = 0.0
    cc = tan3 * inv_l3
    for i in range(n):
        if n == 1:
            zi = 4.0 * inv2l * v[0]
            wf = end_weight
        elif i == 0:
            zi = inv2l * (3.0 * v[0] - v[1])
            wf = end_weight
        elif i == n - 1:
            zi = inv2l * (3.0 * v[i] - v[i - 1])
            wf = end_weight
        else:
            zi = inv2l * (2.0 * v[i] - v[i - 1] - v[i + 1])
            wf = 1.0
        z[i] = zi
        vi = v[i]
        xi = (2.0 * i + 1.0) * ll
        s10 += vi * dx[i]
        s11 += dx[i]
        ni = vi * fx + s10 - xi * pp * inv_l3 + vi * (sdx - s11)
        ni += cc * vi * pp
        r[i] = -ei * zi * (wf * inv2l) - ni
    # w = (T r - g z)/m (Sherman-Morrison), ddv = w - rigid transverse terms.
    k = tan3 / ll
    g = k * r[n - 1] / (1.0 + k * v[n - 1])
    for i in range(n):
        if n == 1:
            tr = 4.0 * inv2l * r[0]
        elif i == 0:
            tr = inv2l * (3.0 * r[0] - r[1])
        elif i == n - 1:
            tr = inv2l * (3.0 * r[i] - r[i - 1])
        else:
            tr = inv2l * (2.0 * r[i] - r[i - 1] - r[i + 1])
        xi = (2.0 * i + 1.0) * ll
        wi = (tr - g * z[i]) * inv_m
        vdd[i] = wi - (aAy + al3 * xi - w33 * v[i])


@njit(cache=True)
def plain_rk4(table, p, v0, vd0, period_steps, n_steps, stride, V, VD):
    """RK4 of one case from (v0, vd0); V[s], VD[s] the state after s stride steps.

    table : (>= 2 period_steps, 7) the package's crank-angle table of the case;
    p : (N_CONSTANTS,) its constants; V, VD : (n_steps // stride + 1, n).
    """
    n = v0.shape[0]
    rows = 2 * period_steps
    h = 2.0 * math.pi / (p[P_OMEGA2] * period_steps)
    h2 = 0.5 * h
    h6 = h / 6.0
    hh6 = h * h / 6.0
    v = v0.copy()
    vd = vd0.copy()
    vt = np.empty(n)
    vdt = np.empty(n)
    k1 = np.empty(n)
    k2 = np.empty(n)
    k3 = np.empty(n)
    k4 = np.empty(n)
    dx = np.empty(n)
    z = np.empty(n)
    r = np.empty(n)
    V[0] = v
    VD[0] = vd
    for step in range(n_steps):
        row = (2 * step) % rows
        plain_rhs(table, row, v, vd, p, dx, z, r, k1)
        for i in range(n):
            vt[i] = v[i] + h2 * vd[i]
            vdt[i] = vd[i] + h2 * k1[i]
        plain_rhs(table, row + 1, vt, vdt, p, dx, z, r, k2)
        for i in range(n):
            vt[i] = v[i] + h2 * (vd[i] + h2 * k1[i])
            vdt[i] = vd[i] + h2 * k2[i]
        plain_rhs(table, row + 1, vt, vdt, p, dx, z, r, k3)
        for i in range(n):
            vt[i] = v[i] + h * (vd[i] + h2 * k2[i])
            vdt[i] = vd[i] + h * k3[i]
        plain_rhs(table, (row + 2) % rows, vt, vdt, p, dx, z, r, k4)
        for i in range(n):
            v[i] += h * vd[i] + hh6 * (k1[i] + k2[i] + k3[i])
            vd[i] += h6 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
        if (step + 1) % stride == 0:
            s = (step + 1) // stride
            for i in range(n):
                V[s, i] = v[i]
                VD[s, i] = vd[i]


def setup(n, revolutions=2.0, samples=360):
    """(mech, p, tables, period, n_steps, stride) of the default case at n masses,
    at 80 % of the RK4 step limit (steps per revolution a multiple of ``samples``)."""
    from flexmech import Mechanism
    from flexmech.solve.drivers import case_constants, rigid_tables
    from flexmech.solve.settings import rk4_step_limit

    mech = Mechanism(n_masses=n)
    period = samples * math.ceil(mech.cycle_time / (0.8 * rk4_step_limit(mech)) / samples)
    stride = period // samples
    n_steps = round(revolutions * period)
    return mech, case_constants(mech), rigid_tables(mech, period), period, n_steps, stride


def check(ns=(5, 9, 31), tol=1e-12):
    """Assert that the plain kernel and the package's ``rk4`` (B = 1) give the same
    midpoint history of the default case (2 revolutions from rest) to ``tol`` relative."""
    from flexmech.core.layout import MODEL_NONLINEAR, SLIDER_CRANK
    from flexmech.core.rk4 import rk4
    from flexmech.solve.drivers import midpoint

    worst = {}
    for n in ns:
        mech, p, tables, period, n_steps, stride = setup(n)
        samples = n_steps // stride + 1
        V = np.zeros((samples, n))
        VD = np.zeros((samples, n))
        zero = np.zeros(n)
        plain_rk4(tables[0], p[0], zero, zero, period, n_steps, stride, V, VD)
        Vb = np.zeros((samples, n, 1))
        VDb = np.zeros((samples, n, 1))
        status, stop = np.empty(1, np.int64), np.empty(1, np.int64)
        rk4(
            SLIDER_CRANK,
            p,
            tables,
            np.zeros(1, np.int64),
            MODEL_NONLINEAR,
            zero[:, None],
            zero[:, None],
            period,
            n_steps,
            stride,
            Vb,
            VDb,
            status,
            stop,
            np.zeros((1, 11)),
        )
        mid, ref = midpoint(V), midpoint(Vb[:, :, 0])
        err = float(np.max(np.abs(mid - ref)) / np.max(np.abs(ref)))
        assert err <= tol, f"plain kernel disagrees with rk4 at n = {n}: {err:.1e}"
        worst[n] = err
    return worst


if __name__ == "__main__":
    print(check())
