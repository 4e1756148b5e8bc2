"""The foreshortening model on the four-bar with both links elastic (``docs/model.md``,
Section 15): its kernel against the independent dense reference, at rest, on blocks, and
against what it must not be.

Its other checks against independent codes: the rigid-rocker foreshortening kernel in the
stiff-rocker limit (``tests/test_elastic_rocker.py``), the integrators, sweeps and
shooting (``tests/test_foreshortening.py``), and the FE beams (``tests/test_fe.py``).
"""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from flexmech.core import eom
from flexmech.core.slider_crank.foreshortening import VECTOR_BLOCK
from flexmech.model.four_bar import FourBar
from flexmech.solve import drivers
from flexmech.solve.linkages import linkage_of
from flexmech.solve.settings import model_code
from flexmech.verification import four_bar_elastic_foreshortening as dense

from .test_elastic_rocker import ELASTIC_FOUR_BARS, elastic_four_bar
from .test_foreshortening import rate_term, vibrating_state
from .test_lumped import highest_frequency


def links(mech: FourBar):
    """The coupler and the rocker, each as the beam of its own lumped model."""
    return mech.replace(rocker_n_masses=0), mech.rocker_beam()


def state(mech: FourBar, rng, kind="both"):
    """Each link's vibrating state (``vibrating_state``), the coupler's first."""
    (v, vd), (w, wd) = (vibrating_state(m, rng, kind) for m in links(mech))
    return np.r_[v, w], np.r_[vd, wd]


def acc_scale(mech: FourBar, v, vd) -> float:
    """The largest term of the balances [m/s^2]: each link's bending acceleration
    omega_max^2 |v| and its foreshortening term sum h (ds/dt)^2, the rigid-body
    (L2 + L3 + L4) omega2^2."""
    n3 = mech.n_masses
    parts = ((v[:n3], vd[:n3]), (v[n3:], vd[n3:]))
    elastic = max(
        highest_frequency(m) ** 2 * np.max(np.abs(d)) + rate_term(m, dd)
        for m, (d, dd) in zip(links(mech), parts, strict=True)
    )
    return elastic + (mech.L2 + mech.L3 + mech.lengths[3]) * mech.omega2**2


def four_bar(n3, n4, branch, **fields):
    return FourBar(
        n_masses=n3,
        rocker_n_masses=n4,
        branch=branch,
        length_ratio=0.3,
        ground_ratio=1.15,
        rocker_ratio=0.95,
        omega2=90.0,
        **fields,
    )


@settings(max_examples=60, deadline=None)
@given(
    **ELASTIC_FOUR_BARS,
    kind=st.sampled_from(["both", "both", "rates only", "deflections only"]),
)
def test_the_kernel_equals_the_dense_reference(
    n3, n4, theta2, lengths, branch, stiffer, thicker, omega2, kind, seed
):
    """Both links' accelerations and the eight joint forces (the coupler's at A and B, the
    rocker's at O4 and B, each in its deformed chord's frame) against
    ``verification.four_bar_elastic_foreshortening``, which closes the loop on the two
    chords its own way (B on two circles, the rates by 2 x 2 solves of the loop's
    derivatives), writes every balance of both links with the deformed arms and solves
    the affine system densely: equal to rounding, 1e-12 of the largest term as the
    other linkages' tests (measured over 300 cases drawn in the same ranges with numpy,
    seed 0, n up to 12: 1.0e-14 for the accelerations, 5e-16 for the forces)."""
    mech = elastic_four_bar(n3, n4, lengths, branch, omega2, stiffer, thicker)
    v, vd = state(mech, np.random.default_rng(seed), kind)
    a, f = drivers.response(mech, theta2, v, vd, "foreshortening")
    rocker = dense.rocker_of(mech)
    w, wd = v[n3:], vd[n3:]
    vdd, wdd = dense.accelerations(mech, rocker, theta2, v[:n3], vd[:n3], w, wd)
    jf = dense.joint_forces(mech, rocker, theta2, v[:n3], vd[:n3], w, wd, vdd, wdd)
    scale = acc_scale(mech, v, vd)
    assert np.max(np.abs(a - np.r_[vdd, wdd])) <= 1e-12 * scale
    expected = np.r_[jf.F23, jf.F43, jf.F14, jf.F34]
    assert np.max(np.abs(f - expected)) <= 1e-12 * (mech.M3 + mech.M4) * scale


