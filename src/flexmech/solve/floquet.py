"""Dynamic stability of the coupler: Floquet multipliers of the linearised equations.

About v = 0 the linearised model (``model="linear"``) is affine in (v, dv) with
coefficients periodic in theta2 with the period of one revolution, T = 2 pi/omega2. Its
homogeneous part y' = A(t) y, y = (v, dv), has the monodromy matrix Phi = Y(T), Y(0) = I;
the coupler is unstable where a Floquet multiplier (eigenvalue of Phi) lies outside the
unit circle.

Phi comes from 2n + 1 runs of the same case, one from rest and one from each unit initial
condition; by superposition column k of Phi is (y_k(T) - y_0(T)) / eps (both schemes are
linear in y, so this is exactly their monodromy of the homogeneous system).
``floquet_of`` computes the monodromy of any small linear periodic system y' = A(t) y
the same way in numpy; it checks the method on the Mathieu equation, whose stability
chart is known.
"""

from __future__ import annotations

import math

import numpy as np

from ..core import layout
from ..core.generalized_alpha import generalized_alpha
from ..errors import ParameterError, SolverError
from ..model.mechanism import Mechanism
from .drivers import MAX_NEWTON_ITERATIONS, case_constants, iteration_matrix, response, revolution
from .linkages import SLIDER_CRANK
from .settings import (
    MIN_STEPS_PER_CYCLE,
    NEWTON_TOL,
    Settings,
    generalized_alpha_coefficients,
    resolve_steps,
)

#: A multiplier counts as outside the unit circle beyond 1 + STABILITY_TOL. The
#: trapezoidal rule keeps an undamped mode's multiplier on the unit circle (|R| = 1), so
#: numerical error alone moves |mu| only by the error of Phi: the Newton tolerance
#: (1e-10 of the accelerations) and rounding. A pair of multipliers meeting on the unit
#: circle (a tongue boundary) is defective, and there a perturbation delta of Phi moves
#: them by ~sqrt(delta): sqrt(1e-10) = 1e-5, and the tolerance is ten times that.
STABILITY_TOL = 1e-4


#: Default steps per revolution, in units of RK4's default (80 % of its limit).
STEP_REFINEMENT = 4
METHODS = ("trapezoidal", "rk4")


def monodromy(
    mech: Mechanism, steps_per_cycle: int | None = None, method: str = "trapezoidal"
) -> np.ndarray:
    """Phi (2n, 2n) over one revolution in the scaled state (v/L3, dv/(L3 omega1)).

    ``method``: "trapezoidal" (default) is generalized-alpha with rho_inf = 1, i.e. the
    trapezoidal rule, which neither damps nor amplifies an undamped linear mode at any step
    (|R| = 1): no mode's instability is hidden by numerical damping. "rk4" runs the 2n + 1
    columns in lockstep in one kernel call; it damps each mode by about (omega h)^6/144 per
    step, so its high modes look more stable than they are (it serves as a cross-check).

    Parameters
    ----------
    mech : Mechanism
        The case; its Rayleigh damping, if any, is part of the linearised system.
    steps_per_cycle : int, optional
        Steps per revolution; default ``STEP_REFINEMENT`` times the RK4 default of
        ``settings.resolve_steps``. Rounded up by ``resolve_steps`` as for a run.
    method : str
        ``"trapezoidal"`` or ``"rk4"`` (``METHODS``).

    Returns
    -------
    ndarray, shape (2n, 2n)
        The monodromy matrix [1], deflections first; all ``inf`` if a run failed
        (non-finite state or Newton failure), so that the case reads as unstable.

    Raises
    ------
    ParameterError
        For an unknown ``method``, or a step count ``resolve_steps`` refuses.
    """
    if method not in METHODS:
        raise ParameterError(
            f"method = {method!r} is not allowed: choose one of {', '.join(METHODS)}"
        )
    n = mech.n_masses
    if steps_per_cycle is None:
        # The trapezoidal rule is generalized-alpha: its crank-angle terms need its minimum.
        steps_per_cycle = max(
            MIN_STEPS_PER_CYCLE,
            STEP_REFINEMENT * resolve_steps(mech, Settings(samples_per_cycle=1)),
        )
    steps = resolve_steps(
        mech,
        Settings(
            steps_per_cycle=steps_per_cycle,
            samples_per_cycle=1,
            integrator="rk4" if method == "rk4" else "generalized-alpha",
        ),
    )
    B = 2 * n + 1
    p = case_constants(mech)
    # The linear system has no meaning-of-deflection limit: let the forced run (column 0)
    # grow as it will, the differences are what count.
    p[:, layout.P_BOUND] = np.inf
    # Unit initial conditions: any size works for a linear system; 1e-3 L3 keeps the
    # differences well above the rounding of a large forced response.
    ev, evd = 1e-3 * mech.L3, 1e-3 * mech.L3 * mech.omega1
    v0 = np.zeros((n, B))
    vd0 = np.zeros((n, B))
    for k in range(n):
        v0[k, 1 + k] = ev
        vd0[k, 1 + n + k] = evd
    end_v, end_vd = np.zeros((n, B)), np.zeros((n, B))
    if method == "rk4":
        try:
            end_v, end_vd = revolution(mech, v0, vd0, steps, nonlinear=False, bound=np.inf)
        except SolverError:
            return np.full((2 * n, 2 * n), np.inf)
    else:
        coeffs = np.array(generalized_alpha_coefficients(1.0))
        dt = mech.cycle_time / steps
        J = iteration_matrix(mech, dt, coeffs)
        geometry = SLIDER_CRANK.geometry(mech.as_dict())
        for c in range(B):
            V, VD = np.zeros((2, n, 1)), np.zeros((2, n, 1))
            state, _ = generalized_alpha(
                SLIDER_CRANK.code,
                p,
                geometry,
                False,
                v0[:, c : c + 1].copy(),
                vd0[:, c : c + 1].copy(),
                dt,
                steps,
                steps,
                V,
                VD,
                coeffs,
                J,
                NEWTON_TOL,
                MAX_NEWTON_ITERATIONS,
            )
            if state != layout.OK:
                return np.full((2 * n, 2 * n), np.inf)
            end_v[:, c], end_vd[:, c] = V[1, :, 0], VD[1, :, 0]
    y = np.vstack([end_v / ev, end_vd / evd])
    return y[:, 1:] - y[:, :1]


