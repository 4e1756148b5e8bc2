"""A second discretisation of the continuous coupler: Galerkin on pinned-beam sine modes.

The approach of Viscomi & Ayre (1971). Differentiating the bending moment of the left
part (2.62, corrected in ``docs/conventions.md``) twice and using EI v'' = M (2.61) gives the
continuous equation of motion

    rho A a_y + EI v'''' - (N v')' = 0,      N(x) = F43_x - int_x^L rho A a_x dxi,

N the axial tension, F43_x (2.75 corrected) the slider's pull on the coupler at B. With
v = sum_k q_k sin(k pi x / L3), weighting by each mode and integrating by parts (the
boundary terms vanish: v = v'' = 0 at both pins),

    rho A (L3/2) (ddq_j - omega3^2 q_j) + EI (j pi/L3)^4 (L3/2) q_j
        + sum_k q_k int N0 phi_j' phi_k' dx = -rho A int phi_j (aA_y + alpha3 x) dx,

linearised: N is taken at v = 0 (N0, a quadratic in x) as in the lumped linear model.
The integrals are computed by Gauss-Legendre quadrature, exact for these polynomials
times sines at the orders used. Plain numpy and scipy: no code shared with ``lumped``.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp

from ..model.mechanism import Mechanism


def _rigid(mech: Mechanism, theta2: float):
    L2, L3, w = mech.L2, mech.L3, mech.omega2
    th3 = math.asin((mech.e - L2 * math.sin(theta2)) / L3)  # L2 sin th2 + L3 sin th3 = e
    om3 = -L2 * w * math.cos(theta2) / (L3 * math.cos(th3))
    al3 = (L2 * w**2 * math.sin(theta2) + L3 * om3**2 * math.sin(th3)) / (L3 * math.cos(th3))
    aAx = -L2 * w**2 * math.cos(theta2 - th3)
    aAy = L2 * w**2 * (math.cos(theta2) * math.sin(th3) - math.sin(theta2) * math.cos(th3))
    dds4 = -L2 * w**2 * math.cos(theta2) - L3 * al3 * math.sin(th3) - L3 * om3**2 * math.cos(th3)
    return th3, om3, al3, aAx, aAy, -mech.M4 * dds4


class GalerkinModel:
    """Linearised coupler on ``modes`` sine modes; ``rhs`` for scipy's solve_ivp.

    Parameters
    ----------
    mech : Mechanism
        The case (undamped: Rayleigh damping is not part of this model).
    modes : int
        Number of sine modes phi_k = sin(k pi x/L3), k = 1..modes.
    quadrature : int
        Gauss-Legendre points on [0, L3] for the integrals over the coupler.

    Attributes
    ----------
    x, w : ndarray, shape (quadrature,)
        Quadrature points [m] and weights [m] on [0, L3].
    phi, dphi : ndarray, shape (modes, quadrature)
        The modes [1] and their slopes [1/m] at the points.
    stiff : ndarray, shape (modes,)
        EI (k pi/L3)^4 [N/m^2].
    """

    def __init__(self, mech: Mechanism, modes: int = 8, quadrature: int = 64):
        self.mech, self.N = mech, modes
        L = mech.L3
        xg, wg = np.polynomial.legendre.leggauss(quadrature)
        self.x = 0.5 * L * (xg + 1.0)
        self.w = 0.5 * L * wg
        k = np.arange(1, modes + 1)[:, None]
        self.phi = np.sin(k * np.pi * self.x / L)
        self.dphi = (k * np.pi / L) * np.cos(k * np.pi * self.x / L)
        self.stiff = mech.EI * (np.arange(1, modes + 1) * np.pi / L) ** 4

    def coefficients(self, theta2: float):
        """(forcing F_j, geometric matrix G_jk) at crank angle theta2 for unit q.

        Parameters
        ----------
        theta2 : float
            Crank angle [rad].

        Returns
        -------
        F : ndarray, shape (modes,)
            Modal forcing -rho A int phi_j (aA_y + alpha3 x) dx [N].
        G : ndarray, shape (modes, modes)
            Geometric stiffness int N0 phi_j' phi_k' dx of the axial tension at v = 0
            [N/m].
        omega3 : float
            Coupler angular velocity [rad/s] (for the -omega3^2 q_j term).
        """
        mech, x, L = self.mech, self.x, self.mech.L3
        rhoA = mech.rho * mech.A
        th3, om3, al3, aAx, aAy, FX = _rigid(mech, theta2)
        ay0 = aAy + al3 * x
        # F43_y at v = 0 (moments about A of the transverse inertia), then F43_x (2.75).
        F43y = np.sum(self.w * rhoA * x * ay0) / L
        F43x = FX / math.cos(th3) + F43y * math.tan(th3)
        # N0(x) = F43_x - int_x^L rho A (aA_x - omega3^2 xi) d xi, in closed form.
        N0 = F43x - rhoA * (aAx * (L - x) - 0.5 * om3**2 * (L**2 - x**2))
        G = (self.dphi * (self.w * N0)) @ self.dphi.T
        F = -rhoA * (self.phi @ (self.w * ay0))
        return F, G, om3

    def rhs(self, t: float, y: np.ndarray) -> np.ndarray:
        """dy/dt for y = (q, dq), the signature of ``scipy.integrate.solve_ivp``.

        Parameters
        ----------
        t : float
            Time from theta2 = 0 [s]; theta2 = omega2 t.
        y : ndarray, shape (2 modes,)
            Modal amplitudes q [m] and their rates dq [m/s].

        Returns
        -------
        ndarray, shape (2 modes,)
            (dq [m/s], ddq [m/s^2]).
        """
        q, dq = y[: self.N], y[self.N :]
        F, G, om3 = self.coefficients(self.mech.omega2 * t)
        mass = self.mech.rho * self.mech.A * self.mech.L3 / 2
        ddq = (F - G @ q - self.stiff * (self.mech.L3 / 2) * q) / mass + om3**2 * q
        return np.concatenate([dq, ddq])

    def midpoint(self, q: np.ndarray) -> np.ndarray:
        """Deflection at x = L3/2, sum_k q_k sin(k pi/2).

        Parameters
        ----------
        q : ndarray, shape (modes, ...)
            Modal amplitudes [m], modes first (e.g. (modes, samples) of solve_ivp).

        Returns
        -------
        ndarray, shape (...)
            The midpoint deflection [m].
        """
        return np.sin(np.arange(1, self.N + 1) * np.pi / 2) @ q


def midpoint_history(
    mech: Mechanism, theta_deg: np.ndarray, modes: int = 8, rtol: float = 1e-10
) -> np.ndarray:
    """Midpoint deflection [m] at the crank angles ``theta_deg`` from rest at theta2 = 0.

    Parameters
    ----------
    mech : Mechanism
        The case.
    theta_deg : ndarray, shape (k,)
        Crank angles of the samples [degree], ascending, from 0 or later.
    modes : int
        Number of sine modes.
    rtol : float
        Relative tolerance of DOP853 [1] (absolute tolerance 1e-14 m).

    Returns
    -------
    ndarray, shape (k,)
        v(L3/2) of the linearised continuous model at the samples [m].
    """
    model = GalerkinModel(mech, modes)
    t = np.radians(theta_deg) / mech.omega2
    sol = solve_ivp(
        model.rhs,
        (0.0, t[-1]),
        np.zeros(2 * modes),
        method="DOP853",
        t_eval=t,
        rtol=rtol,
        atol=1e-14,
    )
    return model.midpoint(sol.y[:modes])
