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

#: Columns of the four-bar's crank-angle table (``elastic_rigid_table``) after the seven
#: of ``rigid_terms``: omega4 [omega2], alpha4 [omega2^2], sin and cos of theta3 - theta4
#: [1], then two of the geometry, the same in every row: L4/L3 and k = I4/(M4 L4^2) [1]
#: (the foreshortening model's chord terms read them, ``chord_terms``).
R_OM4, R_AL4, R_S34, R_C34, R_G4, R_K = 7, 8, 9, 10, 11, 12
N_ELASTIC_RIGID = 13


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
    """Tabulate the crank-angle terms of the four-bar (rocker rigid or elastic).

    The seven of ``rigid_terms`` (the coupler's frame; the rigid rocker's two last terms,
    which the elastic rocker's kernel replaces), then the rocker's frame: omega4, alpha4
    and sin, cos of theta3 - theta4, in units of omega2 = 1 rad/s, and L4/L3 and k
    (columns ``R_*``).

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
        table[k, R_G4] = g4
        table[k, R_K] = geometry[G_INERTIA]


@njit(cache=True, inline="always")
def chord_terms(
    aAx_r, aAy_r, w33_r, al3_r, om3_r, fsec_r, tan_r, om4_r, s_r, c_r, g4, k, delta, ddelta, L3,
    omega2, M4,
):  # fmt: skip
    """The coupler's crank-angle terms on its chord c = L3 - delta, rigid rocker.

    The foreshortening model's loop closure, L2 e^{i theta2} + c e^{i theta3} = L1 +
    L4 e^{i theta4} (``docs/model.md``, Section 11), written as the table's terms on the
    chord L3 plus corrections that vanish with delta and its rate: at rest every term is
    the table's to the bit, as the slider-crank's (``slider_crank.foreshortening``).
    d2c/dt2 = -d2delta/dt2, still unknown, enters alpha3 and the rocker's reaction
    linearly: ``kappa`` and ``k_F`` are their derivatives in it.

    - The triangle A B O4 keeps A O4 (d^2 = L3^2 + L4^2 - 2 L3 L4 cos theta34_r), so
      cos theta34 = (c^2 + L4^2 - d^2)/(2 c L4) = cos theta34_r + q (cos theta34_r -
      (1 + c/L3) L3/(2 L4)), q = delta/c; the sine keeps its sign (no toggle).
    - The coupler turns by phi = theta3 - theta3_r: O4 - A = c e^{i theta3} - L4 e^{i
      theta4} is fixed, so e^{i phi} = z_r / z with z = c - L4 e^{-i theta34} (its
      modulus d); the crank pin's acceleration is turned into the new chord frame.
    - The loop's first derivative projected on e^{-i theta4} and e^{-i theta3}:
      c omega3 sin theta34 = -L2 omega2 sin(theta2 - theta4) + (dc/dt) cos theta34 and
      L4 omega4 sin theta34 = -L2 omega2 sin(theta2 - theta3) + dc/dt.
    - The second: c alpha3 sin theta34 = -L2 omega2^2 cos(theta2 - theta4) + (d2c/dt2)
      cos theta34 - 2 (dc/dt) omega3 sin theta34 - c omega3^2 cos theta34 + L4 omega4^2,
      and L4 alpha4 sin theta34 = -L2 omega2^2 cos(theta2 - theta3) + d2c/dt2 -
      c omega3^2 + L4 omega4^2 cos theta34.
    - The rocker's balance about O4 as in ``rigid_terms``: F43_x = F_n / sin theta34 -
      cot theta34 F43_y, F_n = -I4 alpha4 / L4, so k_F = d(F_n / sin theta34)/d(d2delta)
      = k M4 / sin^2 theta34.

    In the table's units (L3 omega2^2 for aA, ...) -L2 sin(theta2 - theta4) = aA_y cos
    theta34 + aA_x sin theta34 and -L2 cos(theta2 - theta4) = aA_x cos theta34 - aA_y sin
    theta34, aA in the chord frame.

    Parameters
    ----------
    aAx_r, aAy_r, w33_r, al3_r, om3_r, fsec_r, tan_r : float
        The seven terms of the table's row at this crank angle (``rigid_terms``)
        [scaled units].
    om4_r, s_r, c_r, g4, k : float
        Its columns ``R_OM4``, ``R_S34``, ``R_C34``, ``R_G4``, ``R_K``.
    delta, ddelta : float
        The chord's shortening [m] and its rate [m/s].
    L3, omega2, M4 : float
        Coupler length [m], crank speed [rad/s], the rocker's mass [kg].

    Returns
    -------
    tuple of 9 floats
        aA_x, aA_y [m/s^2] in the chord frame, omega3^2 [1/s^2], alpha3 at d2delta/dt2 = 0
        [rad/s^2], omega3 [rad/s], F43_x - F43_y tan_term at d2delta/dt2 = 0 [N], the
        factor of F43_y, -cot theta34 [1], kappa = d alpha3/d d2delta [rad/m], k_F [kg].
    """
    w2 = omega2 * omega2
    chord = L3 - delta
    # Divisions cost more than the rest: the quotients that must be exact at delta = 0
    # are written as 1 + (a term that vanishes there), and every reciprocal comes from two
    # divisions: 1/(c omega2), 1/g4 and 1/L3 from the first, 1/sin theta34, 1/sin
    # theta34_r and 1/d^2 from the second (their products are of order one).
    gL = g4 * L3
    cw = chord * omega2
    r1 = 1.0 / (cw * gL)
    inv_cw = gL * r1
    inv_g4 = (cw * L3) * r1
    q = delta * (omega2 * inv_cw)  # delta/c
    rho = 1.0 + q  # L3/c
    dL = delta * ((cw * g4) * r1)  # delta/L3
    sigma = 1.0 - dL  # c/L3
    d1 = -ddelta * inv_cw  # (dc/dt)/(c omega2)
    # theta34 on the chord c, without cancellation: exactly the table's at delta = 0.
    dc34 = q * (c_r - (1.0 + sigma) * (0.5 * inv_g4))
    c34 = c_r + dc34
    Ys = math.copysign(math.sqrt(1.0 - c34 * c34), s_r)
    Es = Ys + s_r
    # The triangle A B O4 in units of L3: z_r = 1 - g4 e^{-i theta34_r}, |z_r| = d/L3.
    zx = 1.0 - g4 * c_r
    zy = g4 * s_r
    d2 = zx * zx + zy * zy
    r2 = 1.0 / ((Ys * Es) * (s_r * d2))
    ds34 = -dc34 * (c34 + c_r) * ((Ys * s_r) * (d2 * r2))  # Ys - s_r
    s34 = s_r + ds34
    inv_s = (Es * s_r) * (d2 * r2)  # 1/Ys
    r_s = 1.0 - ds34 * inv_s  # s_r/s34
    inv_d2 = (Ys * Es) * (s_r * r2)
    # The coupler's turn phi: e^{i phi} = z_r/z, z = z_r + dz, |z| = |z_r|: sin phi =
    # Im(z_r conj(dz))/d^2 and 1 - cos phi = |dz|^2/(2 d^2), dz = (-(dL + g4 dc34), g4 ds34).
    dzx = dL + g4 * dc34
    dzy = g4 * ds34
    sphi = -(zy * dzx + zx * dzy) * inv_d2
    omc = (0.5 * (dzx * dzx + dzy * dzy)) * inv_d2
    daAx = aAy_r * sphi - aAx_r * omc
    daAy = -(aAx_r * sphi + aAy_r * omc)
    aAx = aAx_r + daAx
    aAy = aAy_r + daAy
    # omega3 sigma sin34 = om3_r sin34_r + e1 + d1 sigma cos34, e1 the change of
    # aA_y cos34 + aA_x sin34 (= om3_r sin34_r on the rigid chord).
    e1 = (daAy * c34 + aAy_r * dc34) + (daAx * s34 + aAx_r * ds34)
    om3 = (om3_r * r_s + e1 * inv_s) * rho + d1 * (c34 * inv_s)
    w33 = om3 * om3
    dom4 = (-om4_r * ds34 + (daAy + d1 * sigma) * inv_g4) * inv_s
    om4 = om4_r + dom4
    w44 = om4 * om4
    # alpha3 sigma sin34 - al3_r sin34_r, every term a change that vanishes at rest.
    dk3 = (daAx * c34 + aAx_r * dc34) - (daAy * s34 + aAy_r * ds34)
    e3 = (
        dk3
        - (sigma * w33 * c34 - w33_r * c_r)
        + g4 * (dom4 * (2.0 * om4_r + dom4))
        - 2.0 * d1 * sigma * om3 * s34
    )
    al3 = al3_r * (rho * r_s) + e3 * (rho * inv_s)
    # alpha4 g4 sin34 - al4_r g4 sin34_r at d2c/dt2 = 0.
    e4 = daAx - (sigma * w33 - w33_r) + g4 * (w44 * c34 - (om4_r * om4_r) * c_r)
    # F_n / sin34 = -k g4 alpha4 / sin34 = fsec_r r_s^2 - k e4 / sin34^2 [M4 L3 omega2^2].
    fsec = fsec_r * (r_s * r_s) - k * e4 * (inv_s * inv_s)
    # -cot theta34 = tan_r + (c_r ds34 - dc34 s_r)/(s34 s_r).
    tan34 = tan_r + (c_r * ds34 - dc34 * s_r) * (inv_s * ((Ys * Es) * (d2 * r2)))
    a = L3 * w2
    return (
        aAx * a,
        aAy * a,
        w33 * w2,
        al3 * w2,
        om3 * omega2,
        fsec * M4 * a,
        tan34,
        tan34 * (omega2 * inv_cw),
        k * M4 * (inv_s * inv_s),
    )


@njit(cache=True, inline="always")
def two_chord_terms(aAx_r, aAy_r, s_r, c_r, g4, delta3, ddelta3, delta4, ddelta4, L3, omega2):
    """The loop on two shortened chords: coupler c3 = L3 - delta3, rocker c4 = L4 - delta4.

    The foreshortening model with both links elastic (``docs/model.md``, Section 15): the
    loop A + c3 e3 = O4 + c4 e4 closed anew on the chords, in the components of the rigid
    coupler's frame at this crank angle (a fixed rotation, so that time derivatives are
    the inertial ones), in units of L3 and omega2. There the crank pin is
    r_A = -aA_r from O2 (aA = -omega2^2 r_A), its velocity aA_r turned by -90 degrees,
    and O4 - A = o = (1 - g4 cos theta34_r, g4 sin theta34_r). B meets the circles of
    radius c3 about A and c4 about O4 on the rigid B's side of the line A -> O4, which the
    linkage keeps (no toggle). With S = sin(theta4 - theta3), C = cos(theta4 - theta3),
    the loop's first derivative dotted with e4 and e3 gives

        c3 omega3 S = r1 . e4,  c4 omega4 S = r1 . e3,  r1 = dc4/dt e4 - dc3/dt e3 - dA/dt,

    and its second, with the unknown d2c/dt2 = -d2delta/dt2 set apart,

        c3 alpha3 S = r2 . e4 + C d2delta3/dt2 - d2delta4/dt2,
        c4 alpha4 S = r2 . e3 + d2delta3/dt2 - C d2delta4/dt2,
        r2 = -d2A/dt2 - 2 dc3/dt omega3 perp(e3) + c3 omega3^2 e3
             + 2 dc4/dt omega4 perp(e4) - c4 omega4^2 e4.

    Parameters
    ----------
    aAx_r, aAy_r : float
        The crank pin's acceleration in the rigid coupler's frame [L3 omega2^2] (the
        table's first two columns, ``rigid_terms``).
    s_r, c_r : float
        sin and cos of the rigid theta3 - theta4 (columns ``R_S34``, ``R_C34``) [1].
    g4 : float
        L4/L3 (column ``R_G4``) [1].
    delta3, ddelta3, delta4, ddelta4 : float
        Each chord's shortening [m] and its rate [m/s].
    L3, omega2 : float
        Coupler length [m], crank speed [rad/s].

    Returns
    -------
    tuple of 14 floats
        aA_x, aA_y [m/s^2] in the coupler's chord frame, omega3^2 [1/s^2], alpha3 at
        d2delta/dt2 = 0 [rad/s^2], omega3 [rad/s]; the same four of the rocker's frame
        (omega4^2, alpha4, omega4; its origin O4 is fixed) as omega4^2, alpha4, omega4;
        d alpha3/d d2delta3, d alpha3/d d2delta4, d alpha4/d d2delta3,
        d alpha4/d d2delta4 [rad/m]; C and S [1], which turn the rocker's frame
        components (x, y) into the coupler's (C x - S y, S x + C y).
    """
    # Divisions cost more than the rest: six reciprocals give every quotient.
    inv_L3 = 1.0 / L3
    s3 = 1.0 - delta3 * inv_L3  # chords and their rates in units of L3, L3 omega2
    s4 = g4 - delta4 * inv_L3
    inv_lw = 1.0 / (L3 * omega2)
    sd3 = -ddelta3 * inv_lw
    sd4 = -ddelta4 * inv_lw
    ox = 1.0 - g4 * c_r
    oy = g4 * s_r
    d = math.sqrt(ox * ox + oy * oy)
    inv_d = 1.0 / d
    ux, uy = ox * inv_d, oy * inv_d
    a = (s3 * s3 - s4 * s4 + d * d) * (0.5 * inv_d)
    h = math.copysign(math.sqrt(s3 * s3 - a * a), -s_r)
    bx = a * ux - h * uy
    by = a * uy + h * ux
    inv_s3, inv_s4 = 1.0 / s3, 1.0 / s4
    e3x, e3y = bx * inv_s3, by * inv_s3
    e4x, e4y = (bx - ox) * inv_s4, (by - oy) * inv_s4
    S = e3x * e4y - e3y * e4x
    C = e3x * e4x + e3y * e4y
    # r1 = dc4/dt e4 - dc3/dt e3 - dA/dt, dA/dt = (aAy_r, -aAx_r).
    r1x = sd4 * e4x - sd3 * e3x - aAy_r
    r1y = sd4 * e4y - sd3 * e3y + aAx_r
    inv_S = 1.0 / S
    f3, f4 = inv_s3 * inv_S, inv_s4 * inv_S  # 1/(s3 S), 1/(s4 S)
    om3 = (r1x * e4x + r1y * e4y) * f3
    om4 = (r1x * e3x + r1y * e3y) * f4
    # r2, perp(e) = (-e_y, e_x).
    k3 = 2.0 * sd3 * om3
    k4 = 2.0 * sd4 * om4
    w3 = s3 * om3 * om3
    w4 = s4 * om4 * om4
    r2x = -aAx_r + k3 * e3y + w3 * e3x - k4 * e4y - w4 * e4x
    r2y = -aAy_r - k3 * e3x + w3 * e3y + k4 * e4x - w4 * e4y
    al3 = (r2x * e4x + r2y * e4y) * f3
    al4 = (r2x * e3x + r2y * e3y) * f4
    # The crank pin's acceleration in the chord frame: aA_r turned by -(theta3 - theta3_r).
    aAx = aAx_r * e3x + aAy_r * e3y
    aAy = aAy_r * e3x - aAx_r * e3y
    w2 = omega2 * omega2
    acc_a = L3 * w2
    inv_c3 = f3 * inv_L3
    inv_c4 = f4 * inv_L3
    return (
        aAx * acc_a,
        aAy * acc_a,
        om3 * om3 * w2,
        al3 * w2,
        om3 * omega2,
        om4 * om4 * w2,
        al4 * w2,
        om4 * omega2,
        C * inv_c3,
        -inv_c3,
        inv_c4,
        -C * inv_c4,
        C,
        S,
    )
