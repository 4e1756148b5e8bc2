"""Generalized-alpha for the elastic coordinates of one case (Chung & Hulbert 1993).

In the ODE form of Arnold & Bruls (2007), with Newton iterations on a constant banded
iteration matrix. It steps any linkage of ``flexmech.core.eom``; its status codes are
those of ``flexmech.core.layout``.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from . import eom
from .banded import band_solve
from .layout import (
    NEWTON_FAILED,
    NONFINITE,
    OK,
    P_BOUND,
    P_L2,
    P_OMEGA2,
)
from .status import check_state


@njit(cache=True)
def generalized_alpha(
    linkage,
    p,
    geometry,
    model,
    v0,
    vd0,
    dt,
    n_steps,
    stride,
    V,
    VD,
    coeffs,
    J_chol,
    tol,
    max_iter,
):
    """Integrate one case with generalized-alpha; return (status, step reached).

    With the acceleration-like variable a:
        (1 - am) a_{k+1} + am a_k = (1 - af) ddv_{k+1} + af ddv_k
        v_{k+1}  = v_k + dt dv_k + dt^2 ((1/2 - beta) a_k + beta a_{k+1})
        dv_{k+1} = dv_k + dt ((1 - gamma) a_k + gamma a_{k+1})
        ddv_{k+1} = f(t_{k+1}, v_{k+1}, dv_{k+1})
    solved for ddv_{k+1} by Newton iterations with the constant iteration matrix
    (1 + gamma' alpha) I + (beta' + gamma' beta) S (S: the bending stiffness per mass,
    pentadiagonal; alpha, beta of Rayleigh damping; beta' = dt^2 beta
    (1-af)/(1-am)), given as its band Cholesky factor; the other terms of the Jacobian
    are small at the steps that resolve the physical band. Convergence is tested on the
    increment, relative to the larger of |ddv| and the crank-pin acceleration
    L2 omega2^2: near the rigid limit ddv is a small difference of rigid-body
    accelerations, whose rounding sets the floor.

    Parameters
    ----------
    linkage : int
        Linkage code (``flexmech.core.layout``).
    p : ndarray, shape (1, N_CONSTANTS)
        Constants of the case.
    geometry : ndarray, shape (g,)
        The linkage's dimensionless geometry (``eom.rigid_table``) [1].
    model : int
        The model of the elastic link (``MODEL_*`` of ``flexmech.core.layout``). The
        iteration matrix is the thesis model's at rest whatever the model: the
        foreshortening terms are of second order in v and leave it unchanged at rest.
    v0, vd0 : ndarray, shape (n, 1)
        State at theta2 = 0: deflections [m] and rates [m/s]; not modified.
    dt : float
        Time step [s]; step k ends at crank angle omega2 (k + 1) dt.
    n_steps, stride : int
        Steps to take; store the state every ``stride`` steps.
    V, VD : ndarray, shape (samples, n, 1)
        Output histories of (v, dv) [m], [m/s], sample 0 at theta2 = 0, at least
        n_steps // stride + 1 samples; samples after a failure are left untouched.
    coeffs : ndarray, shape (4,)
        alpha_m, alpha_f, gamma, beta [1] (``flexmech.solve.settings``,
        ``generalized_alpha_coefficients``).
    J_chol : ndarray, shape (n, 3)
        Bands of the Cholesky factor of the dimensionless iteration matrix
        (1 + gamma' alpha) I + (beta' + gamma' beta) S (``banded.band_cholesky``).
    tol : float
        Newton tolerance [1], relative to the acceleration scale.
    max_iter : int
        Newton iterations allowed per step.

    Returns
    -------
    status : int
        OK, NONFINITE, NEWTON_FAILED or DIVERGED (``flexmech.core.layout``).
    step : int
        The step reached: n_steps if OK, else the 1-based step at which the case stopped.
    """
    am = coeffs[0]
    af = coeffs[1]
    gamma = coeffs[2]
    beta = coeffs[3]
    n = v0.shape[0]
    om2 = p[0, P_OMEGA2]
    work, accs, forces = eom.scratch(linkage, n, 1)
    rigid = np.empty((1, 1, eom.table_width(linkage)))
    tab = np.zeros(1, dtype=np.int64)
    v = v0.copy()
    vd = vd0.copy()
    acc = np.empty((n, 1))
    eom.rigid_table(linkage, 0.0, 0.0, geometry, rigid[0])
    row = np.int64(0)  # the table's one row; not a literal 0 (``eom``, Literals)
    damped = eom.is_damped(linkage, p)
    eom.evaluate(linkage, model, damped, rigid, tab, row, v, vd, p, acc, work, accs, forces)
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
        eom.rigid_table(linkage, theta1, 0.0, geometry, rigid[0])
        converged = False
        for _ in range(max_iter):
            for i in range(n):
                vt[i, 0] = vhat[i] + bp * x[i]
                vdt[i, 0] = vdhat[i] + gp * x[i]
            eom.evaluate(linkage, model, damped, rigid, tab, row, vt, vdt, p, f, work, accs, forces)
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
        state = check_state(v, vd, np.int64(0), p[0, P_BOUND])
        if state != OK:
            return state, step + 1
        if (step + 1) % stride == 0:
            V[(step + 1) // stride] = v
            VD[(step + 1) // stride] = vd
    return OK, n_steps
