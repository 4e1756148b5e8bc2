"""Fixed-step time integrators for the lumped coupler (numba kernels).

Both march the second-order system ddv = f(t, v, dv) of ``lumped.coupler_response``
from theta2 = 0 with constant steps and store (v, dv) every ``stride`` steps. RK4
steps a block of B cases of one length ratio in lockstep (a common number of steps per
revolution, each case its own dt), which is how sweeps vectorise; generalized-alpha
steps one case. Each case ends with a status: OK, or NONFINITE / NEWTON_FAILED /
DIVERGED with the step at which its state stopped being usable, so a caller can mark
it failed while the other cases go on. A deflection larger than the coupler itself
(|v| > L3) counts as growing without bound: the small-deflection model has no meaning
there, and that case is stopped.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from .lumped import (
    N_ACC,
    N_RIGID,
    N_WORK,
    P_BOUND,
    P_L2,
    P_OMEGA2,
    P_SIGMA,
    bending_moments,
    coupler_response,
    rigid_table,
)

OK, NONFINITE, NEWTON_FAILED, DIVERGED = 0, 1, 2, 3

#: Why a run stopped, by status.
REASONS = {
    NONFINITE: "the state became non-finite",
    NEWTON_FAILED: "Newton iterations did not converge",
    DIVERGED: "the deflection grew beyond the coupler length L3",
}

#: |lambda h| bound of classical RK4 on the imaginary axis: 2 sqrt(2).
RK4_STABILITY_BOUND = 2.0 * math.sqrt(2.0)

#: Columns of the per-case summary that ``rk4`` accumulates.
S_PEAK_MID, S_RMS_MID, S_PEAK_STRESS, S_PEAK_STRESS_STATION, S_PEAK_FA, S_PEAK_FB = range(6)
N_SUMMARY = 6


@njit(cache=True)
def _midpoint(v, c):
    n = v.shape[0]
    if n % 2:
        return v[n // 2, c]
    return 0.5 * (v[n // 2 - 1, c] + v[n // 2, c])


@njit(cache=True)
def _check(v, vd, c, bound):
    """OK, NONFINITE or DIVERGED for case c of the block (v, dv)."""
    for i in range(v.shape[0]):
        if not (math.isfinite(v[i, c]) and math.isfinite(vd[i, c])):
            return NONFINITE
        if abs(v[i, c]) > bound:
            return DIVERGED
    return OK


@njit(cache=True)
def _summarise(v, work, forces, p, c, last, summary, moments):
    """Fold the state at the start of a step into case c's summary (peaks, RMS sums)."""
    mid = _midpoint(v, c)
    summary[c, S_PEAK_MID] = max(summary[c, S_PEAK_MID], abs(mid))
    if last:
        summary[c, S_RMS_MID] += mid * mid
    for i in range(v.shape[0]):
        s = abs(moments[i, c]) * p[c, P_SIGMA]
        if s > summary[c, S_PEAK_STRESS]:
            summary[c, S_PEAK_STRESS] = s
            summary[c, S_PEAK_STRESS_STATION] = i + 1  # 1-based, as the dataset's station
    # Squared magnitudes here; ``rk4`` takes the square roots once at the end.
    summary[c, S_PEAK_FA] = max(summary[c, S_PEAK_FA], forces[c, 0] ** 2 + forces[c, 1] ** 2)
    summary[c, S_PEAK_FB] = max(summary[c, S_PEAK_FB], forces[c, 2] ** 2 + forces[c, 3] ** 2)


