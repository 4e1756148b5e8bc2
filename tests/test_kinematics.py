"""Rigid slider-crank (Section 2.1), in-line and offset, against finite differences and the
loop equations, written out here from the geometry alone (B on the line Y = e)."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from flexmech.core.slider_crank.kinematics import (
    coupler_angle,
    coupler_centre_acceleration,
    crank_point_acceleration,
    rigid_joint_forces,
    slider_motion,
)

angles = st.floats(0.0, 2 * math.pi)
ratios = st.floats(0.05, 0.9)
#: Where the offset ratio e/L3 lies in its allowed range -(1 - lam) .. 1 - lam, kept 5 % of
#: L3 away from the toggle (cos theta3 >= 0.3): 0 is the in-line linkage.
reaches = st.one_of(st.just(0.0), st.floats(-0.95, 0.95))


def _offset(lam, reach):
    return reach * max(0.0, 0.95 - lam)


def _positions(t, L2, L3, w, e=0.0):
    th2 = w * t
    th3 = math.asin((e - L2 * math.sin(th2)) / L3)  # A + L3 (cos, sin) th3 on Y = e
    return th3, L2 * math.cos(th2) + L3 * math.cos(th3)


@settings(max_examples=80, deadline=None)
@given(theta2=angles, lam=ratios, reach=reaches)
def test_rates_match_central_differences_of_positions(theta2, lam, reach):
    L3, w = 0.3048, 50.0
    L2, e = lam * L3, _offset(lam, reach) * L3
    t, h = theta2 / w, 1e-5 / w
    th3, om3, al3 = coupler_angle(theta2, lam, w, e / L3)
    s4, ds4, dds4 = slider_motion(theta2, L2, L3, w, e)
    (a, sa), (b, sb), (c, sc) = (_positions(t + k * h, L2, L3, w, e) for k in (-1, 0, 1))
    assert th3 == pytest.approx(b, abs=1e-14) and s4 == pytest.approx(sb, abs=1e-14)
    # Central differences: O(h^2) truncation; second differences carry rounding ~ eps/h^2.
    assert om3 == pytest.approx((c - a) / (2 * h), rel=1e-6, abs=1e-6 * w)
    assert ds4 == pytest.approx((sc - sa) / (2 * h), rel=1e-6, abs=1e-6 * L2 * w)
    assert al3 == pytest.approx((c - 2 * b + a) / h**2, rel=1e-3, abs=1e-3 * w * w)
    assert dds4 == pytest.approx((sc - 2 * sb + sa) / h**2, rel=1e-3, abs=1e-3 * L2 * w * w)


@settings(max_examples=80, deadline=None)
@given(theta2=angles, lam=ratios, reach=reaches)
def test_loop_closure_and_its_derivatives(theta2, lam, reach):
    L3, w = 0.3048, 40.0
    L2, e = lam * L3, _offset(lam, reach) * L3
    th3, om3, al3 = coupler_angle(theta2, lam, w, e / L3)
    s4, ds4, dds4 = slider_motion(theta2, L2, L3, w, e)
    c2, s2, c3, s3 = math.cos(theta2), math.sin(theta2), math.cos(th3), math.sin(th3)
    tol = 1e-12 * L3 * w * w
    assert c3 > 0.3  # the assembly branch with B ahead of A along X
    assert L2 * c2 + L3 * c3 - s4 == pytest.approx(0, abs=tol)  # 2.12
    assert L2 * s2 + L3 * s3 == pytest.approx(e, abs=tol)  # 2.13, the slider's line Y = e
    assert -L2 * w * s2 - L3 * om3 * s3 - ds4 == pytest.approx(0, abs=tol)  # 2.15
    assert L2 * w * c2 + L3 * om3 * c3 == pytest.approx(0, abs=tol)  # 2.16 as corrected
    assert -L2 * w * w * c2 - L3 * al3 * s3 - L3 * om3**2 * c3 - dds4 == pytest.approx(
        0, abs=tol
    )  # 2.21
    assert -L2 * w * w * s2 + L3 * al3 * c3 - L3 * om3**2 * s3 == pytest.approx(0, abs=tol)  # 2.22


def test_slider_moves_toward_the_pivot_at_90_degrees():
    # CONVENTIONS (2.20): at theta2 = 90 deg, ds4 = -L2 omega2 (theta3 = -asin(lam) makes it exact).
    _, ds4, _ = slider_motion(math.pi / 2, 0.1524, 0.3048, 50.0)
    assert ds4 == pytest.approx(-0.1524 * 50.0)


@pytest.mark.parametrize("e", [0.0, 0.09, -0.12])
def test_centre_acceleration_matches_second_difference_of_position(e):
    L2, L3, w, g3, theta2 = 0.1524, 0.3048, 50.0, 0.1524, 0.7
    h = 1e-4 / w

    def pos(t):
        th2 = w * t
        th3 = math.asin((e - L2 * math.sin(th2)) / L3)
        return np.array(
            [L2 * math.cos(th2) + g3 * math.cos(th3), L2 * math.sin(th2) + g3 * math.sin(th3)]
        )

    t = theta2 / w
    fd = (pos(t + h) - 2 * pos(t) + pos(t - h)) / h**2
    got = coupler_centre_acceleration(theta2, L2, L3, w, g3, e)
    assert np.allclose(got, fd, rtol=1e-5, atol=1e-4)


@pytest.mark.parametrize("e", [0.0, 0.09, -0.12])
def test_rigid_joint_forces_balance_the_coupler_and_the_slider(e):
    # Newton's second law for coupler and slider, checked in global coordinates.
    L2, L3, w, M3, M4, IG, theta2 = 0.1524, 0.3048, 50.0, 0.0442, 0.011, 3.4e-4, 2.2
    f23x, f23y, f43x, f43y = rigid_joint_forces(theta2, L2, L3, w, M3, M4, IG, e)
    th3, _, al3 = coupler_angle(theta2, L2 / L3, w, e / L3)
    R = np.array([[math.cos(th3), -math.sin(th3)], [math.sin(th3), math.cos(th3)]])
    F23, F43 = R @ [f23x, f23y], R @ [f43x, f43y]
    aG = np.array(coupler_centre_acceleration(theta2, L2, L3, w, L3 / 2, e))
    assert np.allclose(F23 + F43, M3 * aG, atol=1e-12)
    assert -F43[0] == pytest.approx(M4 * slider_motion(theta2, L2, L3, w, e)[2])
    d = 0.5 * L3 * np.array([math.cos(th3), math.sin(th3)])
    moment = (-d[0] * F23[1] + d[1] * F23[0]) + (d[0] * F43[1] - d[1] * F43[0])
    assert moment == pytest.approx(IG * al3)


def test_tension_at_theta2_zero_by_hand():
    # theta2 = 0: aA = -L2 w^2 = -381 m/s^2, dds4 = -L2 w^2 - L3 (lam w)^2 = -571.5 m/s^2,
    # so F43_X = M4 * 571.5 and the crank pulls with F23_x = M3 (aA + dds4)/2 - F43_X.
    L2, L3, w, M3, M4 = 0.1524, 0.3048, 50.0, 0.0441769, 0.25 * 0.0441769
    f23x, f23y, f43x, f43y = rigid_joint_forces(0.0, L2, L3, w, M3, M4, M3 * L3**2 / 12)
    assert f43x == pytest.approx(M4 * 571.5, rel=1e-12)
    assert f23x == pytest.approx(M3 * (-381.0 - 571.5) / 2 - M4 * 571.5, rel=1e-12)
    assert f23y == pytest.approx(0.0, abs=1e-12) and f43y == pytest.approx(0.0, abs=1e-12)


def test_crank_point_acceleration_is_centripetal():
    # 2.28, 2.29 with alpha2 = 0: a = -g2 omega2^2 (cos theta2, sin theta2), |a| = g2 omega2^2.
    ax, ay = crank_point_acceleration(0.3, 50.0, 0.0762)
    assert math.hypot(ax, ay) == pytest.approx(0.0762 * 2500.0)
    assert math.atan2(-ay, -ax) == pytest.approx(0.3)


@settings(max_examples=60, deadline=None)
@given(theta2=angles, lam=ratios)
def test_no_offset_is_the_thesis_linkage_bit_for_bit(theta2, lam):
    # 2.14, 2.19 and 2.25 as printed (in-line), evaluated in this order: the offset's
    # e/L3 = 0 leaves every bit of the crank-angle terms, zeros' signs included.
    th3 = math.asin(-lam * math.sin(theta2))
    om3 = -lam * math.cos(theta2) / math.cos(th3)
    al3 = (lam * math.sin(theta2) + om3 * om3 * math.sin(th3)) / math.cos(th3)
    got = coupler_angle(theta2, lam, 1.0, 0.0)
    assert got == (th3, om3, al3)
    assert [math.copysign(1.0, q) for q in got] == [math.copysign(1.0, q) for q in (th3, om3, al3)]