@pytest.mark.parametrize("n3, n4", [(1, 1), (2, 5), (9, 4), (31, 17)])
@pytest.mark.parametrize("branch", ["open", "crossed"])
def test_at_rest_it_is_the_thesis_kernel_to_rounding(n3, n4, branch):
    # With v = dv = 0 both chords keep their lengths, u = du = 0 and both d2delta/dt2 = 0:
    # the model is the thesis model's elastic four-bar (docs/model.md, Section 13), whose
    # kernel couples the links by a rank-one solve at B on the table's loop terms. This
    # kernel closes the loop anew on the chords and solves four unknowns at B, so the two
    # agree to rounding, not to the bit (measured on the cases and angles below: 1.0e-16
    # of the scale).
    mech = four_bar(n3, n4, branch)
    zero = np.zeros(n3 + n4)
    scale = acc_scale(mech, zero, zero)
    for theta2 in np.linspace(0.0, 2 * math.pi, 7):
        a, f = drivers.response(mech, theta2, zero, zero, "foreshortening")
        a_thesis, f_thesis = drivers.response(mech, theta2, zero, zero, "nonlinear")
        assert np.max(np.abs(a - a_thesis)) <= 1e-13 * scale
        assert np.max(np.abs(f - f_thesis)) <= 1e-13 * (mech.M3 + mech.M4) * scale


@pytest.mark.parametrize("n3, n4", [(1, 1), (9, 4), (31, 17)])
def test_the_foreshortening_terms_are_there(n3, n4):
    # Not the thesis kernel in disguise: on a vibrating state the two differ by far more
    # than rounding, on both links.
    mech = four_bar(n3, n4, "open")
    v, vd = state(mech, np.random.default_rng(n3))
    a, _ = drivers.response(mech, 1.0, v, vd, "foreshortening")
    thesis, _ = drivers.response(mech, 1.0, v, vd, "nonlinear")
    scale = acc_scale(mech, v, vd)
    assert np.max(np.abs(a - thesis)[:n3]) > 1e4 * 1e-13 * scale
    assert np.max(np.abs(a - thesis)[n3:]) > 1e4 * 1e-13 * scale


@pytest.mark.parametrize("B", [3, VECTOR_BLOCK + 3])
@pytest.mark.parametrize("n3, n4", [(1, 2), (9, 4)])
def test_a_block_gives_each_case_what_it_gets_alone(B, n3, n4):
    # Small blocks march a case at a time, larger ones lane by lane (vectorised): every
    # case gets the bits it gets alone, each of its own geometry (its own table).
    rng = np.random.default_rng(B + n3)
    cases = [
        four_bar(
            n3,
            n4,
            str(rng.choice(["open", "crossed"])),
            mass_ratio=0.25,
        ).replace(
            omega2=rng.uniform(20, 150),
            length_ratio=rng.uniform(0.2, 0.35),
            ground_ratio=rng.uniform(1.0, 1.3),
            rocker_ratio=rng.uniform(0.9, 1.2),
        )
        for _ in range(B)
    ]
    states = [state(m, rng) for m in cases]
    code = linkage_of(cases[0]).code
    theta2 = 2.1
    tables = np.empty((B, 1, eom.table_width(code)))
    for k, m in enumerate(cases):
        eom.rigid_table(code, theta2, 0.0, linkage_of(m).geometry(m.as_dict()), tables[k])
    rows = [drivers.case_constants(m) for m in cases]
    p = np.concatenate([r[:1] for r in rows] + [r[1:] for r in rows])  # couplers, rockers
    v = np.ascontiguousarray(np.array([s[0] for s in states]).T)
    vd = np.ascontiguousarray(np.array([s[1] for s in states]).T)
    vdd = np.zeros((n3 + n4, B))
    work, acc, forces = eom.scratch(code, n3 + n4, B)
    tab = np.arange(B, dtype=np.int64)
    model = model_code("foreshortening")
    eom.response(code, tables, tab, np.int64(0), v, vd, p, model, vdd, work, acc, forces)
    for k, m in enumerate(cases):
        alone, alone_forces = drivers.response(m, theta2, *states[k], "foreshortening")
        assert np.array_equal(vdd[:, k], alone)
        assert np.array_equal(forces[k], alone_forces)
