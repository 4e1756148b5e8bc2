"""The four-bar with an elastic coupler and an elastic rocker: their coupling at the pin B.

Each link is the thesis's lumped pinned-pinned beam in its own chord frame
(``flexmech.core.slider_crank.coupler``, ``coupler_solve``): the coupler on the chord A->B
at theta3, the rocker on the chord O4->B at theta4, the chords closing the rigid loop
(``kinematics``). The links meet at B; the derivation is in ``docs/model.md``, Section 13.

The coupling is of rank one. The rocker's solve is affine in the axial force on it at B,
phi = F34 . e4 (it enters its equations only as the slider's force enters the coupler's,
as phi w_j in its moments): one solve at phi = 0 and the derivative in phi, which is
-(T w)_j / m (``_unit_axial``), give its transverse force at B, F34 . n4 = c + d phi,
and its accelerations. With
F34 = -F43 that is one linear condition on the force F43 the coupler gets at B,
F43 . (d e4 - n4) = c, which in the coupler's frame has the form of the slider's,
F43_x = acc[5] + acc[6] F43_y: the coupler's solve runs unchanged with it, gives F43, so
phi, and the rocker's accelerations follow. O(n3 + n4) an evaluation.

Same array protocol as ``coupler.coupler_response``, on a state of n3 + n4 rows (the
coupler's first), constants (2B, N_CONSTANTS) (``flexmech.core.layout``), the
scratch of ``eom.scratch`` (the coupler's rows of ``work`` and ``acc``, then the rocker's:
``LINK_WORK``, ``LINK_ACC`` each) and forces (B, 8): the coupler's four, then the rocker's
(F14_x, F14_y by the ground at O4, F34_x, F34_y by the coupler at B) in its frame.
"""

from __future__ import annotations

import math

from numba import njit

from ..beam import finish_link, summarise_link
from ..layout import (
    MODEL_FORESHORTENING,
    MODEL_LINEAR,
    MODEL_NONLINEAR,
    P_L,
    P_L3,
    P_M,
    P_OMEGA2,
    P_SIGMA,
    P_SPLIT,
    S_PEAK_FO4,
    S_ROCKER_PEAK_MID,
)
from ..slider_crank import coupler
from ..slider_crank import foreshortening as fs
from .kinematics import R_AL4, R_C34, R_G4, R_OM4, R_S34, two_chord_terms

#: Joint force components of ``forces``: the coupler's, then the rocker's.
N_FORCES = 8
#: Rows of the rocker's ``acc`` (after its solve) with d(F34 . n4)/d phi [1] and
#: sum_j (T w)_j [1/m] (``_unit_axial``).
R_D, R_TOTAL = 7, 8

#: Rows of each link's scratch: enough for either model's kernel (``coupler``,
#: ``foreshortening``), so that the damping and the moments read the same rows of both.
LINK_WORK = max(coupler.N_WORK, fs.N_WORK)
LINK_ACC = max(coupler.N_ACC, fs.N_ACC)
#: Rows of each link's ``acc`` that the foreshortening model's march leaves alone, for the
#: loop's terms of ``two_chord_terms``: d alpha/d d2delta of the link's own chord and of
#: the other's [rad/m], and C (coupler) or S (rocker) [1]. Two of them are the rows of
#: ``_pin_solve``'s results, which it computes in place: a loop over the cases that writes
#: rows it does not read needs a check per pair of rows that they do not overlap, and
#: with too many the compiler leaves it scalar.
K_OWN, K_OTHER, K_TURN = fs.R_MARCH + 1, fs.R_TAN, fs.R_MARCH
#: The most masses (both links) of a single case whose links' solves are inlined
#: (``_nonlinear_one``).
INLINE_MASSES = 40

# Each link's solve, compiled once as a function of its own: inlined (as the slider-crank's
# kernel has it), its four calls here doubled the kernels' compile time from cold.
_link_solve = njit(cache=True, _nrt=False)(coupler.coupler_solve.py_func)
# The same for the foreshortening model's two passes (inlined twice, they added a third to
# a cold ``warm_up``).
_link_pass1 = njit(cache=True, error_model="numpy", _nrt=False)(fs.pass1.py_func)
_link_march = njit(cache=True, error_model="numpy", _nrt=False)(fs.march.py_func)