@njit(cache=True)
def rk4(p, bank, tab, nonlinear, v0, vd0, period_steps, n_steps, stride, V, VD, status, at, summary):
    """Classical fourth-order Runge-Kutta on (v, dv) for a block of B cases in lockstep.

    p (B, N_CONSTANTS); v0, vd0 (n, B) at theta2 = 0; ``period_steps`` steps per
    revolution for every case (dt = 2 pi / (omega2 period_steps) each); case c reads its
    crank-angle terms from bank[tab[c]], the ``rigid_table`` of its L2/L3 on the half-step
    grid k pi/period_steps, which repeats after one revolution. Stores (v, dv) every ``stride`` steps
    into V, VD (samples, n, B) when V has rows; else (summary only) accumulates the summary.
    Writes status (B,), at (B,) the step a case stopped, and summary (B, N_SUMMARY): peak |midpoint v|, the
    RMS of midpoint v over the last revolution, peak |bending stress| and its station,
    peak |joint force| at A and at B, all sampled at every step.
    """
    n = v0.shape[0]
    B = v0.shape[1]
    rows = 2 * period_steps
    work = np.empty((N_WORK, n, B))
    acc = np.empty((N_ACC, B))
    forces = np.empty((B, 4))
    moments = np.empty((n, B))
    dt = np.empty(B)
    for c in range(B):
        dt[c] = 2.0 * math.pi / (p[c, P_OMEGA2] * period_steps)
        status[c] = OK
        at[c] = n_steps
        for k in range(N_SUMMARY):
            summary[c, k] = 0.0
    v = v0.copy()
    vd = vd0.copy()
    vt = np.empty((n, B))
    vdt = np.empty((n, B))
    k1 = np.empty((n, B))
    k2 = np.empty((n, B))
    k3 = np.empty((n, B))
    k4 = np.empty((n, B))
    store = V.shape[0] > 0
    if store:
        V[0] = v
        VD[0] = vd
    last_from = n_steps - period_steps
    for step in range(n_steps):
        row = (2 * step) % rows
        coupler_response(bank, tab, row, v, vd, p, nonlinear, k1, work, acc, forces)
        if not store:  # histories carry everything; the summary is for summary-only runs
            bending_moments(work, p, acc, moments)
            for c in range(B):
                if status[c] == OK:
                    _summarise(v, work, forces, p, c, step >= last_from, summary, moments)
        for i in range(n):
            for c in range(B):
                vt[i, c] = v[i, c] + 0.5 * dt[c] * vd[i, c]
                vdt[i, c] = vd[i, c] + 0.5 * dt[c] * k1[i, c]
        coupler_response(bank, tab, row + 1, vt, vdt, p, nonlinear, k2, work, acc, forces)
        for i in range(n):
            for c in range(B):
                h2 = 0.5 * dt[c]
                vt[i, c] = v[i, c] + h2 * (vd[i, c] + h2 * k1[i, c])
                vdt[i, c] = vd[i, c] + h2 * k2[i, c]
        coupler_response(bank, tab, row + 1, vt, vdt, p, nonlinear, k3, work, acc, forces)
        for i in range(n):
            for c in range(B):
                vt[i, c] = v[i, c] + dt[c] * (vd[i, c] + 0.5 * dt[c] * k2[i, c])
                vdt[i, c] = vd[i, c] + dt[c] * k3[i, c]
        coupler_response(bank, tab, (row + 2) % rows, vt, vdt, p, nonlinear, k4, work, acc, forces)
        for i in range(n):
            for c in range(B):
                h = dt[c]
                # Position stage velocities are vd + c h k_prev, so the position update
                # collapses to v + h vd + h^2/6 (k1 + k2 + k3).
                v[i, c] += h * vd[i, c] + h * h / 6.0 * (k1[i, c] + k2[i, c] + k3[i, c])
                vd[i, c] += h / 6.0 * (k1[i, c] + 2.0 * k2[i, c] + 2.0 * k3[i, c] + k4[i, c])
        for c in range(B):
            if status[c] == OK:
                state = _check(v, vd, c, p[c, P_BOUND])
                if state != OK:
                    status[c] = state
                    at[c] = step + 1
            if status[c] != OK:  # a stopped case rests at zero; its results are discarded
                for i in range(n):
                    v[i, c] = 0.0
                    vd[i, c] = 0.0
        if store and (step + 1) % stride == 0:
            V[(step + 1) // stride] = v
            VD[(step + 1) // stride] = vd
    if not store:
        coupler_response(bank, tab, (2 * n_steps) % rows, v, vd, p, nonlinear, k1, work, acc, forces)
        bending_moments(work, p, acc, moments)
        for c in range(B):
            if status[c] == OK:
                _summarise(v, work, forces, p, c, False, summary, moments)
            summary[c, S_RMS_MID] = math.sqrt(summary[c, S_RMS_MID] / max(1, min(period_steps, n_steps)))
            summary[c, S_PEAK_FA] = math.sqrt(summary[c, S_PEAK_FA])
            summary[c, S_PEAK_FB] = math.sqrt(summary[c, S_PEAK_FB])


@njit(cache=True, parallel=True)
def rk4_blocks(p, bank, tab, block_start, block_steps, nonlinear, n, cycles, status, at, summary):
    """Summary-only RK4 over many blocks in parallel (prange), no Python per case.

    Block b holds the cases block_start[b]:block_start[b+1] of p (cases, N_CONSTANTS),
    all of n masses and block_steps[b] steps per revolution, run for ``cycles``
    revolutions; case c reads bank[tab[c]]. Outputs per case as in ``rk4``.
    """
    for b in prange(block_start.shape[0] - 1):
        lo = block_start[b]
        hi = block_start[b + 1]
        B = hi - lo
        zero = np.zeros((n, B))
        none = np.empty((0, n, B))
        steps = block_steps[b]
        rk4(
            p[lo:hi], bank, tab[lo:hi], nonlinear, zero, zero, steps, round(cycles * steps), 1,
            none, none, status[lo:hi], at[lo:hi], summary[lo:hi],
        )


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
def generalized_alpha(p, lam, nonlinear, v0, vd0, dt, n_steps, stride, V, VD, coeffs, J_chol, tol, max_iter):
    """Generalized-alpha (Chung & Hulbert 1993) in the ODE form of Arnold & Bruls (2007).

    One case from theta2 = 0: p (1, N_CONSTANTS), v0, vd0 (n, 1), V, VD (samples, n, 1). With the
    acceleration-like variable a:
        (1 - am) a_{k+1} + am a_k = (1 - af) ddv_{k+1} + af ddv_k
        v_{k+1}  = v_k + dt dv_k + dt^2 ((1/2 - beta) a_k + beta a_{k+1})
        dv_{k+1} = dv_k + dt ((1 - gamma) a_k + gamma a_{k+1})
        ddv_{k+1} = f(t_{k+1}, v_{k+1}, dv_{k+1})
    solved for ddv_{k+1} by Newton iterations with the constant iteration matrix
    I + beta' S (S: the bending stiffness per mass, pentadiagonal; beta' = dt^2 beta
    (1-af)/(1-am)), given as its band Cholesky factor ``J_chol``; the other terms of the
    Jacobian are small at the steps that resolve the physical band. Convergence is tested
    on the increment, relative to the larger of |ddv| and the crank-pin acceleration
    L2 omega2^2: near the rigid limit ddv is a small difference of rigid-body
    accelerations, whose rounding sets the floor. Returns (status, step).
    """
    am = coeffs[0]
    af = coeffs[1]
    gamma = coeffs[2]
    beta = coeffs[3]
    n = v0.shape[0]
    om2 = p[0, P_OMEGA2]
    work = np.empty((N_WORK, n, 1))
    accs = np.empty((N_ACC, 1))
    forces = np.empty((1, 4))
    rigid = np.empty((1, 1, N_RIGID))
    tab = np.zeros(1, dtype=np.int64)
    v = v0.copy()
    vd = vd0.copy()
    acc = np.empty((n, 1))
    rigid_table(0.0, 0.0, lam, rigid[0])
    coupler_response(rigid, tab, 0, v, vd, p, nonlinear, acc, work, accs, forces)
    a = acc.copy()
    vhat = np.empty(n)
    vdhat = np.empty(n)
    vt = np.empty((n, 1))
    vdt = np.empty((n, 1))
    x = np.empty(n)
    f = np.empty((n, 1))
    res = np.empty(n)
    s = (1.0 - af) / (1.0 - am)
    bp = dt * dt * beta * s
    gp = dt * gamma * s
    V[0] = v
    VD[0] = vd
    for step in range(n_steps):
        theta1 = om2 * (step + 1) * dt
        # Predictors: the parts of v_{k+1}, dv_{k+1} that do not depend on ddv_{k+1}.
        for i in range(n):
            a_known = (af * acc[i, 0] - am * a[i, 0]) / (1.0 - am)
            vhat[i] = v[i, 0] + dt * vd[i, 0] + dt * dt * ((0.5 - beta) * a[i, 0] + beta * a_known)
            vdhat[i] = vd[i, 0] + dt * ((1.0 - gamma) * a[i, 0] + gamma * a_known)
            x[i] = acc[i, 0]
        rigid_table(theta1, 0.0, lam, rigid[0])
        converged = False
        for _ in range(max_iter):
            for i in range(n):
                vt[i, 0] = vhat[i] + bp * x[i]
                vdt[i, 0] = vdhat[i] + gp * x[i]
            coupler_response(rigid, tab, 0, vt, vdt, p, nonlinear, f, work, accs, forces)
            scale = p[0, P_L2] * om2 * om2
            for i in range(n):
                res[i] = x[i] - f[i, 0]
                scale = max(scale, abs(f[i, 0]))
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
            a[i, 0] = (af * acc[i, 0] - am * a[i, 0] + (1.0 - af) * x[i]) / (1.0 - am)
            v[i, 0] = vhat[i] + bp * x[i]
            vd[i, 0] = vdhat[i] + gp * x[i]
            acc[i, 0] = x[i]
        state = _check(v, vd, 0, p[0, P_BOUND])
        if state != OK:
            return state, step + 1
        if (step + 1) % stride == 0:
            V[(step + 1) // stride] = v
            VD[(step + 1) // stride] = vd
    return OK, n_steps

