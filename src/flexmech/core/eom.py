"""The equations of motion the integrators step, by linkage: the one table at kernel level.

The integrators (``rk4``, ``generalized_alpha``) call these functions with the linkage's
code (``flexmech.core.layout``), and each function branches to the linkage's own module;
the right-hand side is ``evaluate``, inlined at the call sites of ``generalized_alpha``;
``rk4``'s inner loop, where it counts, writes the same branches out at each call site
(marked "linkage dispatch"; ``evaluate`` says why). A new linkage adds its module (as
``slider_crank``), one branch to each function here and one at each marked call site;
nothing else of ``core`` changes. The branch is taken on an integer that is the same for
a whole run, so it costs nothing measurable.

Literals: a call to a right-hand side or an integrator from another kernel passes no
constant (``0``, ``1``, ``False``). numba types a constant argument as a literal
(``Literal[int](0)``) and compiles the callee, and all it calls, a second time for it: that
doubled the cold compile of every right-hand side. The call sites pass ``np.int64(0)``,
``np.bool_(False)`` or a variable instead; the literal on purpose is ``rk4``'s block width
of one (small helpers, as ``beam.apply_T``, take literal offsets at no cost worth noting).
``tests/test_reliability.py`` counts the compiled overloads of the large kernels.

Reference counts: every kernel called once an evaluation or a step that allocates nothing
(the right-hand sides, the damping, the moments, the summaries, the state check) is
compiled with ``_nrt=False``. numba otherwise counts references to each array argument
and each view (a slice, a row of the scratch) with an atomic add and subtract: in a
one-case RK4 step, the half of the elastic four-bar's time and a third of the
slider-crank's at n = 9 (``perf record`` of such a run: ``NRT_incref`` and ``NRT_decref``
on top), for no arithmetic. Without them a one-case step costs 0.52 (slider-crank,
storing its history) and 0.32 (elastic four-bar) of what it did at n = 5, the same bits
(``python benchmarks/versions.py 3c99a70 f6e7778``). Such a kernel cannot
allocate: its scratch comes from ``scratch`` (the foreshortening march's state and
lanes are rows of it); the integrators, which allocate, keep the counts.

Calls: a kernel compiled on its own is called with each array argument passed field by
field (its pointer, shape and strides), about 12 ns for a link's solve of seven arrays. A
single case pays that alone, so a right-hand side may inline, in its block-of-one branch,
what it calls once an evaluation: the elastic four-bar's single case inlines both links'
solves (``four_bar.elastic._nonlinear_one``, up to ``INLINE_MASSES`` masses), 0.88 of its
RK4 step at n = 5 per link. A block keeps its calls: the inlined copies add to the cold
compile (in both of ``elastic.response``'s branches they tripled it).

Every linkage follows the same array protocol, described in ``evaluate``. A linkage
may have several models of its elastic link, by code (slider-crank: ``MODEL_*`` of
``flexmech.core.layout``); where they have kernels of their own, the same call sites
branch on the model too.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from . import mathieu
from .four_bar import elastic
from .four_bar import kinematics as four_bar
from .layout import (
    FOUR_BAR,
    FOUR_BAR_ELASTIC,
    MATHIEU,
    MODEL_FORESHORTENING,
    P_ALPHA,
    P_BETA,
    P_OMEGA2,
    SLIDER_CRANK,
)
from .slider_crank import coupler, foreshortening


@njit(cache=True, inline="always")
def coupler_kernels(linkage):
    """Whether the linkage runs the slider-crank's coupler kernels (``slider_crank``).

    The four-bar with a rigid rocker does, on crank-angle tables of its own
    (``four_bar.kinematics``: the rocker's reaction in the places of the slider's terms;
    the foreshortening model's chord on its loop, ``four_bar.chord_terms``). Inlined: at
    the integrators' call sites it costs nothing.

    Parameters
    ----------
    linkage : int
        Linkage code (``flexmech.core.layout``).

    Returns
    -------
    bool
        True for ``SLIDER_CRANK`` and ``FOUR_BAR``.
    """
    return linkage == SLIDER_CRANK or linkage == FOUR_BAR


@njit(cache=True)
def scratch(linkage, n, B):
    """Scratch arrays of ``response`` for B cases of n masses: (work, acc, forces).

    Parameters
    ----------
    linkage : int
        Linkage code (``flexmech.core.layout``).
    n, B : int
        Masses per case, cases in the block.

    Returns
    -------
    work : ndarray, shape (rows, n, B)
        Per-station scratch (slider-crank: the larger of ``coupler.N_WORK`` and
        ``foreshortening.N_WORK`` rows), uninitialised.
    acc : ndarray, shape (rows, B)
        Per-case scratch (slider-crank: the larger of ``coupler.N_ACC`` and
        ``foreshortening.N_ACC`` rows), uninitialised.
    forces : ndarray, shape (B, components)
        Joint forces of the last ``response`` call [N] (slider-crank: ``coupler.N_FORCES``
        = 4 components), uninitialised.
    """
    if linkage == FOUR_BAR_ELASTIC:  # each link's rows, on the first stations of n
        return (
            np.empty((2 * elastic.LINK_WORK, n, B)),
            np.empty((2 * elastic.LINK_ACC + coupler.N_FORCES, B)),
            np.empty((B, elastic.N_FORCES)),
        )
    return (
        np.empty((max(coupler.N_WORK, foreshortening.N_WORK), n, B)),
        np.empty((max(coupler.N_ACC, foreshortening.N_ACC), B)),
        np.empty((B, coupler.N_FORCES)),
    )


@njit(cache=True)
def table_width(linkage):
    """Columns of the linkage's crank-angle tables (``rigid_table``).

    Parameters
    ----------
    linkage : int
        Linkage code (``flexmech.core.layout``).

    Returns
    -------
    int
        The number of crank-angle terms per row (slider-crank: ``coupler.N_RIGID`` = 8).
    """
    if linkage == FOUR_BAR or linkage == FOUR_BAR_ELASTIC:
        return four_bar.N_ELASTIC_RIGID
    return coupler.N_RIGID


@njit(cache=True, _nrt=False)
def rigid_table(linkage, theta0, dtheta, geometry, table):
    """Tabulate the linkage's crank-angle terms on a uniform grid.

    Parameters
    ----------
    linkage : int
        Linkage code.
    theta0, dtheta : float
        First crank angle and spacing [rad].
    geometry : ndarray, shape (g,)
        The linkage's dimensionless geometry (slider-crank: [L2/L3, e/L3]; four-bar: the
        row of ``four_bar.kinematics``, ``G_*``) [1].
    table : ndarray, shape (rows, N_RIGID)
        Output: row k holds the terms at theta0 + k dtheta, in the scaled units of the
        linkage (slider-crank: ``coupler.rigid_terms``).
    """
    if linkage == SLIDER_CRANK:
        coupler.rigid_table(theta0, dtheta, geometry[0], geometry[1], table)
    elif linkage == FOUR_BAR or linkage == FOUR_BAR_ELASTIC:
        four_bar.elastic_rigid_table(theta0, dtheta, geometry, table)
    elif linkage == MATHIEU:
        mathieu.rigid_table(theta0, dtheta, geometry[0], geometry[1], table)


@njit(cache=True, _nrt=False)
def response(linkage, rigid_tables, table_of_case, row, v, vd, p, model, vdd, work, acc, forces):
    """Accelerations of the elastic coordinates, and the joint forces, for a block.

    ``evaluate`` with the damping of ``is_damped``: the one call for callers outside the
    integrators' inner loops. Inside them, a call to this function would cost about 15 ns
    an evaluation more (one case at n = 5, 346 against 282 ns per RK4 step: ``python
    benchmarks/versions.py`` against a copy of ``rk4`` that called it, not kept):
    ``generalized_alpha`` inlines
    ``evaluate``, ``rk4`` writes its branches out.

    Parameters
    ----------
    linkage : int
        Linkage code.
    rigid_tables : ndarray, shape (tables, rows, N_RIGID)
        Crank-angle terms (``rigid_table``), one table per geometry and step [scaled
        units of the linkage].
    table_of_case : ndarray of int64, shape (B,)
        The table of each case (first index of ``rigid_tables``).
    row : int
        The table row at the crank angle of this evaluation.
    v, vd : ndarray, shape (n, B)
        Elastic coordinates [m] and their rates [m/s], cases innermost.
    p : ndarray, shape (B, N_CONSTANTS)
        Constants of each case (``flexmech.core.layout``, ``P_*``; SI units).
    model : int
        The model of the elastic link (slider-crank: ``MODEL_LINEAR``,
        ``MODEL_NONLINEAR`` or ``MODEL_FORESHORTENING`` of ``flexmech.core.layout``).
    vdd : ndarray, shape (n, B)
        Output: accelerations [m/s^2].
    work, acc, forces : ndarray
        From ``scratch``: ``work`` (rows, n, B) and ``acc`` (rows, B) are overwritten,
        and keep what ``moments`` reads; ``forces`` (B, components) is an output: the
        joint forces on the elastic link in its own frame [N].
    """
    evaluate(
        linkage, model, is_damped(linkage, p), rigid_tables, table_of_case, row, v, vd, p,
        vdd, work, acc, forces,
    )  # fmt: skip


# Inlined: a call through a function costs about 15 ns an evaluation (``response``). The
# inlined copy, tried in ``rk4`` (with every kernel below it free of reference counts),
# cost more, about 85 ns an evaluation at n = 5 (an RK4 step 633 against 294 ns, one
# case, ``benchmarks/versions.py`` against that copy), so ``rk4`` writes its branches out
# instead.
@njit(cache=True, inline="always")
def evaluate(
    linkage, model, damped, rigid_tables, table_of_case, row, v, vd, p, vdd, work, acc, forces
):
    """The right-hand side at an integrator's call site: the linkage's kernel, then damping.

    Every linkage follows this array protocol: a block of B cases in lockstep, arrays
    (n, B) with the cases innermost, the constants in rows of ``p``, the crank-angle
    terms in tables. A new linkage adds its branch here and in the functions below.

    Parameters
    ----------
    linkage, model : int
        Linkage and model codes, as ``response``.
    damped : bool
        Whether any case of the block has Rayleigh damping (``is_damped``, once a run).
    rigid_tables, table_of_case, row, v, vd, p, vdd, work, acc, forces : ndarray or int
        As ``response``.

    Notes
    -----
    The linkages' kernels solve the undamped equations, and ``damping`` subtracts the
    Rayleigh term after: it is a transverse force on each mass that the balances see only
    through D_y + (force) = -m w, so it leaves the joint forces alone (``docs/model.md``,
    section 7). Outside the kernels, its code costs an undamped run nothing: inside
    them, never called, it made a one-case RK4 step 3-19 % slower (n = 127 to 5;
    ``python benchmarks/versions.py 3768be6 e09deeb``).
    """
    if coupler_kernels(linkage):
        if model == MODEL_FORESHORTENING:
            foreshortening.response(
                linkage, rigid_tables, table_of_case, row, v, vd, p, vdd, work, acc, forces
            )
        else:
            coupler.coupler_response(
                rigid_tables, table_of_case, row, v, vd, p, model, vdd, work, acc, forces
            )
    elif linkage == FOUR_BAR_ELASTIC:
        elastic.response(rigid_tables, table_of_case, row, v, vd, p, model, vdd, work, acc, forces)
    elif linkage == MATHIEU:
        mathieu.response(rigid_tables, table_of_case, row, v, p, vdd)
    if damped:
        damping(linkage, vd, p, work, acc, vdd)


@njit(cache=True, _nrt=False)
def is_damped(linkage, p):
    """Whether any case (any link) of a block has Rayleigh damping.

    Parameters
    ----------
    linkage : int
        Linkage code (``flexmech.core.layout``).
    p : ndarray, shape (rows, N_CONSTANTS)
        Constants of the block (with an elastic rocker, both links' rows).

    Returns
    -------
    bool
        True where a row has ``P_ALPHA`` or ``P_BETA`` nonzero; False for ``MATHIEU``
        (undamped, its constants' other columns unused).
    """
    if linkage == MATHIEU:
        return False
    for r in range(p.shape[0]):
        if p[r, P_ALPHA] != 0.0 or p[r, P_BETA] != 0.0:
            return True
    return False


@njit(cache=True, _nrt=False)
def damping(linkage, vd, p, work, acc, vdd):
    """Subtract the Rayleigh damping of each elastic link from a block's accelerations.

    Parameters
    ----------
    linkage : int
        Linkage code (``flexmech.core.layout``).
    vd : ndarray, shape (n, B)
        Rates of the elastic coordinates [m/s].
    p : ndarray, shape (rows, N_CONSTANTS)
        Constants of the block (``P_ALPHA`` [1/s], ``P_BETA`` [s] of each link's rows).
    work, acc : ndarray
        The scratch of the ``evaluate`` call that gave ``vdd``: each link's 1/(2l) and
        1/m rows are read, its ``work`` rows 0, 2 and 4 overwritten
        (``coupler.rayleigh_damping``).
    vdd : ndarray, shape (n, B)
        Accelerations [m/s^2], damped in place.
    """
    if coupler_kernels(linkage):
        coupler.rayleigh_damping(vd, p, work, acc, vdd)
    elif linkage == FOUR_BAR_ELASTIC:
        elastic.damping(vd, p, work, acc, vdd)


@njit(cache=True, _nrt=False)
def moments(linkage, work, p, acc, out):
    """Bending moments of a block from the scratch of the last ``response`` call.

    Parameters
    ----------
    linkage : int
        Linkage code (``flexmech.core.layout``).
    work, acc : ndarray, shapes (rows, n, B) and (rows, B)
        The scratch of the last ``response`` call, unchanged since.
    p : ndarray, shape (B, N_CONSTANTS)
        Constants of each case.
    out : ndarray, shape (n, B)
        Output: the bending moments M_i = EI (d2v/dx2)_i [N m], sagging positive.
    """
    if coupler_kernels(linkage):
        coupler.bending_moments(work, p, acc, out)
    elif linkage == FOUR_BAR_ELASTIC:
        elastic.bending_moments(work, p, acc, out)


@njit(cache=True, _nrt=False)
def summarise(linkage, v, forces, p, c, last, summary, moments):
    """Fold one evaluation of case c into its running summary (N_SUMMARY columns).

    Parameters
    ----------
    linkage : int
        Linkage code (``flexmech.core.layout``).
    v : ndarray, shape (n, B)
        Elastic coordinates of the evaluation [m].
    forces : ndarray, shape (B, components)
        Joint forces of the same evaluation [N] (``response``).
    p : ndarray, shape (B, N_CONSTANTS)
        Constants of each case.
    c : int
        The case (column of ``v``, row of ``summary``).
    last : bool
        Whether the evaluation lies in the last revolution (the RMS window).
    summary : ndarray, shape (B, N_SUMMARY)
        The running summary, updated in place (``flexmech.core.layout``, ``S_*``).
    moments : ndarray, shape (n, B)
        Bending moments of the same evaluation [N m] (``moments``).
    """
    if coupler_kernels(linkage):
        coupler.summarise(v, forces, p, c, last, summary, moments)
    elif linkage == FOUR_BAR_ELASTIC:
        elastic.summarise(v, forces, p, c, last, summary, moments)


@njit(cache=True, _nrt=False)
def finish_summary(linkage, summary, c, rms_samples):
    """Close case c's running summary: square roots of the RMS sum and force squares.

    Parameters
    ----------
    linkage : int
        Linkage code (``flexmech.core.layout``).
    summary : ndarray, shape (B, N_SUMMARY)
        The running summary of ``summarise``, finished in place: RMS [m], peak joint
        force magnitudes [N] (with an elastic rocker, its columns too).
    c : int
        The case (row of ``summary``).
    rms_samples : int
        Number of samples summed into the RMS column (>= 1).
    """
    if coupler_kernels(linkage):
        coupler.finish_summary(summary, c, rms_samples)
    elif linkage == FOUR_BAR_ELASTIC:
        elastic.finish_summary(summary, c, rms_samples)


@njit(cache=True)
def histories(linkage, theta, geometry, V, VD, p, model, forces, bending, torque):
    """Joint forces, bending moments and the crank's driving torque along stored histories
    of a block of one geometry.

    Parameters
    ----------
    linkage : int
        Linkage code (``flexmech.core.layout``).
    theta : ndarray, shape (k,)
        Crank angles of the samples [rad].
    geometry : ndarray, shape (g,)
        The dimensionless geometry shared by every case of the block (``rigid_table``) [1].
    V, VD : ndarray, shape (k, n, B)
        Stored elastic coordinates [m] and rates [m/s] at the samples.
    p : ndarray, shape (B, N_CONSTANTS)
        Constants of each case.
    model : int
        The model the histories were integrated with (``response``).
    forces : ndarray, shape (k, components, B)
        Output: joint forces at each sample [N].
    bending : ndarray, shape (k, n, B)
        Output: bending moments at each sample [N m].
    torque : ndarray, shape (k, B)
        Output: the torque that drives the crank at constant omega2 [N m],
        counter-clockwise positive (``docs/model.md``, "The crank's driving torque").

    Notes
    -----
    The crank turns at constant speed, so its own inertia exerts no moment about O2 and
    its balance there is T2 = (r_A x F23)_z: the moment about O2 of the force the crank
    exerts on the coupler at A. Every coupler kernel leaves the crank pin's acceleration
    aA = -omega2^2 r_A in rows 0 and 1 of ``acc``, in the frame of its forces (the chord's),
    so T2 = (aA_y F23_x - aA_x F23_y) / omega2^2 in that frame, whatever the linkage.
    """
    n = V.shape[1]
    B = V.shape[2]
    table = np.empty((1, 1, table_width(linkage)))
    table_of_case = np.zeros(B, dtype=np.int64)
    vdd = np.empty((n, B))
    work, acc, f = scratch(linkage, n, B)
    row = np.int64(0)  # not a literal 0 (Literals, above)
    for k in range(theta.shape[0]):
        rigid_table(linkage, theta[k], 0.0, geometry, table[0])
        response(linkage, table, table_of_case, row, V[k], VD[k], p, model, vdd, work, acc, f)
        forces[k] = f.T
        moments(linkage, work, p, acc, bending[k])
        for c in range(B):
            w2 = p[c, P_OMEGA2] * p[c, P_OMEGA2]
            torque[k, c] = (acc[1, c] * f[c, 0] - acc[0, c] * f[c, 1]) / w2
