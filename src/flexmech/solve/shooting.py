"""The periodic steady state of a damped case, by shooting, and by brute force.

With damping the response settles, after the start-up transient, on a motion of period
one revolution: y(T) = y(0) for the state y = (v, dv) at theta2 = 0. Shooting finds
that y(0) by Newton's method on the one-revolution map P: solve (J - I) dy = -(P(y) - y)
with J = dP/dy by finite differences, all 2n + 1 runs of an iteration in one lockstep
RK4 call (``drivers.revolution``). ``settled`` integrates revolution after revolution
from rest instead: the independent check of the shooting.
"""

from __future__ import annotations

import numpy as np

from ..core import layout
from ..errors import ParameterError, SolverError
from ..model.mechanism import Mechanism
from .drivers import midpoint, revolution, run_case
from .settings import Settings, resolve_steps


def shoot(
    mech: Mechanism, settings: Settings | None = None, tol: float = 1e-10, max_iter: int = 20
):
    """(v0, vd0, residuals): the periodic state at theta2 = 0 and |P(y) - y| per iteration
    (scaled by L3 and L3 omega1, relative to the largest state).

    Newton from rest on P(y) = y, J = dP/dy by forward differences of 1e-6 in the scaled
    state; each iteration is one lockstep RK4 call of 2n + 1 revolutions.

    Parameters
    ----------
    mech : Mechanism
        The case; it should be damped (``Mechanism.with_damping_ratio``), or the periodic
        state need not be unique or attracting.
    settings : Settings, optional
        Its step (``resolve_steps``, integrator taken as RK4) and ``model``; default
        ``Settings()``.
    tol : float
        Largest accepted residual [1]: max |P(y) - y| over max |P(y)| in the scaled state.
    max_iter : int
        Newton iterations allowed.

    Returns
    -------
    v0 : ndarray, shape (n,)
        Deflections of the periodic state at theta2 = 0 [m].
    vd0 : ndarray, shape (n,)
        Their rates [m/s].
    residuals : list of float
        The relative residual of each iteration [1], the last one <= ``tol``.

    Raises
    ------
    ParameterError
        If the step is refused, a revolution is too large (``drivers.revolution``), or the
        linkage is rigid (no elastic link: no state).
    SolverError
        If a revolution fails, or Newton does not converge in ``max_iter`` iterations: a
        failed computation, not bad input.
    """
    mech.require_elastic_link(
        "it has no steady state to shoot for: its motion is its kinematics, periodic from the start"
    )
    settings = settings or Settings()
    steps = resolve_steps(mech, settings)
    n = mech.n_coordinates
    sv, svd = mech.L3, mech.L3 * mech.omega1
    y = np.zeros(2 * n)  # scaled (v/sv, dv/svd); Newton from rest
    eps = 1e-6
    residuals = []
    for _ in range(max_iter):
        cols = np.repeat(y[:, None], 2 * n + 1, axis=1)
        cols[np.arange(2 * n), np.arange(1, 2 * n + 1)] += eps
        try:
            v, vd = revolution(mech, cols[:n] * sv, cols[n:] * svd, steps, model=settings.model)
        except SolverError as exc:
            raise SolverError(f"shooting: {exc}", exc.status, exc.crank_angle_deg) from None
        P = np.vstack([v / sv, vd / svd])
        r = P[:, 0] - y
        residuals.append(float(np.abs(r).max() / max(np.abs(P[:, 0]).max(), 1e-300)))
        if residuals[-1] <= tol:
            return y[:n] * sv, y[n:] * svd, residuals
        J = (P[:, 1:] - P[:, :1]) / eps
        y = y + np.linalg.solve(J - np.eye(2 * n), -r)
    raise SolverError(
        f"shooting did not converge in {max_iter} iterations (last residual {residuals[-1]:.2e}): "
        "is the case damped and stable?",
        layout.NEWTON_FAILED,
        float("nan"),
    )


def settled(
    mech: Mechanism, settings: Settings | None = None, tol: float = 1e-9, max_cycles: int = 400
):
    """Integrate from rest until two successive revolutions differ by < tol (relative):
    the brute-force steady state; returns (last revolution's midpoint, revolutions).

    Parameters
    ----------
    mech : Mechanism
        The case (damped, for a steady state to be reached).
    settings : Settings, optional
        Integrator, step, samples and model of each revolution (``cycles`` is replaced
        by 1); default ``Settings()``.
    tol : float
        Largest accepted max |difference| of the midpoint histories of two successive
        revolutions, relative to the later one's max |v_mid| [1].
    max_cycles : int
        Revolutions allowed.

    Returns
    -------
    mid : ndarray, shape (samples_per_cycle + 1,)
        The first elastic link's midpoint deflection over the last revolution [m] (the
        coupler's; a rigid coupler's elastic rocker's), theta2 from 0 to
        2 pi.
    revolutions : int
        Revolutions integrated from rest.

    Raises
    ------
    ParameterError
        If the revolutions still differ after ``max_cycles``.
    SolverError
        If a revolution stops early (``drivers.run_case``).
    """
    settings = settings or Settings()
    state_v, state_vd = None, None
    previous = None
    for k in range(1, max_cycles + 1):
        run = run_case(mech, Settings(**{**settings.as_dict(), "cycles": 1.0}), state_v, state_vd)
        # The first elastic link's (the coupler's, but a rigid one's; the others follow).
        mid = midpoint(run.V[:, : mech.link_beams()[0].n_masses])
        state_v, state_vd = run.V[-1], run.VD[-1]
        if previous is not None and np.abs(mid - previous).max() <= tol * np.abs(mid).max():
            return mid, k
        previous = mid
    raise ParameterError(f"no steady state within {max_cycles} revolutions")
