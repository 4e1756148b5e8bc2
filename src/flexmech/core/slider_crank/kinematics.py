"""Rigid slider-crank: kinematics and kinetics of Çömen (2011), Section 2.1, with an offset.

Numba kernels on floats. Frames, signs and names: ``docs/conventions.md``. The crank
turns at constant omega2 (alpha2 = 0), theta2 = omega2 t. The slider's line is parallel
to X at Y = e (the offset; e = 0 is the thesis's in-line linkage), so the loop closes as
L2 sin theta2 + L3 sin theta3 = e; e enters theta3 only, its rates are those of the
thesis's equations (e is constant). Every function returns its results in SI units:
angles [rad], rates [rad/s], [rad/s^2], lengths [m], forces [N].
"""

from __future__ import annotations

import math

from numba import njit


@njit(cache=True)
def coupler_angle(theta2, lam, omega2, eps=0.0):
    """theta3, omega3, alpha3 of the coupler for crank angle theta2 [rad].

    theta3 = asin(eps - lam sin theta2)                              (2.14, 2.48 with e)
    omega3 = -lam omega2 cos theta2 / cos theta3                     (2.19)
    alpha3 = (lam omega2^2 sin theta2 + omega3^2 sin theta3)/cos theta3  (2.25, alpha2 = 0)
    with lam = L2/L3 and eps = e/L3.

    Parameters
    ----------
    theta2 : float
        Crank angle from the X axis [rad].
    lam : float
        Length ratio L2/L3 [1], in (0, 1).
    omega2 : float
        Constant crank speed [rad/s].
    eps : float
        Offset ratio e/L3 [1], with lam + abs(eps) < 1 (so that cos theta3 > 0 at every
        crank angle); 0, the default, is the in-line linkage of the thesis.

    Returns
    -------
    theta3 : float
        Coupler angle from the X axis [rad], in (-pi/2, pi/2).
    omega3 : float
        Coupler angular velocity [rad/s].
    alpha3 : float
        Coupler angular acceleration [rad/s^2].
    """
    s2 = math.sin(theta2)
    c2 = math.cos(theta2)
    # -(lam s2 - eps), not eps - lam s2: at eps = 0 the same bits as the thesis's -lam s2,
    # the sign of a zero included.
    theta3 = math.asin(-(lam * s2 - eps))
    c3 = math.cos(theta3)
    s3 = math.sin(theta3)
    omega3 = -lam * omega2 * c2 / c3
    alpha3 = (lam * omega2 * omega2 * s2 + omega3 * omega3 * s3) / c3
    return theta3, omega3, alpha3


@njit(cache=True)
def slider_motion(theta2, L2, L3, omega2, e=0.0):
    """Slider position s4 [m], velocity [m/s], acceleration [m/s^2] along X.

    s4 = L2 cos theta2 + L3 cos theta3                                (2.12)
    ds4 = -L2 omega2 sin(theta2 - theta3)/cos theta3                  (2.20, corrected sign)
    dds4 = -L2 omega2^2 cos theta2 - L3 alpha3 sin theta3 - L3 omega3^2 cos theta3   (2.26)

    Parameters
    ----------
    theta2 : float
        Crank angle [rad].
    L2, L3 : float
        Crank and coupler lengths [m], L2 + abs(e) < L3.
    omega2 : float
        Constant crank speed [rad/s].
    e : float
        Offset of the slider's line from O along Y [m] (default 0, in-line).

    Returns
    -------
    s4 : float
        Slider position, the distance O-B along X [m].
    ds4 : float
        Slider velocity [m/s].
    dds4 : float
        Slider acceleration [m/s^2].
    """
    theta3, omega3, alpha3 = coupler_angle(theta2, L2 / L3, omega2, e / L3)
    s4 = L2 * math.cos(theta2) + L3 * math.cos(theta3)
    ds4 = -L2 * omega2 * math.sin(theta2 - theta3) / math.cos(theta3)
    dds4 = (
        -L2 * omega2 * omega2 * math.cos(theta2)
        - L3 * alpha3 * math.sin(theta3)
        - L3 * omega3 * omega3 * math.cos(theta3)
    )
    return s4, ds4, dds4


