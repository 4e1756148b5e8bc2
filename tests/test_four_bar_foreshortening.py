"""The foreshortening model on the four-bar with a rigid rocker (``four_bar.chord_terms``,
called by ``core/slider_crank/foreshortening.py``): its loop terms against the loop closed
anew on the shorter chord, the kernel against its dense reference, and the refusals at
each entry point; a block, both integrators, a sweep and shooting run it in
``tests/test_foreshortening.py``."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import flexmech
from flexmech import ParameterError, Settings
from flexmech.core.four_bar import kinematics as fb
from flexmech.model import FourBar
from flexmech.model.lumped import highest_frequency
from flexmech.solve import drivers, shooting
from flexmech.solve.linkages import FOUR_BAR
from flexmech.verification import foreshortening as fs

from .test_foreshortening import kernel, rate_term, vibrating_state
from .test_four_bar import branches, lengths


def four_bar(n, lengths, branch, **fields):
    L1, L2, L4 = lengths
    return FourBar(
        n_masses=n, length_ratio=L2, ground_ratio=L1, rocker_ratio=L4, branch=branch, **fields
    )


def closed_anew(mech, theta2, delta, ddelta, dddelta):
    """The loop L2 e2 + c e3 = L1 + L4 e4 on the chord c = L3 - delta, solved from scratch
    by the dense reference (B on the circles about A and O4, 2x2 solves of the loop's
    derivatives, c' = -ddelta, c'' = -dddelta); returns aA in the chord frame, omega3,
    alpha3, omega4, alpha4 and the sine and cosine of theta3 - theta4."""
    L2, w = mech.L2, mech.omega2
    c3, s3, c4, s4, om3, om4, al3, al4 = (
        q[0]
        for q in fs._four_bar_loop(
            mech, theta2, *(np.array([x]) for x in (mech.L3 - delta, -ddelta, -dddelta))
        )
    )
    aA = -L2 * w**2 * np.array([math.cos(theta2), math.sin(theta2)])
    return (
        aA @ np.array([c3, s3]),
        aA @ np.array([-s3, c3]),
        om3,
        al3,
        om4,
        al4,
        s3 * c4 - c3 * s4,
        c3 * c4 + s3 * s4,
    )


@settings(max_examples=60, deadline=None)
@given(
    theta2=st.floats(0.0, 2 * math.pi),
    lengths=lengths(),
    branch=branches,
    inertia=st.floats(0.05, 1.0),
    omega2=st.floats(1.0, 200.0),
    shortening=st.floats(0.0, 1e-3),
    rate=st.floats(-1.0, 1.0),
)
def test_the_chord_terms_are_the_loop_closed_anew_on_the_shorter_chord(
    theta2, lengths, branch, inertia, omega2, shortening, rate
):
    """``four_bar.chord_terms`` writes the loop on the chord c as the tabulated rigid terms
    plus their changes; solved from scratch on c instead (``closed_anew``), every term
    agrees to rounding of its own scale. delta up to 1e-3 L3 (ten times the example's
    largest), its rate up to omega2 L3 (3e-3 L3 at omega1, the example's, is far
    less). kappa and k_F are the terms' changes for a unit d2delta/dt2 (exact: they are
    affine in it)."""
    mech = four_bar(3, lengths, branch, rocker_inertia_ratio=inertia, omega2=omega2)
    L3, w, M4, I4, L4 = mech.L3, omega2, mech.M4, mech.I4, mech.lengths[3]
    table = np.empty((1, fb.N_ELASTIC_RIGID))
    fb.elastic_rigid_table(theta2, 0.0, FOUR_BAR.geometry(mech.as_dict()), table)
    delta, ddelta = shortening * L3, rate * L3 * w
    t = table[0]
    row = (*t[:7], t[fb.R_OM4], t[fb.R_S34], t[fb.R_C34], t[fb.R_G4], t[fb.R_K])
    got = fb.chord_terms(*row, delta, ddelta, L3, w, M4)
    aAx, aAy, om3, al3, om4, al4, s34, c34 = closed_anew(mech, theta2, delta, ddelta, 0.0)
    # A large trial d2delta/dt2, so that the rounding of the terms at 0 stays out of the
    # derivatives (they are affine in it).
    big = 1e6 * (mech.L2 + L3 + L4) * w**2
    trial = closed_anew(mech, theta2, delta, ddelta, big)
    fn_sec = -I4 * al4 / L4 / s34  # the rocker's balance about O4, over sin theta34
    # Scales: the crank pin's acceleration, the coupler's and rocker's rates, the rocker's
    # reaction (its alpha4 against the rigid-body acceleration scale).
    a_scale = (mech.L2 + L3 + L4) * w**2 / min(abs(s34), 1.0)
    expected = {
        "aA_x": (aAx, a_scale),
        "aA_y": (aAy, a_scale),
        "omega3^2": (om3**2, a_scale / L3),
        "alpha3": (al3, a_scale / L3),
        "omega3": (om3, w / abs(s34)),
        "F_n/sin34": (fn_sec, I4 * a_scale / (L4 * L4 * s34 * s34)),
        "-cot34": (-c34 / s34, 1.0 / (s34 * s34)),
        "kappa": ((trial[3] - al3) / big, 1.0 / (L3 * s34 * s34)),
        "k_F": (-I4 * (trial[5] - al4) / big / L4 / s34, I4 / (L4 * L4 * s34 * s34)),
    }
    for (name, (want, scale)), value in zip(expected.items(), got):
        assert abs(value - want) <= 1e-12 * scale, name


@settings(max_examples=60, deadline=None)
@given(
    n=st.integers(1, 32),
    theta2=st.floats(0.0, 2 * math.pi),
    lengths=lengths(),
    branch=branches,
    inertia=st.floats(0.05, 1.0),
    mu=st.floats(0.01, 2.0),
    omega2=st.floats(1.0, 200.0),
    kind=st.sampled_from(["both", "both", "rates only", "deflections only"]),
    seed=st.integers(0, 2**32 - 1),
)
def test_the_kernel_equals_the_dense_reference(
    n, theta2, lengths, branch, inertia, mu, omega2, kind, seed
):
    """The O(n) march on the four-bar's chord terms against the dense reference, which
    closes the loop its own way (B on the circles about A and O4 with the chord c, the
    rates by 2x2 solves, the rocker's balance as a condition on F43) and solves the affine
    residual densely: equal to rounding, 1e-12 of the largest term of the balance as on
    the slider-crank (tests/test_foreshortening.py), the rigid scale with the rocker's
    tip, for the accelerations and the joint forces."""
    mech = four_bar(n, lengths, branch, rocker_inertia_ratio=inertia, mass_ratio=mu, omega2=omega2)
    v, vd = vibrating_state(mech, np.random.default_rng(seed), kind)
    a_ref = fs.accelerations(mech, theta2, v, vd, foreshortening=True)
    _, f_ref = fs.residual(mech, theta2, v, vd, a_ref[:, None], True, forces=True)
    a, f, _ = kernel(mech, theta2, v, vd)
    rigid = (mech.L2 + mech.L3 + mech.lengths[3]) * omega2**2
    acc_scale = highest_frequency(mech) ** 2 * np.max(np.abs(v)) + rigid + rate_term(mech, vd)
    assert np.max(np.abs(a - a_ref)) <= 1e-12 * acc_scale
    f_ref = np.array([q[0] for q in f_ref])
    assert np.max(np.abs(f - f_ref)) <= 1e-12 * (mech.M3 + mech.M4) * acc_scale


def test_the_foreshortening_terms_are_there_on_the_four_bar():
    # Not the thesis kernel in disguise: on a vibrating state the two differ by far more
    # than rounding (1e4 times the dense reference test's tolerance).
    mech = FourBar(n_masses=9)
    v, vd = vibrating_state(mech, np.random.default_rng(9), "both")
    a, _, _ = kernel(mech, 1.0, v, vd)
    thesis, _, _ = kernel(mech, 1.0, v, vd, "nonlinear")
    rigid = (mech.L2 + mech.L3 + mech.lengths[3]) * mech.omega2**2
    acc_scale = highest_frequency(mech) ** 2 * np.max(np.abs(v)) + rigid + rate_term(mech, vd)
    assert np.max(np.abs(a - thesis)) > 1e4 * 1e-12 * acc_scale


def test_the_foreshortening_model_is_refused_with_a_rigid_coupler():
    # The API, a sweep (as the config builds it) and the drivers below them: one line each.
    from flexmech.studies.sweep import Sweep

    fields, why = {"n_masses": 0, "rocker_n_masses": 3}, "not allowed with a rigid coupler"
    with pytest.raises(ParameterError, match=why) as simulate:
        flexmech.simulate(linkage="four-bar", model="foreshortening", cycles=0.1, **fields)
    assert "\n" not in str(simulate.value)
    with pytest.raises(ParameterError, match=why):
        Sweep(
            "t",
            linkage="four-bar",
            axes={"omega2": [40.0]},
            mechanism=fields,
            model="foreshortening",
        )
    mech = FourBar(**fields)
    zero = np.zeros(mech.n_coordinates)
    with pytest.raises(ParameterError, match=why):
        drivers.response(mech, 0.0, zero, zero, model="foreshortening")
    with pytest.raises(ParameterError, match=why):
        shooting.shoot(mech.with_damping_ratio(0.02), Settings(model="foreshortening"))
