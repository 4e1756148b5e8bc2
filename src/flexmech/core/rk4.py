"""Classical fourth-order Runge-Kutta for the elastic coordinates, on blocks of cases.

RK4 marches the second-order system ddv = f(t, v, dv) of a linkage's equation of motion
(``flexmech.core.eom``) from theta2 = 0 with a constant step, for a block of B cases in
lockstep: a common number of steps per revolution, each case its own dt. That is how
sweeps vectorise, and a single case is a block of one. Each case ends with a status
(``flexmech.core.layout``): OK, or NONFINITE / DIVERGED with the step at which its state
stopped being usable, so that a caller can mark it failed while the other cases go on.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from . import eom
from .four_bar import elastic
from .layout import (
    FOUR_BAR_ELASTIC,
    MODEL_FORESHORTENING,
    N_SUMMARY,
    OK,
    P_BOUND,
    P_OMEGA2,
)
from .slider_crank import coupler, foreshortening
from .status import check_state

#: |lambda h| bound of classical RK4 on the imaginary axis: 2 sqrt(2).
RK4_STABILITY_BOUND = 2.0 * math.sqrt(2.0)


@njit(cache=True)
def rk4(
    linkage,
    p,
    rigid_tables,
    table_of_case,
    model,
    v0,
    vd0,
    period_steps,
    n_steps,
    stride,
    V,
    VD,
    status,
    stop_step,
    summary,
):
    """Integrate a block of B cases of n masses in lockstep; store histories or summaries.

    Parameters
    ----------
    linkage : int
        Linkage code (``flexmech.core.layout``).
    p : ndarray, shape (B, N_CONSTANTS)
        Constants of each case.
    rigid_tables : ndarray, shape (tables, >= 2 period_steps, N_RIGID)
        Crank-angle terms on the half-step grid k pi/period_steps, which repeats after
        one revolution (``eom.rigid_table``) [scaled units of the linkage]. Rows 0 to
        2 period_steps - 1 are read: row 2k at the start of step k (mod one revolution),
        row 2k + 1 at its midpoint.
    table_of_case : ndarray of int64, shape (B,)
        The table of each case.
    model : int
        The model of the elastic link (``MODEL_*`` of ``flexmech.core.layout``).
    v0, vd0 : ndarray, shape (n, B)
        State at theta2 = 0: deflections [m] and rates [m/s]; not modified.
    period_steps : int
        Steps per revolution of every case: dt = 2 pi / (omega2 period_steps) [s] each.
    n_steps : int
        Steps to take.
    stride : int
        Store the state every ``stride`` steps.
    V, VD : ndarray, shape (samples, n, B)
        Output histories of (v, dv) [m], [m/s], sample 0 at theta2 = 0, at least
        n_steps // stride + 1 samples; with no rows (shape (0, n, B)) the run is
        summary-only.
    status, stop_step : ndarray of int64, shape (B,)
        Output: each case's status (``OK``, ``NONFINITE``, ``DIVERGED``) and the step it
        stopped at (n_steps if OK). A stopped case is carried on at v = dv = 0, and its
        stored samples after ``stop_step`` are zeros, to be discarded.
    summary : ndarray, shape (B, N_SUMMARY)
        Output of a summary-only run (``flexmech.core.layout``, ``S_*``), sampled at the
        start of every step and at the end: peaks over the run [m], [Pa], [N], the RMS
        over the last revolution [m]; zeros for a run that stores histories.

    Notes
    -----
    A block of one runs the same code as any block, compiled once more with B = 1 a
    constant (``_march``), so that its loops over the cases fold away (``make bench``,
    table "One case"); its right-hand sides take their own loops
    (``coupler.coupler_solve``).
    """
    if v0.shape[1] == 1:
        _march(
            linkage,
            p,
            rigid_tables,
            table_of_case,
            model,
            v0,
            vd0,
            period_steps,
            n_steps,
            stride,
            V,
            VD,
            status,
            stop_step,
            summary,
            1,
        )
    else:
        _march(
            linkage,
            p,
            rigid_tables,
            table_of_case,
            model,
            v0,
            vd0,
            period_steps,
            n_steps,
            stride,
            V,
            VD,
            status,
            stop_step,
            summary,
            v0.shape[1],
        )


# Inlined: ``rk4`` calls it twice, once with a constant block width of one.
@njit(cache=True, inline="always")
def _march(
    linkage,
    p,
    rigid_tables,
    table_of_case,
    model,
    v0,
    vd0,
    period_steps,
    n_steps,
    stride,
    V,
    VD,
    status,
    stop_step,
    summary,
    B,
):
    """The body of ``rk4`` for a block of B cases (B = v0.shape[1])."""
    n = v0.shape[0]
    rows = 2 * period_steps
    work, acc, forces = eom.scratch(linkage, n, B)
    moments = np.empty((n, B))
    # Each case's step and the factors of it that the stages use, divided once a run:
    # h[0] = dt, h[1] = dt/2, h[2] = dt/6, h[3] = dt^2/6.
    h = np.empty((4, B))
    for c in range(B):
        dt = 2.0 * math.pi / (p[c, P_OMEGA2] * period_steps)
        h[0, c] = dt
        h[1, c] = 0.5 * dt
        h[2, c] = dt / 6.0
        h[3, c] = dt * dt / 6.0
        status[c] = OK
        stop_step[c] = n_steps
        for k in range(N_SUMMARY):
            summary[c, k] = 0.0
    v = v0.copy()
    vd = vd0.copy()
    vt = np.empty((n, B))
    vdt = np.empty((n, B))
    k1 = np.empty((n, B))
    k2 = np.empty((n, B))
    k3 = np.empty((n, B))
    k4 = np.empty((n, B))
    store = V.shape[0] > 0
    damped = eom.is_damped(linkage, p)
    if store:
        V[0] = v
        VD[0] = vd
    last_from = n_steps - period_steps
    for step in range(n_steps):
        row = (2 * step) % rows
        if eom.coupler_kernels(linkage):  # linkage dispatch: see eom.evaluate
            if model == MODEL_FORESHORTENING:
                foreshortening.response(
                    linkage, rigid_tables, table_of_case, row, v, vd, p, k1, work, acc, forces
                )
            else:
                coupler.coupler_response(
                    rigid_tables, table_of_case, row, v, vd, p, model, k1, work, acc, forces
                )
        elif linkage == FOUR_BAR_ELASTIC:  # linkage dispatch
            elastic.response(
                rigid_tables, table_of_case, row, v, vd, p, model, k1, work, acc, forces
            )
        if damped:
            eom.damping(linkage, vd, p, work, acc, k1)
        if not store:  # histories carry everything; the summary is for summary-only runs
            eom.moments(linkage, work, p, acc, moments)
            for c in range(B):
                if status[c] == OK:
                    eom.summarise(linkage, v, forces, p, c, step >= last_from, summary, moments)
        for i in range(n):
            for c in range(B):
                vt[i, c] = v[i, c] + h[1, c] * vd[i, c]
                vdt[i, c] = vd[i, c] + h[1, c] * k1[i, c]
        if eom.coupler_kernels(linkage):  # linkage dispatch: see eom.evaluate
            if model == MODEL_FORESHORTENING:
                foreshortening.response(
                    linkage, rigid_tables, table_of_case, row + 1, vt, vdt, p, k2, work, acc, forces
                )
            else:
                coupler.coupler_response(
                    rigid_tables, table_of_case, row + 1, vt, vdt, p, model, k2, work, acc, forces
                )
        elif linkage == FOUR_BAR_ELASTIC:  # linkage dispatch
            elastic.response(
                rigid_tables, table_of_case, row + 1, vt, vdt, p, model, k2, work, acc, forces
            )
        if damped:
            eom.damping(linkage, vdt, p, work, acc, k2)
        for i in range(n):
            for c in range(B):
                h2 = h[1, c]
                vt[i, c] = v[i, c] + h2 * (vd[i, c] + h2 * k1[i, c])
                vdt[i, c] = vd[i, c] + h2 * k2[i, c]
        if eom.coupler_kernels(linkage):  # linkage dispatch: see eom.evaluate
            if model == MODEL_FORESHORTENING:
                foreshortening.response(
                    linkage, rigid_tables, table_of_case, row + 1, vt, vdt, p, k3, work, acc, forces
                )
            else:
                coupler.coupler_response(
                    rigid_tables, table_of_case, row + 1, vt, vdt, p, model, k3, work, acc, forces
                )
        elif linkage == FOUR_BAR_ELASTIC:  # linkage dispatch
            elastic.response(
                rigid_tables, table_of_case, row + 1, vt, vdt, p, model, k3, work, acc, forces
            )
        if damped:
            eom.damping(linkage, vdt, p, work, acc, k3)
        for i in range(n):
            for c in range(B):
                vt[i, c] = v[i, c] + h[0, c] * (vd[i, c] + h[1, c] * k2[i, c])
                vdt[i, c] = vd[i, c] + h[0, c] * k3[i, c]
        if eom.coupler_kernels(linkage):  # linkage dispatch: see eom.evaluate
            if model == MODEL_FORESHORTENING:
                foreshortening.response(
                    linkage,
                    rigid_tables,
                    table_of_case,
                    (row + 2) % rows,
                    vt,
                    vdt,
                    p,
                    k4,
                    work,
                    acc,
                    forces,
                )
            else:
                coupler.coupler_response(
                    rigid_tables,
                    table_of_case,
                    (row + 2) % rows,
                    vt,
                    vdt,
                    p,
                    model,
                    k4,
                    work,
                    acc,
                    forces,
                )
        elif linkage == FOUR_BAR_ELASTIC:  # linkage dispatch
            elastic.response(
                rigid_tables,
                table_of_case,
                (row + 2) % rows,
                vt,
                vdt,
                p,
                model,
                k4,
                work,
                acc,
                forces,
            )
        if damped:
            eom.damping(linkage, vdt, p, work, acc, k4)
        for i in range(n):
            for c in range(B):
                # Position stage velocities are vd + c h k_prev, so the position update
                # collapses to v + h vd + h^2/6 (k1 + k2 + k3).
                v[i, c] += h[0, c] * vd[i, c] + h[3, c] * (k1[i, c] + k2[i, c] + k3[i, c])
                vd[i, c] += h[2, c] * (k1[i, c] + 2.0 * k2[i, c] + 2.0 * k3[i, c] + k4[i, c])
        for c in range(B):
            if status[c] == OK:
                state = check_state(v, vd, c, p[c, P_BOUND])
                if state != OK:
                    status[c] = state
                    stop_step[c] = step + 1
            if status[c] != OK:  # a stopped case rests at zero; its results are discarded
                for i in range(n):
                    v[i, c] = 0.0
                    vd[i, c] = 0.0
        if store and (step + 1) % stride == 0:
            V[(step + 1) // stride] = v
            VD[(step + 1) // stride] = vd
    if not store:
        if eom.coupler_kernels(linkage):  # linkage dispatch: see eom.evaluate
            if model == MODEL_FORESHORTENING:
                foreshortening.response(
                    linkage,
                    rigid_tables,
                    table_of_case,
                    (2 * n_steps) % rows,
                    v,
                    vd,
                    p,
                    k1,
                    work,
                    acc,
                    forces,
                )
            else:
                coupler.coupler_response(
                    rigid_tables,
                    table_of_case,
                    (2 * n_steps) % rows,
                    v,
                    vd,
                    p,
                    model,
                    k1,
                    work,
                    acc,
                    forces,
                )
        elif linkage == FOUR_BAR_ELASTIC:  # linkage dispatch
            elastic.response(
                rigid_tables,
                table_of_case,
                (2 * n_steps) % rows,
                v,
                vd,
                p,
                model,
                k1,
                work,
                acc,
                forces,
            )
        if damped:
            eom.damping(linkage, vd, p, work, acc, k1)
        eom.moments(linkage, work, p, acc, moments)
        for c in range(B):
            if status[c] == OK:
                # np.bool_(False), not a literal False (``eom``, Literals).
                eom.summarise(linkage, v, forces, p, c, np.bool_(False), summary, moments)
            eom.finish_summary(linkage, summary, c, max(1, min(period_steps, n_steps)))


@njit(cache=True, parallel=True)
def rk4_blocks(
    linkage,
    p,
    rigid_tables,
    table_of_case,
    block_start,
    block_steps,
    model,
    n,
    cycles,
    status,
    stop_step,
    summary,
):
    """Summary-only RK4 over many blocks in parallel (prange), no Python per case.

    Parameters
    ----------
    linkage : int
        Linkage code.
    p : ndarray, shape (links cases, N_CONSTANTS)
        Constants of every case, blocks contiguous, each block's as ``rk4`` takes them:
        with one row per case, the cases' rows; with an elastic rocker (two rows a case),
        block b's coupler rows, then its rocker rows, at rows 2 block_start[b] to
        2 block_start[b + 1].
    rigid_tables : ndarray, shape (tables, >= 2 max(block_steps), N_RIGID)
        As in ``rk4``: each case's table on the half-step grid of its block's step.
    table_of_case : ndarray of int64, shape (cases,)
        The table of each case.
    block_start : ndarray of int64, shape (blocks + 1,)
        Block b holds the cases block_start[b]:block_start[b + 1].
    block_steps : ndarray of int64, shape (blocks,)
        Steps per revolution of each block.
    model : int
        The model of the elastic link (``MODEL_*`` of ``flexmech.core.layout``).
    n : int
        Elastic coordinates of every case (with an elastic rocker n3 + n4, n3 the same
        in every case).
    cycles : float
        Revolutions from rest [1]; each block takes round(cycles * block_steps[b]) steps.
    status, stop_step : ndarray of int64, shape (cases,)
        Output per case, as in ``rk4``.
    summary : ndarray, shape (cases, N_SUMMARY)
        Output per case, as in ``rk4`` (``flexmech.core.layout``, ``S_*``).
    """
    links = p.shape[0] // table_of_case.shape[0]
    for b in prange(block_start.shape[0] - 1):
        lo = block_start[b]
        hi = block_start[b + 1]
        B = hi - lo
        zero = np.zeros((n, B))
        none = np.empty((0, n, B))
        steps = block_steps[b]
        rk4(
            linkage,
            p[links * lo : links * hi],
            rigid_tables,
            table_of_case[lo:hi],
            model,
            zero,
            zero,
            steps,
            round(cycles * steps),
            np.int64(1),  # the stride; not a literal 1 (``eom``, Literals)
            none,
            none,
            status[lo:hi],
            stop_step[lo:hi],
            summary[lo:hi],
        )