@njit(cache=True)
def crank_point_acceleration(theta2, omega2, g2):
    """Global (X, Y) acceleration of the crank point at distance g2 from O [m/s^2].

    Eqs. 2.28, 2.29 with alpha2 = 0.

    Parameters
    ----------
    theta2 : float
        Crank angle [rad].
    omega2 : float
        Constant crank speed [rad/s].
    g2 : float
        Distance of the point from the crank pivot O along the crank [m] (L2/2: its
        mass centre; L2: the crank pin A).

    Returns
    -------
    aX, aY : float
        Acceleration along the global X and Y axes [m/s^2].
    """
    w2 = omega2 * omega2
    return -g2 * w2 * math.cos(theta2), -g2 * w2 * math.sin(theta2)


@njit(cache=True)
def coupler_centre_acceleration(theta2, L2, L3, omega2, g3, e=0.0):
    """Global (X, Y) acceleration of the coupler point at distance g3 from A (2.30, 2.31).

    Parameters
    ----------
    theta2 : float
        Crank angle [rad].
    L2, L3 : float
        Crank and coupler lengths [m], L2 < L3.
    omega2 : float
        Constant crank speed [rad/s].
    g3 : float
        Distance of the point from the crank pin A along the rigid coupler [m] (L3/2:
        its mass centre).
    e : float
        Offset of the slider's line [m] (default 0).

    Returns
    -------
    aX, aY : float
        Acceleration along the global X and Y axes [m/s^2].
    """
    theta3, omega3, alpha3 = coupler_angle(theta2, L2 / L3, omega2, e / L3)
    c2 = math.cos(theta2)
    s2 = math.sin(theta2)
    c3 = math.cos(theta3)
    s3 = math.sin(theta3)
    w2 = omega2 * omega2
    ax = -L2 * w2 * c2 - g3 * omega3 * omega3 * c3 - g3 * alpha3 * s3
    ay = -L2 * w2 * s2 - g3 * omega3 * omega3 * s3 + g3 * alpha3 * c3
    return ax, ay


@njit(cache=True)
def rigid_joint_forces(theta2, L2, L3, omega2, M3, M4, IG, e=0.0):
    """Joint forces on a rigid coupler by Newton-Euler (Section 2.1.3), coupler frame.

    The coupler (mass M3, centroidal inertia IG [kg m^2], centre at L3/2) carries the
    crank-pin force F23 at A and the slider force F43 at B; the slider's X balance gives
    F43_X = -M4 * dds4 (``docs/conventions.md``, corrected 2.59). Returns (F23_x, F23_y,
    F43_x, F43_y) in the coupler frame (x along A->B, y = x rotated +90 degrees) [N].
    There is no gravity, as everywhere in the model (``docs/conventions.md``).

    Parameters
    ----------
    theta2 : float
        Crank angle [rad].
    L2, L3 : float
        Crank and coupler lengths [m], L2 < L3.
    omega2 : float
        Constant crank speed [rad/s].
    M3, M4 : float
        Coupler and slider masses [kg].
    IG : float
        Centroidal moment of inertia of the coupler about z [kg m^2] (M3 L3^2/12 for a
        slender bar).
    e : float
        Offset of the slider's line [m] (default 0).

    Returns
    -------
    F23_x, F23_y : float
        Force on the coupler by the crank at A, along and across the coupler [N].
    F43_x, F43_y : float
        Force on the coupler by the slider at B, along and across the coupler [N].
    """
    theta3, omega3, alpha3 = coupler_angle(theta2, L2 / L3, omega2, e / L3)
    c3 = math.cos(theta3)
    s3 = math.sin(theta3)
    agx, agy = coupler_centre_acceleration(theta2, L2, L3, omega2, 0.5 * L3, e)
    _, _, dds4 = slider_motion(theta2, L2, L3, omega2, e)
    f43X = -M4 * dds4
    f23X = M3 * agx - f43X
    # Moment about the centre G: (rA-rG) x F23 + (rB-rG) x F43 = IG alpha3, with
    # rA - rG = -(L3/2)(c3, s3), rB - rG = +(L3/2)(c3, s3) and F23_Y = M3 agy - F43_Y.
    half = 0.5 * L3
    dax = -half * c3
    day = -half * s3
    dbx = half * c3
    dby = half * s3
    f43Y = (IG * alpha3 - dax * M3 * agy + day * f23X + dby * f43X) / (dbx - dax)
    f23Y = M3 * agy - f43Y
    # Global -> coupler frame (2.56).
    return (
        f23X * c3 + f23Y * s3,
        -f23X * s3 + f23Y * c3,
        f43X * c3 + f43Y * s3,
        -f43X * s3 + f43Y * c3,
    )
