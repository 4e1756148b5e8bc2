"""The crank's driving torque, ``crank_torque``, against the power balance of the rigid
linkage.

With the coupler stiff (E x 1e6) the linkage is rigid, and the motor's power T2 omega2
is the rate of change of the kinetic energy: the coupler's (the lumped bar: mass M3 at
its middle G, inertia IG = M3 L3^2 (1 - 1/n^2)/12 about G), and the slider's M4 aB . vB
or the rigid rocker's I4 alpha4 omega4. The velocities and accelerations here are finite
differences of the positions (the loop closed in plain math, below), not the kernels'
rates, and the torque the kernels report comes from the joint force at A: the two
routes share nothing but the mechanism.
"""

import math

import numpy as np
import pytest

import flexmech
from flexmech.model.four_bar import BRANCHES, FourBar
from flexmech.model.mechanism import Mechanism

#: Step of the finite differences in theta2 [rad]: the 4th-order central differences then
#: err by ~1e-13 of the derivatives, rounding by ~1e-16/h^2 ~ 1e-8 of the second one.
H = 1e-4


def slider_crank_points(mech, theta2):
    """A, G (the coupler's middle) and B of the rigid slider-crank [m], and theta3."""
    L2, L3, e = mech.L2, mech.L3, mech.e
    A = L2 * np.array([math.cos(theta2), math.sin(theta2)])
    theta3 = math.asin((e - L2 * math.sin(theta2)) / L3)  # B on the slider's line Y = e
    e3 = np.array([math.cos(theta3), math.sin(theta3)])
    return A + 0.5 * L3 * e3, A + L3 * e3, theta3


def four_bar_points(mech, theta2):
    """G and B of the rigid four-bar [m], theta3 and theta4: B where the circles about A
    (radius L3) and O4 (radius L4) meet, on the branch's side of A -> O4."""
    L1, L2, L3, L4 = mech.lengths
    A = L2 * np.array([math.cos(theta2), math.sin(theta2)])
    D = np.array([L1, 0.0]) - A
    d = float(np.hypot(*D))
    a = (L3**2 - L4**2 + d**2) / (2 * d)
    h = math.sqrt(L3**2 - a**2)
    B = A + a * D / d + BRANCHES[mech.branch] * h * np.array([-D[1], D[0]]) / d
    theta3 = math.atan2(*(B - A)[::-1])
    theta4 = math.atan2(*(B - np.array([L1, 0.0]))[::-1])
    return 0.5 * (A + B), B, theta3, theta4


def derivatives(f, theta2, omega2):
    """f and its first two time derivatives at constant omega2, by 4th-order central
    differences in theta2 (f returns an array; angles are unwrapped by the caller's f)."""
    y = {k: np.atleast_1d(np.asarray(f(theta2 + k * H), float)) for k in (-2, -1, 0, 1, 2)}
    d1 = (y[-2] - 8 * y[-1] + 8 * y[1] - y[2]) / (12 * H)
    d2 = (-y[-2] + 16 * y[-1] - 30 * y[0] + 16 * y[1] - y[2]) / (12 * H * H)
    return y[0], omega2 * d1, omega2**2 * d2


def rigid_torque(mech, theta2):
    """T2 = P / omega2, P the rate of change of the rigid linkage's kinetic energy [N m]."""
    w, n = mech.omega2, mech.n_masses
    IG = mech.M3 * mech.L3**2 * (1 - 1 / n**2) / 12

    def state(t):
        if isinstance(mech, FourBar):
            G, B, th3, th4 = four_bar_points(mech, t)
            # The angles near theta2's own, unwrapped about the central point.
            return [*G, *B, th3, th4]
        G, B, th3 = slider_crank_points(mech, t)
        return [*G, *B, th3, 0.0]

    def unwrapped(t):
        s = np.array(state(t))
        ref = np.array(state(theta2))
        s[4:] = ref[4:] + (s[4:] - ref[4:] + math.pi) % (2 * math.pi) - math.pi
        return s

    x, v, a = derivatives(unwrapped, theta2, w)
    power = mech.M3 * a[0:2] @ v[0:2] + IG * a[4] * v[4]
    if isinstance(mech, FourBar):
        power += mech.I4 * a[5] * v[5]
    else:
        power += mech.M4 * a[2:4] @ v[2:4]
    return power / w


@pytest.mark.parametrize(
    "linkage, fields",
    [
        ("slider-crank", {}),
        ("slider-crank", {"offset_ratio": 0.2, "length_ratio": 0.4}),
        ("four-bar", {}),
        ("four-bar", {"branch": "crossed", "rocker_ratio": 1.1}),
    ],
)
def test_the_stiff_linkages_torque_is_its_power_over_omega2(linkage, fields):
    # As the stiff Newton-Euler tests (tests/test_four_bar.py): generalized-alpha damps the
    # stiff start-up transient within a few samples; from there the deviation is of order
    # v/L3 ~ 1e-8 (measured below 1e-7 of the torque's scale on all four).
    with pytest.warns(flexmech.FlexmechWarning, match="does not resolve the first mode"):
        stiff = flexmech.simulate(
            linkage=linkage,
            E=6.9e16,
            cycles=1,
            integrator="generalized-alpha",
            rho_inf=0.5,
            **fields,
        )
    mech = (FourBar if linkage == "four-bar" else Mechanism)(**fields)
    theta = np.radians(stiff["crank_angle"].values)
    expected = np.array([rigid_torque(mech, t) for t in theta])
    got = stiff["crank_torque"].values
    scale = np.abs(expected).max()
    assert np.abs(got - expected)[5:].max() / scale < 1e-6
    assert stiff["crank_torque"].attrs["units"] == "N m"


def test_the_elastic_coupler_changes_the_torque():
    # The same case with the thesis's coupler: its vibration shows in the torque (by more
    # than 1 % of the rigid torque's scale), so the test above is not passed trivially.
    mech = Mechanism()
    ds = flexmech.simulate(cycles=1)
    theta = np.radians(ds["crank_angle"].values)
    expected = np.array([rigid_torque(mech, t) for t in theta])
    assert np.abs(ds["crank_torque"].values - expected).max() / np.abs(expected).max() > 1e-2