@njit(cache=True, inline="always")
def split(p):
    """n3, the coupler's masses: the first n3 rows of the state are the coupler's."""
    return int(p[p.shape[0] // 2, P_SPLIT])


@njit(cache=True, inline="always")
def _rocker_frame(rigid_tables, table_of_case, row, p, acc, B):
    """Rows 0-6 of the rocker's ``acc``: O4 fixed, the frame's omega4^2, alpha4, omega4,
    and the condition at B F34_x = acc[5] (the axial force phi, set by the caller)."""
    for c in range(B):
        t = table_of_case[c]
        om = p[c, P_OMEGA2]
        om4 = rigid_tables[t, row, R_OM4] * om
        acc[0, c] = 0.0
        acc[1, c] = 0.0
        acc[2, c] = om4 * om4
        acc[3, c] = rigid_tables[t, row, R_AL4] * om * om
        acc[4, c] = om4
        acc[5, c] = 0.0
        acc[6, c] = 0.0


# error_model="numpy": the foreshortening model's loops over the cases divide, and numba's
# default check of every divisor keeps them scalar (``slider_crank.foreshortening``).
@njit(cache=True, error_model="numpy", _nrt=False)
def response(rigid_tables, table_of_case, row, v, vd, p, model, vdd, work, acc, forces):
    """Accelerations of both links and their joint forces, for a block.

    Parameters
    ----------
    rigid_tables : ndarray, shape (tables, rows, N_ELASTIC_RIGID)
        Tables of ``kinematics.elastic_rigid_table`` [scaled units, see there].
    table_of_case : ndarray of int64, shape (B,)
        The table of each case.
    row : int
        The row of the tables at the crank angle of this evaluation.
    v, vd : ndarray, shape (n3 + n4, B)
        The coupler's deflections, then the rocker's [m], and their rates [m/s].
    p : ndarray, shape (2B, N_CONSTANTS)
        Constants of each case (``flexmech.core.layout``: the coupler's rows, then the
        rocker's, n3 in their ``P_SPLIT`` column).
    model : int
        ``MODEL_NONLINEAR``, ``MODEL_LINEAR`` or ``MODEL_FORESHORTENING`` (both links
        elastic), for both links.
    vdd : ndarray, shape (n3 + n4, B)
        Output: the accelerations [m/s^2].
    work : ndarray, shape (2 LINK_WORK, n3 + n4, B)
        Scratch: rows 0 .. LINK_WORK - 1 the coupler's, the next LINK_WORK the rocker's
        (each on its first stations); rows 1 and LINK_WORK + 1 hold each link's z = T v
        afterwards, which ``bending_moments`` reads.
    acc : ndarray, shape (2 LINK_ACC + 4, B)
        Per-case scratch, the coupler's rows, the rocker's, then its forces; rows 0-1 hold
        the crank pin's acceleration in the coupler's frame afterwards [m/s^2].
    forces : ndarray, shape (B, N_FORCES)
        Output: the joint forces [N], the coupler's in its frame, then the rocker's in its.
    """
    if v.shape[1] == 1:
        if model == MODEL_NONLINEAR and split(p) > 0 and v.shape[0] <= INLINE_MASSES:
            _rocker_frame(rigid_tables, table_of_case, row, p[:1], acc[LINK_ACC:], 1)
            _nonlinear_one(rigid_tables, table_of_case, row, v, vd, p, vdd, work, acc, forces)
        else:
            _response(rigid_tables, table_of_case, row, v, vd, p, model, vdd, work, acc, forces, 1)
    else:
        _response(
            rigid_tables, table_of_case, row, v, vd, p, model, vdd, work, acc, forces, v.shape[1]
        )


# Inlined: ``response`` calls it twice, once with a constant block width of one, so that a
# single case's loops over the cases fold away (as ``foreshortening.response``).
@njit(cache=True, error_model="numpy", inline="always")
def _response(rigid_tables, table_of_case, row, v, vd, p, model, vdd, work, acc, forces, B):
    """The body of ``response`` for a block of B cases (B = v.shape[1])."""
    if model == MODEL_FORESHORTENING:
        _foreshortening(rigid_tables, table_of_case, row, v, vd, p, vdd, work, acc, forces, B)
        return
    _rocker_frame(rigid_tables, table_of_case, row, p[:B], acc[LINK_ACC:], B)
    if split(p) == 0:
        _rigid_coupler(rigid_tables, table_of_case, row, v, vd, p, model, vdd, work, acc, forces, B)
    elif model == MODEL_LINEAR:
        _linear(rigid_tables, table_of_case, row, v, vd, p, vdd, work, acc, forces, B)
    else:
        _nonlinear(rigid_tables, table_of_case, row, v, vd, p, vdd, work, acc, forces, B)


@njit(cache=True, inline="always")
def _views(p, work, acc, B):
    """Each link's constants, scratch and (the rocker's) forces, as views of the block's:
    the rocker's forces in scratch rows of acc seen as (B, 4), so that every argument of
    the links' solve is C-contiguous (it compiles once, and vectorises)."""
    fr = acc[2 * LINK_ACC : 2 * LINK_ACC + coupler.N_FORCES].reshape((B, coupler.N_FORCES))
    return (
        p[:B],
        p[B:],
        work[:LINK_WORK],
        work[LINK_WORK:],
        acc[:LINK_ACC],
        acc[LINK_ACC : 2 * LINK_ACC],
        fr,
    )


@njit(cache=True, inline="always")
def _unit_axial(pr, work_r, acc_r, n4, B):
    """The rocker's d = d(F34 . n4)/d phi and sum_j (T w)_j of each case, into its acc rows
    ``R_D``, ``R_TOTAL`` (``_nonlinear``): phi adds -phi w_j to its moments, so -phi
    (T w)_j / m to its accelerations (its solve's step after the moments is T, then 1/m:
    no rank-one term, the condition at B having no F34_y), -phi sum x_j (T w)_j / L4 to
    F34 . n4 (its moment about O4). Rows 7-14 are its solve's sums, spent by then."""
    for c in range(B):
        acc_r[R_D, c] = 0.0
        acc_r[R_TOTAL, c] = 0.0
    for j in range(n4):
        for c in range(B):
            z = work_r[1, j, c]
            acc_r[R_D, c] += (2.0 * j + 1.0) * pr[c, P_L] * z
            acc_r[R_TOTAL, c] += z
    for c in range(B):
        acc_r[R_D, c] = -acc_r[R_D, c] / pr[c, P_L3]


@njit(cache=True, inline="always")
def _nonlinear(rigid_tables, table_of_case, row, v, vd, p, vdd, work, acc, forces, B):
    """All the terms: the rocker at phi = 0 and its derivative in phi, then the coupler
    with the rocker's condition at B, then phi and the rocker's state at it."""
    n3 = split(p)
    pc, pr, work_c, work_r, acc_c, acc_r, fr = _views(p, work, acc, B)
    _link_solve(v[n3:], vd[n3:], pr, MODEL_NONLINEAR, vdd[n3:], work_r, acc_r, fr)
    _condition_at_B(rigid_tables, table_of_case, row, v, p, work_r, acc_c, acc_r, fr, B)
    _link_solve(v[:n3], vd[:n3], pc, MODEL_NONLINEAR, vdd[:n3], work_c, acc_c, forces)
    _rocker_at_phi(rigid_tables, table_of_case, row, v, p, vdd, work_r, acc_r, fr, forces, B)


# ``_nonlinear`` for a single case, each link's solve inlined: that saves two calls, each
# passing seven arrays field by field, about 25 ns an evaluation (an RK4 step 0.88 of its
# time at n = 5 per link, 0.90-0.94 at n = 9: the third table of ``python
# benchmarks/versions.py fbc45f9 f855265``). From n = 31 per
# link it gains nothing, and at n = 127 it cost 5-7 %: there the calls stay
# (``INLINE_MASSES``). Inlined into the block's kernel as well, the solves tripled the cold
# compile of ``response`` (26 s to 79 s), so the block keeps its calls.
@njit(cache=True, inline="always")
def _nonlinear_one(rigid_tables, table_of_case, row, v, vd, p, vdd, work, acc, forces):
    """``_nonlinear`` for a block of one."""
    n3 = split(p)
    pc, pr, work_c, work_r, acc_c, acc_r, fr = _views(p, work, acc, 1)
    coupler.solve_one(v[n3:], vd[n3:], pr, True, vdd[n3:], work_r, acc_r, fr)
    _condition_at_B(rigid_tables, table_of_case, row, v, p, work_r, acc_c, acc_r, fr, 1)
    coupler.solve_one(v[:n3], vd[:n3], pc, True, vdd[:n3], work_c, acc_c, forces)
    _rocker_at_phi(rigid_tables, table_of_case, row, v, p, vdd, work_r, acc_r, fr, forces, 1)


@njit(cache=True, inline="always")
def _condition_at_B(rigid_tables, table_of_case, row, v, p, work_r, acc_c, acc_r, fr, B):
    """After the rocker's solve at phi = 0: its derivative in phi (``_unit_axial``), the
    coupler's frame terms, and the rocker's condition at B in the slider's places of the
    coupler's ``acc``. With s = sin(theta3 - theta4), k = cos(theta3 - theta4),
    n4 . i = s, n4 . j = k, e4 . i = k, e4 . j = -s, and F34 . n4 = c + d phi,
    F43 . (d e4 - n4) = c reads F43_x (d k - s) - F43_y (d s + k) = c."""
    n3 = split(p)
    _unit_axial(p[B:], work_r, acc_r, v.shape[0] - n3, B)
    coupler.case_rigid(rigid_tables, table_of_case, row, p[:B], acc_c)
    for c in range(B):
        t = table_of_case[c]
        s = rigid_tables[t, row, R_S34]
        k = rigid_tables[t, row, R_C34]
        d = acc_r[R_D, c]
        den = d * k - s
        acc_c[5, c] = fr[c, 3] / den
        acc_c[6, c] = (d * s + k) / den


@njit(cache=True, inline="always")
def _rocker_at_phi(rigid_tables, table_of_case, row, v, p, vdd, work_r, acc_r, fr, forces, B):
    """After the coupler's solve: phi = F34 . e4 = -(F43_x k - F43_y s), the rocker's
    forces and accelerations at it (F14 = -F34 - sum D: F14_x moves by -phi, F14_y by
    -phi (d + sum (T w)_j)), and its forces into ``forces``."""
    n3 = split(p)
    for c in range(B):
        t = table_of_case[c]
        s = rigid_tables[t, row, R_S34]
        k = rigid_tables[t, row, R_C34]
        phi = -(forces[c, 2] * k - forces[c, 3] * s)
        d = acc_r[R_D, c]
        fr[c, 0] -= phi
        fr[c, 1] -= phi * (d + acc_r[R_TOTAL, c])
        fr[c, 2] = phi
        fr[c, 3] += phi * d
        acc_r[5, c] = phi * acc_r[coupler.A_INV_M, c]  # phi/m, the rows' factor below
    for j in range(v.shape[0] - n3):
        for c in range(B):
            vdd[n3 + j, c] -= acc_r[5, c] * work_r[1, j, c]
    _rocker_forces(fr, forces, B)


@njit(cache=True, error_model="numpy", inline="always")
def _foreshortening(rigid_tables, table_of_case, row, v, vd, p, vdd, work, acc, forces, B):
    """The foreshortening model on both links (``docs/model.md``, Section 15): each link
    is the slider-crank's foreshortening coupler in its own chord frame (``pass1``, then
    its march from its first pin, A or O4, in three lanes: the value, per unit axial
    force there, per unit angular acceleration of its frame), the loop closes on both
    shortened chords (``two_chord_terms``), and the four unknowns, the axial forces at A
    and O4 and both d2delta/dt2, come from the two components of F43 = -F34 at B and the
    definition of each link's d2delta/dt2 (``_pin_solve``)."""
    n3 = split(p)
    n4 = v.shape[0] - n3
    pc, pr, work_c, work_r, acc_c, acc_r, fr = _views(p, work, acc, B)
    state_c = acc_c[fs.R_STATE : fs.R_STATE + 12]
    state_r = acc_r[fs.R_STATE : fs.R_STATE + 12]
    # The links' passes take the block width as a variable: a constant would compile them
    # a second time (``eom``, "Literals"); ``fs.march`` branches on it once a call.
    width = v.shape[1]
    _link_pass1(v[:n3], vd[:n3], pc, work_c, acc_c, state_c, width)
    _link_pass1(v[n3:], vd[n3:], pr, work_r, acc_r, state_r, width)
    _two_chords(rigid_tables, table_of_case, row, pc, acc_c, acc_r, B)
    lanes_c = work_c[fs.W_LANES : fs.W_LANES + 2]
    lanes_r = work_r[fs.W_LANES : fs.W_LANES + 2]
    _link_march(v[:n3], vd[:n3], pc, work_c, acc_c, state_c, vdd[:n3], lanes_c, width)
    _link_march(v[n3:], vd[n3:], pr, work_r, acc_r, state_r, vdd[n3:], lanes_r, width)
    _pin_solve(acc_c, acc_r, state_c, state_r, B)
    for c in range(B):
        A0, A0r = acc_c[fs.R_MARCH, c], acc_r[fs.R_MARCH, c]
        dal3, dal4 = acc_c[fs.R_MARCH + 1, c], acc_r[fs.R_MARCH + 1, c]
        forces[c, 0] = A0
        forces[c, 1] = acc_c[fs.R_MU0, c] + acc_c[fs.R_NU0, c] * A0
        forces[c, 2] = -((state_c[0, c] + state_c[4, c] * A0) + state_c[8, c] * dal3)
        forces[c, 3] = -((state_c[1, c] + state_c[5, c] * A0) + state_c[9, c] * dal3)
        forces[c, 4] = A0r
        forces[c, 5] = acc_r[fs.R_MU0, c] + acc_r[fs.R_NU0, c] * A0r
        forces[c, 6] = -((state_r[0, c] + state_r[4, c] * A0r) + state_r[8, c] * dal4)
        forces[c, 7] = -((state_r[1, c] + state_r[5, c] * A0r) + state_r[9, c] * dal4)
    for i in range(n3):
        for c in range(B):
            a = vdd[i, c] + lanes_c[0, i, c] * acc_c[fs.R_MARCH, c]
            vdd[i, c] = a + lanes_c[1, i, c] * acc_c[fs.R_MARCH + 1, c]
    for j in range(n4):
        for c in range(B):
            a = vdd[n3 + j, c] + lanes_r[0, j, c] * acc_r[fs.R_MARCH, c]
            vdd[n3 + j, c] = a + lanes_r[1, j, c] * acc_r[fs.R_MARCH + 1, c]


@njit(cache=True, error_model="numpy", inline="always")
def _two_chords(rigid_tables, table_of_case, row, pc, acc_c, acc_r, B):
    """Each link's frame terms on the shortened chords (``two_chord_terms``), from the
    table's row and each link's delta, ddelta/dt (rows ``R_U``, ``R_DU`` of pass 1): into
    rows ``R_AX`` .. ``R_OM3`` of its ``acc`` (the rocker's origin O4 fixed), ``R_KAPPA``
    = 1 (its march's third lane per unit alpha), and ``K_OWN``, ``K_OTHER``, ``K_TURN``."""
    # Every input gathered first into a row that a result replaces (the table's terms,
    # the constants, both links' delta and rate), so that the loop that computes reads
    # each row it writes (``K_TURN``); a loop that reads the tables at each case's index
    # stays scalar, and so would the arithmetic in it.
    for c in range(B):
        t = table_of_case[c]
        acc_c[0, c] = rigid_tables[t, row, 0]
        acc_c[1, c] = rigid_tables[t, row, 1]
        acc_c[2, c] = rigid_tables[t, row, R_S34]
        acc_c[3, c] = rigid_tables[t, row, R_C34]
        acc_c[4, c] = rigid_tables[t, row, R_G4]
        acc_r[2, c] = pc[c, P_L3]
        acc_r[3, c] = pc[c, P_OMEGA2]
        acc_c[K_OTHER, c], acc_c[K_TURN, c] = acc_c[fs.R_U, c], acc_c[fs.R_DU, c]
        acc_r[K_OTHER, c], acc_r[K_TURN, c] = acc_r[fs.R_U, c], acc_r[fs.R_DU, c]
        acc_r[fs.R_AX, c], acc_r[fs.R_AY, c] = 0.0, 0.0
        acc_c[fs.R_KAPPA, c], acc_r[fs.R_KAPPA, c] = 1.0, 1.0
    for c in range(B):
        aAx, aAy, w33, al3, om3, w44, al4, om4, k33, k34, k43, k44, C, S = two_chord_terms(
            acc_c[0, c], acc_c[1, c], acc_c[2, c], acc_c[3, c], acc_c[4, c],
            acc_c[K_OTHER, c], acc_c[K_TURN, c], acc_r[K_OTHER, c], acc_r[K_TURN, c],
            acc_r[2, c], acc_r[3, c],
        )  # fmt: skip
        acc_c[fs.R_AX, c], acc_c[fs.R_AY, c], acc_c[fs.R_W3SQ, c] = aAx, aAy, w33
        acc_c[fs.R_AL3, c], acc_c[fs.R_OM3, c] = al3, om3
        acc_r[fs.R_W3SQ, c], acc_r[fs.R_AL3, c], acc_r[fs.R_OM3, c] = w44, al4, om4
        acc_c[K_OWN, c], acc_c[K_OTHER, c], acc_r[K_OTHER, c], acc_r[K_OWN, c] = k33, k34, k43, k44
        acc_c[K_TURN, c], acc_r[K_TURN, c] = C, S


@njit(cache=True, error_model="numpy", inline="always")
def _pin_solve(acc_c, acc_r, state_c, state_r, B):
    """The four unknowns of ``_foreshortening``, per case, from the marches' lanes at B.

    Each link's end values X = X0 + X_a A_0 + X_d dalpha (A_n, S_n and D = d2u/dt2 at B,
    ``foreshortening.response``), dalpha3 = k33 d2delta3 + k34 d2delta4 and dalpha4 =
    k43 d2delta3 + k44 d2delta4. The two conditions D = d2delta/dt2 give both d2delta/dt2
    as affine in (A_0, A_0r) (a 2 x 2 matrix that is -1 at rest), and then
    (A_n, S_n) + R(theta4 - theta3) (A_rn, S_rn) = 0, F43 = -F34 at the massless pin,
    gives A_0 and A_0r (a second 2 x 2). Into rows ``R_MARCH`` (A_0) and ``R_MARCH + 1``
    (dalpha) of each link's ``acc``."""
    for c in range(B):
        C = acc_c[K_TURN, c]
        S = acc_r[K_TURN, c]
        k33, k34 = acc_c[K_OWN, c], acc_c[K_OTHER, c]
        k43, k44 = acc_r[K_OTHER, c], acc_r[K_OWN, c]
        d30, d3a, d3d = fs.end_ddelta(state_c, acc_c, c)
        d40, d4a, d4d = fs.end_ddelta(state_r, acc_r, c)
        # [[d3d k33 - 1, d3d k34], [d4d k43, d4d k44 - 1]] (dd3, dd4) = -(d30 + d3a A_0,
        # d40 + d4a A_0r); its inverse N.
        m11, m12 = d3d * k33 - 1.0, d3d * k34
        m21, m22 = d4d * k43, d4d * k44 - 1.0
        inv = 1.0 / (m11 * m22 - m12 * m21)
        n11, n12, n21, n22 = m22 * inv, -m12 * inv, -m21 * inv, m11 * inv
        # d2delta_k = g_k0 + g_kA A_0 + g_kR A_0r, then dalpha_k the same way.
        g30, g3A, g3R = -(n11 * d30 + n12 * d40), -n11 * d3a, -n12 * d4a
        g40, g4A, g4R = -(n21 * d30 + n22 * d40), -n21 * d3a, -n22 * d4a
        a30, a3A, a3R = k33 * g30 + k34 * g40, k33 * g3A + k34 * g4A, k33 * g3R + k34 * g4R
        a40, a4A, a4R = k43 * g30 + k44 * g40, k43 * g3A + k44 * g4A, k43 * g3R + k44 * g4R
        # End forces, affine in (A_0, A_0r): the coupler's (x) and the rocker's (y).
        ax0 = state_c[0, c] + state_c[8, c] * a30
        axA = state_c[4, c] + state_c[8, c] * a3A
        axR = state_c[8, c] * a3R
        sx0 = state_c[1, c] + state_c[9, c] * a30
        sxA = state_c[5, c] + state_c[9, c] * a3A
        sxR = state_c[9, c] * a3R
        ay0 = state_r[0, c] + state_r[8, c] * a40
        ayA = state_r[8, c] * a4A
        ayR = state_r[4, c] + state_r[8, c] * a4R
        sy0 = state_r[1, c] + state_r[9, c] * a40
        syA = state_r[9, c] * a4A
        syR = state_r[5, c] + state_r[9, c] * a4R
        e10 = ax0 + C * ay0 - S * sy0
        e1A = axA + C * ayA - S * syA
        e1R = axR + C * ayR - S * syR
        e20 = sx0 + S * ay0 + C * sy0
        e2A = sxA + S * ayA + C * syA
        e2R = sxR + S * ayR + C * syR
        inv_det = 1.0 / (e1A * e2R - e1R * e2A)
        A0 = -(e10 * e2R - e1R * e20) * inv_det
        A0r = -(e1A * e20 - e10 * e2A) * inv_det
        acc_c[fs.R_MARCH, c] = A0
        acc_r[fs.R_MARCH, c] = A0r
        acc_c[fs.R_MARCH + 1, c] = a30 + a3A * A0 + a3R * A0r
        acc_r[fs.R_MARCH + 1, c] = a40 + a4A * A0 + a4R * A0r


@njit(cache=True, inline="always")
def _linear(rigid_tables, table_of_case, row, v, vd, p, vdd, work, acc, forces, B):
    """The linearised variant: every force that multiplies a deflection at its rigid-body
    value. The axial forces at B multiply the deflections (F43_x v_i, F34_x w_j), so each
    link is driven by the rigid linkage's: the coupler with the rigid rocker's condition
    at B (the table's, for the lumped rocker's inertia), the rocker with the rigid
    phi = -F43 . e4; the joint forces then follow from both links' balances."""
    n3 = split(p)
    pc, pr, work_c, work_r, acc_c, acc_r, fr = _views(p, work, acc, B)
    coupler.case_rigid(rigid_tables, table_of_case, row, pc, acc_c)
    _link_solve(v[:n3], vd[:n3], pc, MODEL_LINEAR, vdd[:n3], work_c, acc_c, forces)
    for c in range(B):
        t = table_of_case[c]
        s = rigid_tables[t, row, R_S34]
        k = rigid_tables[t, row, R_C34]
        # The rigid coupler's F43: its moment about A, L3 F43_y = sum m x_i a_yi, with
        # a_yi = aA_y + alpha3 x_i, sum m x_i = M3 L3/2, sum m x_i^2 = M3 L3^2 (1/3 -
        # 1/(12 n^2)); F43_x from the condition at B.
        M3 = p[c, P_M] * n3
        L3 = p[c, P_L3]
        Fy = 0.5 * M3 * acc_c[1, c] + M3 * L3 * (1.0 / 3.0 - 1.0 / (12.0 * n3 * n3)) * acc_c[3, c]
        Fx = acc_c[5, c] + acc_c[6, c] * Fy
        acc_r[5, c] = -(Fx * k - Fy * s)
    _link_solve(v[n3:], vd[n3:], pr, MODEL_LINEAR, vdd[n3:], work_r, acc_r, fr)
    # The forces at B of the linear solution: F43 . n4 = -F34_y (the rocker's moment
    # about O4) with the coupler's F43_y (its moment about A); the axial forces at A and
    # O4 move with F43_x and F34_x (each link's balance along its chord).
    for c in range(B):
        t = table_of_case[c]
        s = rigid_tables[t, row, R_S34]
        k = rigid_tables[t, row, R_C34]
        Fx = -(fr[c, 3] + forces[c, 3] * k) / s
        forces[c, 0] += forces[c, 2] - Fx
        forces[c, 2] = Fx
        phi = -(Fx * k - forces[c, 3] * s)
        fr[c, 0] += fr[c, 2] - phi
        fr[c, 2] = phi
    _rocker_forces(fr, forces, B)


@njit(cache=True, inline="always")
def _rigid_coupler(rigid_tables, table_of_case, row, v, vd, p, model, vdd, work, acc, forces, B):
    """A rigid coupler (n3 = 0: mass M3 in its rows' ``P_M``, inertia about A I_A in their
    ``P_EI``, its centre at mid-chord) and the elastic rocker: the rocker at phi = 0 and
    its derivative in phi, the coupler's moment about A, L3 F43_y = M3 (L3/2) aA_y +
    I_A alpha3, with the rocker's condition at B for F43_x, its force balance for F23 =
    M3 aG - F43, then phi and the rocker at it (``docs/model.md``, Section 14). The
    linearised variant drives the rocker with the rigid linkage's phi, its condition at B
    the rigid rocker's (the table's, for the lumped rocker's inertia), and takes F43 . n4
    from the rocker's balance."""
    n4 = v.shape[0]
    pc, pr, work_c, work_r, acc_c, acc_r, fr = _views(p, work, acc, B)
    coupler.case_rigid(rigid_tables, table_of_case, row, pc, acc_c)
    if model == MODEL_LINEAR:
        for c in range(B):
            t = table_of_case[c]
            s = rigid_tables[t, row, R_S34]
            k = rigid_tables[t, row, R_C34]
            Fy = coupler.rigid_coupler_Fy(pc, acc_c, c)
            acc_r[5, c] = -((acc_c[5, c] + acc_c[6, c] * Fy) * k - Fy * s)
        _link_solve(v, vd, pr, MODEL_LINEAR, vdd, work_r, acc_r, fr)
        for c in range(B):
            t = table_of_case[c]
            s = rigid_tables[t, row, R_S34]
            k = rigid_tables[t, row, R_C34]
            Fy = coupler.rigid_coupler_Fy(pc, acc_c, c)
            Fx = -(fr[c, 3] + Fy * k) / s  # F43 . n4 = -F34_y
            coupler.rigid_coupler_forces(pc, acc_c, c, Fx, Fy, forces)
            phi = -(Fx * k - Fy * s)
            fr[c, 0] += fr[c, 2] - phi
            fr[c, 2] = phi
        _rocker_forces(fr, forces, B)
        return
    _link_solve(v, vd, pr, MODEL_NONLINEAR, vdd, work_r, acc_r, fr)
    _unit_axial(pr, work_r, acc_r, n4, B)
    for c in range(B):
        t = table_of_case[c]
        s = rigid_tables[t, row, R_S34]
        k = rigid_tables[t, row, R_C34]
        d = acc_r[R_D, c]
        Fy = coupler.rigid_coupler_Fy(pc, acc_c, c)
        Fx = (fr[c, 3] + Fy * (d * s + k)) / (d * k - s)  # F43 . (d e4 - n4) = c
        coupler.rigid_coupler_forces(pc, acc_c, c, Fx, Fy, forces)
        phi = -(Fx * k - Fy * s)
        fr[c, 0] -= phi
        fr[c, 1] -= phi * (d + acc_r[R_TOTAL, c])
        fr[c, 2] = phi
        fr[c, 3] += phi * d
        acc_r[5, c] = phi * acc_r[coupler.A_INV_M, c]
    for j in range(n4):
        for c in range(B):
            vdd[j, c] -= acc_r[5, c] * work_r[1, j, c]
    _rocker_forces(fr, forces, B)


@njit(cache=True, inline="always")
def _rocker_forces(fr, forces, B):
    """The rocker's forces, kept in scratch during the solve, into their columns 4-7."""
    for c in range(B):
        for j in range(coupler.N_FORCES):
            forces[c, coupler.N_FORCES + j] = fr[c, j]


@njit(cache=True, _nrt=False)
def damping(vd, p, work, acc, vdd):
    """Subtract each link's Rayleigh damping (``coupler.rayleigh_damping``), with its own
    constants, after ``response``; a rigid coupler has none.

    Parameters
    ----------
    vd : ndarray, shape (n3 + n4, B)
        Rates of both links' deflections [m/s].
    p : ndarray, shape (2B, N_CONSTANTS)
        Constants: the coupler's rows, then the rocker's.
    work, acc : ndarray
        The scratch of the ``response`` call that gave ``vdd`` (each link's 1/(2l) and
        1/m rows read, its work rows 0, 2 and 4 overwritten).
    vdd : ndarray, shape (n3 + n4, B)
        Accelerations of both links [m/s^2], damped in place.
    """
    n3 = split(p)
    pc, pr, work_c, work_r, acc_c, acc_r, _ = _views(p, work, acc, vd.shape[1])
    if n3 > 0:
        coupler.rayleigh_damping(vd[:n3], pc, work_c, acc_c, vdd[:n3])
    coupler.rayleigh_damping(vd[n3:], pr, work_r, acc_r, vdd[n3:])


@njit(cache=True, _nrt=False, inline="always")
def bending_moments(work, p, acc, out):
    """Bending moments of both links, sagging positive, from ``response``'s scratch: each
    link's ``coupler.bending_moments``.

    Parameters
    ----------
    work, acc : ndarray, shapes (2 LINK_WORK, n3 + n4, B) and (2 LINK_ACC + 4, B)
        The scratch of the last ``response`` call.
    p : ndarray, shape (2B, N_CONSTANTS)
        Constants of each case: the coupler's rows, then the rocker's.
    out : ndarray, shape (n3 + n4, B)
        Output: M_i of the coupler's stations, then the rocker's [N m].
    """
    n3 = split(p)
    pc, pr, work_c, work_r, acc_c, acc_r, _ = _views(p, work, acc, out.shape[1])
    coupler.bending_moments(work_c, pc, acc_c, out[:n3])
    coupler.bending_moments(work_r, pr, acc_r, out[n3:])


@njit(cache=True, _nrt=False, inline="always")
def summarise(v, forces, p, c, last, summary, moments):
    """Fold one evaluation of case c into its summary: the coupler's measures
    (``coupler.summarise``), the rocker's midpoint and stress, the force at O4.

    Parameters
    ----------
    v : ndarray, shape (n3 + n4, B)
        Deflections of both links [m].
    forces : ndarray, shape (B, N_FORCES)
        Joint forces of the same evaluation (``response``) [N].
    p : ndarray, shape (2B, N_CONSTANTS)
        Constants: the coupler's rows, then the rocker's.
    c : int
        The case.
    last : bool
        Whether the evaluation lies in the last revolution (the RMS window).
    summary : ndarray, shape (B, N_SUMMARY)
        Running summary (``flexmech.core.layout``, ``S_*``), updated in place.
    moments : ndarray, shape (n3 + n4, B)
        Bending moments of both links of the same evaluation [N m].
    """
    n3 = split(p)
    sigma4 = p[p.shape[0] // 2 + c, P_SIGMA]
    if n3 > 0:  # a rigid coupler has no deflection: its columns stay 0
        coupler.summarise(v[:n3], forces, p, c, last, summary, moments[:n3])
    else:
        coupler.summarise_forces(forces, c, summary)
    summarise_link(v[n3:], sigma4, c, last, summary, moments[n3:], S_ROCKER_PEAK_MID)
    f = forces[c, coupler.N_FORCES] ** 2 + forces[c, coupler.N_FORCES + 1] ** 2
    summary[c, S_PEAK_FO4] = max(summary[c, S_PEAK_FO4], f)


@njit(cache=True, _nrt=False)
def finish_summary(summary, c, rms_samples):
    """Close case c's summary: the coupler's (``coupler.finish_summary``), the rocker's RMS
    and the peak force magnitude at O4.

    Parameters
    ----------
    summary : ndarray, shape (B, N_SUMMARY)
        Running summary of ``summarise``, finished in place.
    c : int
        The case.
    rms_samples : int
        Number of samples summed into the RMS columns (>= 1).
    """
    coupler.finish_summary(summary, c, rms_samples)
    finish_link(summary, c, rms_samples, S_ROCKER_PEAK_MID)
    summary[c, S_PEAK_FO4] = math.sqrt(summary[c, S_PEAK_FO4])
