"""Rigid four-bar: loop closure, rates and accelerations, and the crank-angle terms of the
elastic coupler's equation of motion with a rigid rocker.

Numba kernels on floats. Frames, signs and names: ``docs/conventions.md``, Section 2 (the
four-bar): O2 at the origin, X from O2 to O4 (ground L1), crank O2A (L2) at theta2,
coupler AB (L3) at theta3, rocker O4B (L4) at theta4, all from X, counter-clockwise
positive; the crank turns at constant omega2. The loop

    L2 e^{i theta2} + L3 e^{i theta3} = L1 + L4 e^{i theta4}

is closed on one of its two assembly branches: ``branch`` = +1, "open", puts B to the left
of the line from A to O4 (the quadrilateral O2 A B O4 convex when the crank is up),
-1, "crossed", to its right. The derivation is in ``docs/model.md``, Section 11.
"""

from __future__ import annotations

import math

from numba import njit

#: Columns of the four-bar's geometry row (``rigid_table``): L2/L3, L1/L3, L4/L3, the
#: branch (+1 open, -1 crossed) and the rocker's inertia about O4 over M4 L4^2 [1].
G_LAMBDA, G_GROUND, G_ROCKER, G_BRANCH, G_INERTIA = range(5)
N_GEOMETRY = 5

#: Columns of the elastic rocker's crank-angle table (``elastic_rigid_table``) after the
#: seven of ``rigid_terms``: omega4 [omega2], alpha4 [omega2^2], sin and cos of
#: theta3 - theta4 [1].
R_OM4, R_AL4, R_S34, R_C34 = 7, 8, 9, 10
N_ELASTIC_RIGID = 11


@njit(cache=True)
def angles(theta2, L1, L2, L3, L4, branch):
    """theta3 and theta4 [rad] of the assembled four-bar at crank angle theta2 [rad].

    With D = O4 - A at angle phi and length d, the triangle A B O4 has the angle
    gamma = acos((L3^2 + d^2 - L4^2)/(2 L3 d)) at A, so theta3 = phi + branch gamma and
    B = A + L3 e^{i theta3}, theta4 the angle of B - O4.

    Parameters
    ----------
    theta2 : float
        Crank angle [rad].
    L1, L2, L3, L4 : float
        Ground, crank, coupler and rocker lengths [m].
    branch : float
        +1 (open) or -1 (crossed).

    Returns
    -------
    theta3, theta4 : float
        Coupler and rocker angles from X [rad] (NaN where the loop cannot close).
    """
    ax = L2 * math.cos(theta2)
    ay = L2 * math.sin(theta2)
    dx = L1 - ax
    dy = -ay
    d = math.hypot(dx, dy)
    cos_gamma = (L3 * L3 + d * d - L4 * L4) / (2.0 * L3 * d)
    if not -1.0 <= cos_gamma <= 1.0:
        return math.nan, math.nan
    theta3 = math.atan2(dy, dx) + branch * math.acos(cos_gamma)
    bx = ax + L3 * math.cos(theta3) - L1
    by = ay + L3 * math.sin(theta3)
    return theta3, math.atan2(by, bx)


@njit(cache=True)
def rates(theta2, theta3, theta4, L2, L3, L4, omega2):
    """omega3, omega4 [rad/s] and alpha3, alpha4 [rad/s^2] at constant omega2.

    From the loop's first and second time derivatives, each projected on the direction
    that removes one unknown:

        omega3 = -L2 omega2 sin(theta4 - theta2) / (L3 sin(theta4 - theta3))
        omega4 = L2 omega2 sin(theta3 - theta2) / (L4 sin(theta3 - theta4))
        alpha3 = Re(K e^{-i theta4}) / (L3 sin(theta3 - theta4))
        alpha4 = -Re(K e^{-i theta3}) / (L4 sin(theta4 - theta3))

    with K = -L2 omega2^2 e^{i theta2} - L3 omega3^2 e^{i theta3} + L4 omega4^2 e^{i theta4}.

    Parameters
    ----------
    theta2, theta3, theta4 : float
        The linkage's angles [rad] (``angles``).
    L2, L3, L4 : float
        Crank, coupler and rocker lengths [m].
    omega2 : float
        Crank speed [rad/s].

    Returns
    -------
    omega3, omega4, alpha3, alpha4 : float
        Coupler and rocker angular velocities [rad/s] and accelerations [rad/s^2].
    """
    s43 = math.sin(theta4 - theta3)
    omega3 = -L2 * omega2 * math.sin(theta4 - theta2) / (L3 * s43)
    omega4 = -L2 * omega2 * math.sin(theta3 - theta2) / (L4 * s43)
    w2, w3, w4 = omega2 * omega2, omega3 * omega3, omega4 * omega4
    kx = -L2 * w2 * math.cos(theta2) - L3 * w3 * math.cos(theta3) + L4 * w4 * math.cos(theta4)
    ky = -L2 * w2 * math.sin(theta2) - L3 * w3 * math.sin(theta3) + L4 * w4 * math.sin(theta4)
    alpha3 = -(kx * math.cos(theta4) + ky * math.sin(theta4)) / (L3 * s43)
    alpha4 = -(kx * math.cos(theta3) + ky * math.sin(theta3)) / (L4 * s43)
    return omega3, omega4, alpha3, alpha4


