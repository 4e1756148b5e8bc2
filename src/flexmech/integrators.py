"""Fixed-step time integrators for the lumped coupler (numba kernels).

Both march the second-order system ddv = f(t, v, dv) of ``lumped.coupler_dynamics``
from theta2 = theta0 with constant step dt and store (v, dv) every ``stride`` steps.
They return (status, step): status OK, or NONFINITE / NEWTON_FAILED / DIVERGED with the
step at which the state stopped being usable, so a caller can mark the case failed. A
deflection larger than the coupler itself (|v| > L3) counts as growing without bound:
the small-deflection model has no meaning there, and the run is stopped.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .lumped import N_RIGID, N_WORK, P_L2, P_L3, P_OMEGA2, coupler_dynamics, coupler_response, rigid_table

OK, NONFINITE, NEWTON_FAILED, DIVERGED = 0, 1, 2, 3

#: Why a run stopped, by status.
REASONS = {
    NONFINITE: "the state became non-finite",
    NEWTON_FAILED: "Newton iterations did not converge",
    DIVERGED: "the deflection grew beyond the coupler length L3",
}

#: |lambda h| bound of classical RK4 on the imaginary axis: 2 sqrt(2).
RK4_STABILITY_BOUND = 2.0 * math.sqrt(2.0)


@njit(cache=True)
def _check(v, vd, bound):
    """OK, NONFINITE or DIVERGED for the state (v, dv)."""
    for i in range(v.shape[0]):
        if not (math.isfinite(v[i]) and math.isfinite(vd[i])):
            return NONFINITE
        if abs(v[i]) > bound:
            return DIVERGED
    return OK


@njit(cache=True)
def rk4(p, nonlinear, v0, vd0, theta0, dt, n_steps, stride, period_steps, V, VD):
    """Classical fourth-order Runge-Kutta on (v, dv); stores rows 0..n_steps//stride.

    The stages fall on the half-step grid theta0 + k omega2 dt/2, which repeats after
    ``period_steps`` steps (one revolution), so the crank-angle terms are tabulated once
    per revolution instead of evaluated at every stage.
    """
    n = v0.shape[0]
    om2 = p[P_OMEGA2]
    rows = 2 * period_steps
    table = np.empty((rows, N_RIGID))
    rigid_table(theta0, 0.5 * om2 * dt, p, table)
    work = np.empty((N_WORK, n))
    v = v0.copy()
    vd = vd0.copy()
    vt = np.empty(n)
    vdt = np.empty(n)
    k1 = np.empty(n)
    k2 = np.empty(n)
    k3 = np.empty(n)
    k4 = np.empty(n)
    V[0] = v
    VD[0] = vd
    h2 = 0.5 * dt
    h6 = dt / 6.0
    for step in range(n_steps):
        row = (2 * step) % rows
        coupler_response(table, row, v, vd, p, nonlinear, k1, work)
        for i in range(n):
            vt[i] = v[i] + h2 * vd[i]
            vdt[i] = vd[i] + h2 * k1[i]
        coupler_response(table, row + 1, vt, vdt, p, nonlinear, k2, work)
        for i in range(n):
            vt[i] = v[i] + h2 * (vd[i] + h2 * k1[i])
            vdt[i] = vd[i] + h2 * k2[i]
        coupler_response(table, row + 1, vt, vdt, p, nonlinear, k3, work)
        for i in range(n):
            vt[i] = v[i] + dt * (vd[i] + h2 * k2[i])
            vdt[i] = vd[i] + dt * k3[i]
        coupler_response(table, (row + 2) % rows, vt, vdt, p, nonlinear, k4, work)
        for i in range(n):
            # Position stage velocities are vd + c h k_prev, so the position update
            # collapses to v + dt vd + dt^2/6 (k1 + k2 + k3).
            v[i] += dt * vd[i] + dt * h6 * (k1[i] + k2[i] + k3[i])
            vd[i] += h6 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
        state = _check(v, vd, p[P_L3])
        if state != OK:
            return state, step + 1
        if (step + 1) % stride == 0:
            V[(step + 1) // stride] = v
            VD[(step + 1) // stride] = vd
    return OK, n_steps


@njit(cache=True)
def band_cholesky(A):
    """Cholesky factor of a symmetric positive definite pentadiagonal A, as bands (n, 3).

    Row i holds L[i, i], L[i, i-1], L[i, i-2] of A = L L^T. O(n).
    """
    n = A.shape[0]
    L = np.zeros((n, 3))
    for i in range(n):
        for k in (2, 1):  # L[i, i-k]
            j = i - k
            if j < 0:
                continue
            acc = A[i, j]
            if k == 1 and j - 1 >= 0:
                acc -= L[i, 2] * L[j, 1]  # L[i, i-2] L[i-1, i-2]
            L[i, k] = acc / L[j, 0]
        L[i, 0] = math.sqrt(A[i, i] - L[i, 1] ** 2 - L[i, 2] ** 2)
    return L


@njit(cache=True)
def band_solve(L, b, x):
    """x = (L L^T)^-1 b for the bands of ``band_cholesky``; x may be b. O(n)."""
    n = b.shape[0]
    for i in range(n):  # L y = b
        acc = b[i]
        if i >= 1:
            acc -= L[i, 1] * x[i - 1]
        if i >= 2:
            acc -= L[i, 2] * x[i - 2]
        x[i] = acc / L[i, 0]
    for i in range(n - 1, -1, -1):  # L^T x = y
        acc = x[i]
        if i + 1 < n:
            acc -= L[i + 1, 1] * x[i + 1]
        if i + 2 < n:
            acc -= L[i + 2, 2] * x[i + 2]
        x[i] = acc / L[i, 0]


def generalized_alpha_coefficients(rho_inf: float):
    """alpha_m, alpha_f, gamma, beta of Chung & Hulbert (1993) for spectral radius rho_inf."""
    am = (2.0 * rho_inf - 1.0) / (rho_inf + 1.0)
    af = rho_inf / (rho_inf + 1.0)
    gamma = 0.5 + af - am
    beta = 0.25 * (gamma + 0.5) ** 2
    return am, af, gamma, beta


@njit(cache=True)
def generalized_alpha(
    p, nonlinear, v0, vd0, theta0, dt, n_steps, stride, V, VD, coeffs, J_chol, tol, max_iter
):
    """Generalized-alpha (Chung & Hulbert 1993) in the ODE form of Arnold & Bruls (2007).

    With the acceleration-like variable a:
        (1 - am) a_{k+1} + am a_k = (1 - af) ddv_{k+1} + af ddv_k
        v_{k+1}  = v_k + dt dv_k + dt^2 ((1/2 - beta) a_k + beta a_{k+1})
        dv_{k+1} = dv_k + dt ((1 - gamma) a_k + gamma a_{k+1})
        ddv_{k+1} = f(t_{k+1}, v_{k+1}, dv_{k+1})
    solved for ddv_{k+1} by Newton iterations with the constant iteration matrix
    I + beta' S (S: the bending stiffness per mass, pentadiagonal; beta' = dt^2 beta
    (1-af)/(1-am)), given as its band Cholesky factor ``J_chol``; the other terms of the Jacobian are small at the steps that resolve
    the physical band. Convergence is tested on the increment, relative to the larger of
    |ddv| and the crank-pin acceleration L2 omega2^2: near the rigid limit ddv is a small
    difference of rigid-body accelerations, whose rounding sets the floor.
    """
    am = coeffs[0]
    af = coeffs[1]
    gamma = coeffs[2]
    beta = coeffs[3]
    n = v0.shape[0]
    om2 = p[P_OMEGA2]
    work = np.empty((N_WORK, n))
    v = v0.copy()
    vd = vd0.copy()
    acc = np.empty(n)
    coupler_dynamics(theta0, v, vd, p, nonlinear, acc, work)
    a = acc.copy()
    vhat = np.empty(n)
    vdhat = np.empty(n)
    vt = np.empty(n)
    vdt = np.empty(n)
    x = np.empty(n)
    f = np.empty(n)
    res = np.empty(n)
    rigid = np.empty((1, N_RIGID))
    s = (1.0 - af) / (1.0 - am)
    bp = dt * dt * beta * s
    gp = dt * gamma * s
    V[0] = v
    VD[0] = vd
    for step in range(n_steps):
        t1 = theta0 / om2 + (step + 1) * dt
        # Predictors: the parts of v_{k+1}, dv_{k+1} that do not depend on ddv_{k+1}.
        for i in range(n):
            a_known = (af * acc[i] - am * a[i]) / (1.0 - am)
            vhat[i] = v[i] + dt * vd[i] + dt * dt * ((0.5 - beta) * a[i] + beta * a_known)
            vdhat[i] = vd[i] + dt * ((1.0 - gamma) * a[i] + gamma * a_known)
            x[i] = acc[i]
        rigid_table(om2 * t1, 0.0, p, rigid)
        converged = False
        for _ in range(max_iter):
            for i in range(n):
                vt[i] = vhat[i] + bp * x[i]
                vdt[i] = vdhat[i] + gp * x[i]
            coupler_response(rigid, 0, vt, vdt, p, nonlinear, f, work)
            scale = p[P_L2] * om2 * om2
            for i in range(n):
                res[i] = x[i] - f[i]
                scale = max(scale, abs(f[i]))
            band_solve(J_chol, res, res)
            dmax = 0.0
            for i in range(n):
                x[i] -= res[i]
                dmax = max(dmax, abs(res[i]))
            if not math.isfinite(dmax):
                return NONFINITE, step + 1
            if dmax <= tol * scale:
                converged = True
                break
        if not converged:
            return NEWTON_FAILED, step + 1
        for i in range(n):
            a_new = (af * acc[i] - am * a[i] + (1.0 - af) * x[i]) / (1.0 - am)
            v[i] = vhat[i] + bp * x[i]
            vd[i] = vdhat[i] + gp * x[i]
            a[i] = a_new
            acc[i] = x[i]
        state = _check(v, vd, p[P_L3])
        if state != OK:
            return state, step + 1
        if (step + 1) % stride == 0:
            V[(step + 1) // stride] = v
            VD[(step + 1) // stride] = vd
    return OK, n_steps