def multipliers(phi: np.ndarray) -> np.ndarray:
    """Floquet multipliers (eigenvalues of Phi), largest modulus first.

    Parameters
    ----------
    phi : ndarray, shape (m, m)
        A monodromy matrix (``monodromy``) [1].

    Returns
    -------
    ndarray of complex, shape (m,)
        Its eigenvalues [1], by decreasing modulus (ties in their original order); all
        ``inf`` if ``phi`` is not finite.
    """
    if not np.all(np.isfinite(phi)):
        return np.full(phi.shape[0], np.inf + 0j)
    mu = np.linalg.eigvals(phi)
    return mu[np.argsort(-np.abs(mu), kind="stable")]


def largest_modulus(mech: Mechanism, steps_per_cycle: int | None = None) -> float:
    """The largest |Floquet multiplier| of the case, by the default (trapezoidal) method.

    Parameters
    ----------
    mech : Mechanism
        The case.
    steps_per_cycle : int, optional
        Steps per revolution (``monodromy``).

    Returns
    -------
    float
        max |mu| [1]: the case is unstable where it exceeds 1 + ``STABILITY_TOL``
        (``inf`` if a run failed).
    """
    return float(np.abs(multipliers(monodromy(mech, steps_per_cycle))[0]))


def state_matrix(mech: Mechanism, theta2: float) -> np.ndarray:
    """A(theta2) of the linearised homogeneous system in the scaled state, from the kernel.

    The columns are differences of ``drivers.response`` (linear model) for unit
    perturbations of the scaled state (v/L3, dv/(L3 omega1)), exact for the affine
    model; time stays in seconds.

    Parameters
    ----------
    mech : Mechanism
        The case.
    theta2 : float
        Crank angle [rad].

    Returns
    -------
    ndarray, shape (2n, 2n)
        A with d/dt (scaled y) = A (scaled y) [1/s], deflections first.
    """
    n = mech.n_masses
    sv, svd = mech.L3, mech.L3 * mech.omega1
    zero = np.zeros(n)
    f0, _ = response(mech, theta2, zero, zero, nonlinear=False)
    A = np.zeros((2 * n, 2 * n))
    A[:n, n:] = np.eye(n) * (svd / sv)
    for k in range(n):
        e = np.zeros(n)
        e[k] = 1.0
        A[n:, k] = (response(mech, theta2, e * sv, zero, nonlinear=False)[0] - f0) * (sv / svd) / sv
        A[n:, n + k] = (response(mech, theta2, zero, e * svd, nonlinear=False)[0] - f0) / svd
    return A


def floquet_of(A_of_t, period: float, steps: int, dim: int) -> np.ndarray:
    """RK4 monodromy of y' = A(t) y over ``period`` in ``steps`` steps (numpy).

    Parameters
    ----------
    A_of_t : callable
        ``A_of_t(t)`` -> ndarray, shape (dim, dim): the system matrix at time t [1/unit
        of t].
    period : float
        The period of A, in the unit of t.
    steps : int
        RK4 steps over one period.
    dim : int
        Dimension of the state.

    Returns
    -------
    ndarray, shape (dim, dim)
        Y(period) with Y(0) = I [1].
    """
    Y = np.eye(dim)
    h = period / steps
    for k in range(steps):
        t = k * h
        k1 = A_of_t(t) @ Y
        k2 = A_of_t(t + h / 2) @ (Y + h / 2 * k1)
        k3 = A_of_t(t + h / 2) @ (Y + h / 2 * k2)
        k4 = A_of_t(t + h) @ (Y + h * k3)
        Y = Y + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return Y


def mathieu_monodromy(delta: float, eps: float, steps: int = 2000) -> np.ndarray:
    """Monodromy of the Mathieu equation x'' + (delta + eps cos t) x = 0 over t in [0, 2 pi].

    The check of the method: its stability chart is known (tongues delta = 1/4 +- eps/2
    and 1 - eps^2/12 < delta < 1 + 5 eps^2/12, Nayfeh & Mook 1979).

    Parameters
    ----------
    delta, eps : float
        The Mathieu parameters [1].
    steps : int
        RK4 steps over the period 2 pi.

    Returns
    -------
    ndarray, shape (2, 2)
        The monodromy of (x, x') [1].
    """
    return floquet_of(
        lambda t: np.array([[0.0, 1.0], [-(delta + eps * math.cos(t)), 0.0]]), 2 * math.pi, steps, 2
    )
