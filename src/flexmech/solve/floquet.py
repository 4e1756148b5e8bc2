"""Dynamic stability of the coupler: Floquet multipliers of the linearised equations.

About v = 0 the linearised model (``model="linear"``) is affine in (v, dv) with
coefficients periodic in theta2 with the period of one revolution, T = 2 pi/omega2. Its
homogeneous part y' = A(t) y, y = (v, dv), has the monodromy matrix Phi = Y(T), Y(0) = I;
the coupler is unstable where a Floquet multiplier (eigenvalue of Phi) lies outside the
unit circle.

Phi comes from 2n + 1 runs of the same case, one from rest and one from each unit initial
condition; by superposition column k of Phi is (y_k(T) - y_0(T)) / eps (both schemes are
linear in y, so this is exactly their monodromy of the homogeneous system).
``mathieu_trapezoidal_monodromy`` runs the same trapezoidal runs on the Mathieu equation,
whose stability chart is known, through the same kernel: the check of the charts' method.
``floquet_of`` computes the RK4 monodromy of any small linear periodic system
y' = A(t) y in numpy (the check of the RK4 kernel's lockstep columns).
"""

from __future__ import annotations

import math

import numpy as np

from ..core import layout
from ..core.banded import band_cholesky
from ..core.generalized_alpha import generalized_alpha
from ..core.layout import MATHIEU
from ..errors import ParameterError, SolverError
from ..model.checks import positive_int
from ..model.mechanism import Mechanism
from . import budget
from .drivers import (
    MAX_NEWTON_ITERATIONS,
    MESSAGES,
    case_constants,
    iteration_matrix,
    response,
    revolution,
)
from .linkages import linkage_of
from .settings import (
    MIN_STEPS_PER_CYCLE,
    NEWTON_TOL,
    Settings,
    generalized_alpha_coefficients,
    least_steps,
    resolve_steps,
    rk4_step_limit,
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
#: With the default step, a monodromy whose Newton iterations fail is retried with the
#: step halved, this many times at most: the bending modes' rule does not see the axial
#: load, which dominates a coupler of little bending stiffness.
MAX_STEP_HALVINGS = 5
METHODS = ("trapezoidal", "rk4")


def default_steps(mech: Mechanism) -> int:
    """Default steps per revolution of the monodromy.

    ``STEP_REFINEMENT`` times the RK4 default of the undamped coupler (the trapezoidal
    rule resolves its modes, and is stable at any step: damping needs no smaller one),
    never below ``MIN_STEPS_PER_CYCLE``.

    Parameters
    ----------
    mech : Mechanism
        The case.

    Returns
    -------
    int
        Steps per revolution [1].
    """
    undamped = mech.replace(rayleigh_alpha=0.0, rayleigh_beta=0.0)
    return max(
        MIN_STEPS_PER_CYCLE,
        STEP_REFINEMENT * resolve_steps(undamped, Settings(samples_per_cycle=1)),
    )


def _monodromy_steps(mech: Mechanism, steps_per_cycle, method: str) -> int:
    """The monodromy's step count, checked with messages in the monodromy's own terms."""
    steps = positive_int("steps_per_cycle", steps_per_cycle, "steps per revolution [1]")
    if method == "rk4":
        limit = rk4_step_limit(mech)
        if mech.cycle_time / steps > limit:
            raise ParameterError(
                f"steps_per_cycle = {steps} is not allowed for the RK4 monodromy: its step "
                f"{mech.cycle_time / steps:.4g} s is above RK4's stability limit {limit:.4g} s; "
                f"use at least {math.ceil(mech.cycle_time / limit)}, or the trapezoidal rule"
            )
    elif steps < MIN_STEPS_PER_CYCLE:
        raise ParameterError(
            f"steps_per_cycle = {steps} is not allowed for the monodromy: the crank-angle "
            f"dependent coefficients need at least {MIN_STEPS_PER_CYCLE} steps per revolution"
        )
    return steps


def _check_monodromy(mech: Mechanism, steps: int, at_least: bool = False) -> float:
    """Refuse a monodromy too large for memory or time; return its work [mass-steps]."""
    n = mech.n_coordinates
    what = (
        f"the monodromy of {n} elastic coordinates ({2 * n + 1} runs of one revolution at "
        f"{'at least ' if at_least else ''}{steps} steps)"
    )
    budget.require_memory(what, budget.dense_bytes(2 * n, 6) + budget.dense_bytes(n, 9))
    work = float(2 * n + 1) * steps * n
    budget.require_work(what, work)
    return work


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
        Steps per revolution; default ``default_steps`` (trapezoidal; the RK4 default of
        ``settings.resolve_steps`` for "rk4"), halved up to ``MAX_STEP_HALVINGS`` times
        where the trapezoidal rule's Newton iterations fail.
    method : str
        ``"trapezoidal"`` or ``"rk4"`` (``METHODS``).

    Returns
    -------
    ndarray, shape (2n, 2n)
        The monodromy matrix [1], deflections first.

    Raises
    ------
    ParameterError
        For an unknown ``method``, a step count the method cannot take (named in the
        message), a monodromy too large for memory or time (``budget``), or a rigid
        linkage (no elastic link: no state).
    SolverError
        If a run failed: its state became non-finite, or Newton did not converge (at the
        finest default step tried, or at the step given). Never a verdict.
    """
    mech.require_elastic_link(
        "it has no Floquet multipliers: its motion is its kinematics, periodic by construction"
    )
    if method not in METHODS:
        raise ParameterError(
            f"method = {method!r} is not allowed: choose one of {', '.join(METHODS)}"
        )
    given = steps_per_cycle is not None
    if method == "rk4":
        if not given:
            steps_per_cycle = max(
                MIN_STEPS_PER_CYCLE,
                STEP_REFINEMENT * resolve_steps(mech, Settings(samples_per_cycle=1)),
            )
        steps = _monodromy_steps(mech, steps_per_cycle, method)
        work = _check_monodromy(mech, steps)
        if work > budget.PROGRESS_WORK:
            budget.notice(f"RK4 monodromy, {2 * mech.n_coordinates + 1} runs in lockstep", work)
        v0, vd0, ev, evd = _unit_starts(mech)
        try:
            end_v, end_vd = revolution(mech, v0, vd0, steps, model="linear", bound=np.inf)
        except SolverError as exc:
            raise SolverError(
                f"the RK4 monodromy failed: {MESSAGES[exc.status]}", exc.status, math.nan
            ) from None
        return _columns(end_v, end_vd, ev, evd)
    if not given:  # a bound of the default first: no eigenproblem for a monodromy too large
        undamped = mech.replace(rayleigh_alpha=0.0, rayleigh_beta=0.0)
        least = STEP_REFINEMENT * least_steps(undamped, Settings(samples_per_cycle=1))
        _check_monodromy(mech, least, at_least=True)
    steps = _monodromy_steps(mech, steps_per_cycle if given else default_steps(mech), method)
    halvings = 0
    while True:
        try:
            return _trapezoidal_monodromy(mech, steps)
        except SolverError as exc:
            newton = exc.status == layout.NEWTON_FAILED
            if newton and not given and halvings < MAX_STEP_HALVINGS:
                steps *= 2
                halvings += 1
                continue
            if given:
                where = f"{steps} steps per revolution, as given"
            elif newton:
                where = f"at the default step and at it halved {halvings} times"
            else:
                where = "at the default step"
            raise SolverError(f"{exc} ({where})", exc.status, exc.crank_angle_deg) from None


def _unit_starts(mech: Mechanism):
    """The 2n + 1 starts of the columns: rest, then unit deflections, then unit rates."""
    n = mech.n_coordinates
    B = 2 * n + 1
    # Unit initial conditions: any size works for a linear system; 1e-3 L3 keeps the
    # differences well above the rounding of a large forced response.
    ev, evd = 1e-3 * mech.L3, 1e-3 * mech.L3 * mech.omega1
    v0 = np.zeros((n, B))
    vd0 = np.zeros((n, B))
    for k in range(n):
        v0[k, 1 + k] = ev
        vd0[k, 1 + n + k] = evd
    return v0, vd0, ev, evd


def _columns(end_v, end_vd, ev, evd) -> np.ndarray:
    y = np.vstack([end_v / ev, end_vd / evd])
    return y[:, 1:] - y[:, :1]


def _trapezoidal_monodromy(mech: Mechanism, steps: int) -> np.ndarray:
    """The 2n + 1 columns by the trapezoidal rule, one run each; SolverError if one fails."""
    n = mech.n_coordinates
    work = _check_monodromy(mech, steps)
    p = case_constants(mech)
    # The linear system has no meaning-of-deflection limit: let the forced run (column 0)
    # grow as it will, the differences are what count.
    p[:, layout.P_BOUND] = np.inf
    v0, vd0, ev, evd = _unit_starts(mech)
    dt = mech.cycle_time / steps
    J = iteration_matrix(mech, dt, generalized_alpha_coefficients(1.0))
    progress = None
    if work > budget.PROGRESS_WORK:
        progress = budget.Progress(
            f"monodromy, {2 * n + 1} runs of {n} masses at {steps} steps", 2 * n + 1
        )
    try:
        end_v, end_vd = _trapezoidal_runs(
            linkage_of(mech).code,
            p,
            linkage_of(mech).geometry(mech.as_dict()),
            v0,
            vd0,
            dt,
            steps,
            J,
            progress,
        )
    finally:
        if progress is not None:
            progress.close()
    return _columns(end_v, end_vd, ev, evd)


def _trapezoidal_runs(linkage, p, geometry, v0, vd0, dt, steps, J, progress=None):
    """End states of one revolution of the trapezoidal rule from each start (columns of
    v0, vd0), by the generalized-alpha kernel at rho_inf = 1; SolverError if a run fails.

    Any system of ``flexmech.core.eom`` the kernel steps: the coupler (``monodromy``) or
    the Mathieu equation (``mathieu_trapezoidal_monodromy``), with its constants ``p``
    (1, N_CONSTANTS), geometry, and the band Cholesky factor J of its Newton matrix.
    """
    n, B = v0.shape
    end_v, end_vd = np.zeros((n, B)), np.zeros((n, B))
    coeffs = np.array(generalized_alpha_coefficients(1.0))
    for c in range(B):
        V, VD = np.zeros((2, n, 1)), np.zeros((2, n, 1))
        state, step = generalized_alpha(
            linkage,
            p,
            geometry,
            layout.MODEL_LINEAR,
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
            angle = 360.0 * step / steps
            raise SolverError(
                f"the monodromy failed: {MESSAGES[state]} at crank angle {angle:.2f} degrees "
                f"in run {c + 1} of {B}",
                state,
                angle,
            )
        end_v[:, c], end_vd[:, c] = V[1, :, 0], VD[1, :, 0]
        if progress is not None:
            progress.update(c + 1)
    return end_v, end_vd


def multipliers(phi: np.ndarray) -> np.ndarray:
    """Floquet multipliers (eigenvalues of Phi), largest modulus first.

    Parameters
    ----------
    phi : ndarray, shape (m, m)
        A monodromy matrix (``monodromy``) [1].

    Returns
    -------
    ndarray of complex, shape (m,)
        Its eigenvalues [1], by decreasing modulus (ties in their original order).

    Raises
    ------
    SolverError
        If ``phi`` is not finite: it holds no verdict.
    """
    if not np.all(np.isfinite(phi)):
        raise SolverError(
            "the monodromy matrix is not finite: it has no multipliers", layout.NONFINITE, math.nan
        )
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
        max |mu| [1]: the case is unstable where it exceeds 1 + ``STABILITY_TOL``.

    Raises
    ------
    ParameterError, SolverError
        As ``monodromy``.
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
    n = mech.n_coordinates
    sv, svd = mech.L3, mech.L3 * mech.omega1
    zero = np.zeros(n)
    f0, _ = response(mech, theta2, zero, zero, model="linear")
    A = np.zeros((2 * n, 2 * n))
    A[:n, n:] = np.eye(n) * (svd / sv)
    for k in range(n):
        e = np.zeros(n)
        e[k] = 1.0
        A[n:, k] = (response(mech, theta2, e * sv, zero, model="linear")[0] - f0) * (sv / svd) / sv
        A[n:, n + k] = (response(mech, theta2, zero, e * svd, model="linear")[0] - f0) / svd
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

    By RK4 in numpy (``floquet_of``); its stability chart is known (tongues
    delta = 1/4 +- eps/2 and 1 - eps^2/12 < delta < 1 + 5 eps^2/12, Nayfeh & Mook 1979).
    The charts' own method on the same equation is ``mathieu_trapezoidal_monodromy``.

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


def mathieu_trapezoidal_monodromy(delta: float, eps: float, steps: int) -> np.ndarray:
    """Monodromy of x'' + (delta + eps cos t) x = 0 over [0, 2 pi] by the charts' method.

    The same runs as ``monodromy`` (default method) takes for the coupler: the
    generalized-alpha kernel at rho_inf = 1 (the trapezoidal rule) with its Newton
    iterations on a constant matrix, 2n + 1 = 3 runs (rest, unit x, unit x') and their
    differences, here on the Mathieu equation (``flexmech.core.mathieu``, omega2 = 1 so
    that theta2 = t). It checks the method of the stability charts on a known chart.

    Parameters
    ----------
    delta, eps : float
        The Mathieu parameters [1]; delta > -(steps/pi)^2, so that Newton's matrix
        1 + h^2 delta/4 (h = 2 pi/steps) is positive.
    steps : int
        Steps over the period 2 pi.

    Returns
    -------
    ndarray, shape (2, 2)
        The monodromy of (x, x') [1].

    Raises
    ------
    SolverError
        If a run failed (Newton did not converge, or the state became non-finite).
    """
    p = np.zeros((1, layout.N_CONSTANTS))
    p[0, layout.P_OMEGA2] = 1.0
    p[0, layout.P_L2] = 1.0  # Newton's acceleration scale L2 omega2^2: 1, as |x''| of a unit x
    p[0, layout.P_BOUND] = np.inf
    dt = 2.0 * math.pi / steps
    am, af, _, beta = generalized_alpha_coefficients(1.0)
    # Newton's matrix x - f(vhat + beta' x): 1 + beta' delta, the Jacobian at eps = 0 (as
    # ``drivers.iteration_matrix`` leaves out the crank-angle terms of the coupler).
    J = band_cholesky(np.array([[1.0 + dt * dt * beta * (1.0 - af) / (1.0 - am) * delta]]))
    v0 = np.array([[0.0, 1.0, 0.0]])
    vd0 = np.array([[0.0, 0.0, 1.0]])
    end_v, end_vd = _trapezoidal_runs(MATHIEU, p, np.array([delta, eps]), v0, vd0, dt, steps, J)
    return _columns(end_v, end_vd, 1.0, 1.0)