@njit(cache=True)
def rigid_terms(theta2, geometry):
    """The crank-angle terms of the elastic coupler's equation of motion, four-bar.

    The seven terms of ``flexmech.core.slider_crank.coupler.rigid_terms``, in the same
    scaled units (omega2 = 1 rad/s, L3 = 1 m, M4 = 1 kg, M4 the rigid rocker's mass), so
    that ``coupler.coupler_response`` runs the four-bar unchanged: the crank pin's
    acceleration in the coupler frame, omega3^2, alpha3, omega3, and the rocker's reaction
    on the coupler at B. The rocker's moment balance about O4, I4 alpha4 = L4 (F34 . n4)
    with n4 = e^{i (theta4 + 90 deg)}, fixes the component of the force F43 = -F34 on the
    coupler along n4: F43 . n4 = -I4 alpha4 / L4, I4 = k M4 L4^2. In the coupler frame
    (i at theta3, j = i turned +90 deg) i . n4 = sin(theta3 - theta4) and j . n4 =
    cos(theta3 - theta4), so F43_x = F_n / sin(theta3 - theta4) + F43_y (-cot(theta3 -
    theta4)): the two last terms, in the places of the slider-crank's F43_X sec theta3
    and tan theta3 (the slider's line has n = X: sin -> cos theta3, -cot -> tan theta3).

    Parameters
    ----------
    theta2 : float
        Crank angle [rad].
    geometry : ndarray, shape (N_GEOMETRY,)
        L2/L3, L1/L3, L4/L3, branch, k = I4/(M4 L4^2) (columns ``G_*``) [1].

    Returns
    -------
    tuple of 7 floats
        aA_x, aA_y [L3 omega2^2], omega3^2 [omega2^2], alpha3 [omega2^2], omega3
        [omega2], F_n / sin(theta3 - theta4) [M4 L3 omega2^2], -cot(theta3 - theta4) [1].
    """
    lam = geometry[G_LAMBDA]
    g4 = geometry[G_ROCKER]
    th3, th4 = angles(theta2, geometry[G_GROUND], lam, 1.0, g4, geometry[G_BRANCH])
    om3, om4, al3, al4 = rates(theta2, th3, th4, lam, 1.0, g4, 1.0)
    d23 = theta2 - th3
    d34 = th3 - th4
    s34 = math.sin(d34)
    f_n = -geometry[G_INERTIA] * g4 * al4  # -I4 alpha4 / L4 over M4 L3 omega2^2
    return (
        -lam * math.cos(d23),
        -lam * math.sin(d23),
        om3 * om3,
        al3,
        om3,
        f_n / s34,
        -math.cos(d34) / s34,
    )


@njit(cache=True)
def rigid_table(theta0, dtheta, geometry, table):
    """Tabulate ``rigid_terms`` on a uniform grid of crank angles.

    Parameters
    ----------
    theta0, dtheta : float
        First crank angle and spacing of the grid [rad].
    geometry : ndarray, shape (N_GEOMETRY,)
        The four-bar's geometry row (``G_*``) [1].
    table : ndarray, shape (rows, >= 7)
        Output: table[k, :7] = rigid_terms(theta0 + k dtheta, geometry).
    """
    for k in range(table.shape[0]):
        terms = rigid_terms(theta0 + k * dtheta, geometry)
        for c in range(7):
            table[k, c] = terms[c]


@njit(cache=True)
def elastic_rigid_table(theta0, dtheta, geometry, table):
    """Tabulate the crank-angle terms of the four-bar with an elastic rocker.

    The seven of ``rigid_terms`` (the coupler's frame; the rigid rocker's two last terms,
    which the elastic rocker's kernel replaces), then the rocker's frame: omega4, alpha4
    and sin, cos of theta3 - theta4 (columns ``R_*``), in units of omega2 = 1 rad/s.

    Parameters
    ----------
    theta0, dtheta : float
        First crank angle and spacing of the grid [rad].
    geometry : ndarray, shape (N_GEOMETRY,)
        The four-bar's geometry row (``G_*``) [1].
    table : ndarray, shape (rows, N_ELASTIC_RIGID)
        Output.
    """
    rigid_table(theta0, dtheta, geometry, table)  # its first seven columns
    lam = geometry[G_LAMBDA]
    g4 = geometry[G_ROCKER]
    for k in range(table.shape[0]):
        theta2 = theta0 + k * dtheta
        th3, th4 = angles(theta2, geometry[G_GROUND], lam, 1.0, g4, geometry[G_BRANCH])
        _, om4, _, al4 = rates(theta2, th3, th4, lam, 1.0, g4, 1.0)
        table[k, R_OM4] = om4
        table[k, R_AL4] = al4
        table[k, R_S34] = math.sin(th3 - th4)
        table[k, R_C34] = math.cos(th3 - th4)
