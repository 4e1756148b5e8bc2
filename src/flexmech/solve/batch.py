"""Summary measures of many cases in one kernel call: lockstep blocks, run in parallel.

Cases that share n and a step per revolution are grouped into blocks of ``BLOCK``
stepped in lockstep (cases innermost); the blocks run in parallel (``rk4_blocks``,
prange). The crank-angle tables are built once per (geometry, step) present and shared
by the cases that have them, so a case's result depends on that case alone: not on
the cases it shares a block with, nor on how a sweep is chunked.
"""

from __future__ import annotations

import math

import numpy as np

from ..core import eom, layout
from ..core.rk4 import rk4_blocks
from .linkages import SLIDER_CRANK, Linkage

#: Cases stepped in lockstep by one kernel block.
BLOCK = 64


def summaries(
    p: np.ndarray,
    n: np.ndarray,
    geometry: np.ndarray,
    steps: np.ndarray,
    model: int,
    cycles: float,
    linkage: Linkage = SLIDER_CRANK,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Run many cases from rest, summary only.

    Parameters
    ----------
    p : ndarray, shape (links cases, N_CONSTANTS)
        Kernel constants (``Linkage.constants``): each case's row, or with an elastic
        rocker every case's coupler row, then every case's rocker row.
    n : ndarray of int, shape (cases,) or (cases, links)
        Masses of each case, or of each of its elastic links (the coupler's first).
    geometry : ndarray, shape (cases, g)
        The linkage's dimensionless geometry of each case (``Linkage.geometry_rows``) [1].
    steps : ndarray of int, shape (cases,)
        RK4 steps per revolution of each case (below its stability limit: not checked
        here).
    model : int
        The model's code (``settings.model_code``).
    cycles : float
        Revolutions from rest [1].
    linkage : Linkage
        The linkage of every case (``linkages.LINKAGES``; default the slider-crank).

    Returns
    -------
    status, stop_step : ndarray of int64, shape (cases,)
        Status of each case (``flexmech.core.layout``: OK, NONFINITE, DIVERGED) and the
        step it stopped at (round(cycles * steps) if OK).
    summary : ndarray, shape (cases, N_SUMMARY)
        Summary measures (``flexmech.core.layout``, ``S_*``): peak and RMS midpoint
        deflection [m], peak bending stress [Pa] and its 1-based station, peak joint
        forces at A and B [N] (an elastic rocker's measures too); for a case that
        stopped, those up to its stop only.
    """
    code = linkage.code
    count = steps.shape[0]
    n = np.asarray(n, np.int64).reshape(count, -1)
    p = p.reshape(-1, count, p.shape[-1])  # (links, cases, N_CONSTANTS)
    status = np.zeros(count, np.int64)
    stop_step = np.zeros(count, np.int64)
    summary = np.zeros((count, layout.N_SUMMARY))
    keys, table_of_case = np.unique(
        np.column_stack([geometry, steps.astype(float)]), axis=0, return_inverse=True
    )
    table_of_case = table_of_case.ravel().astype(np.int64)
    tables = np.zeros((len(keys), 2 * int(steps.max()), eom.table_width(code)))
    for t, key in enumerate(keys):
        steps_t = int(key[-1])
        eom.rigid_table(
            code, 0.0, math.pi / key[-1], np.ascontiguousarray(key[:-1]), tables[t, : 2 * steps_t]
        )
    # A block shares its links' n (the kernels split the state by it) and its step.
    groups = np.column_stack([n, steps])
    for key in np.unique(groups, axis=0):
        idx = np.flatnonzero((groups == key).all(axis=1))
        starts = np.r_[np.arange(0, idx.size, BLOCK), idx.size].astype(np.int64)
        block_steps = np.full(starts.size - 1, key[-1], np.int64)
        # Each block's rows as rk4 takes them: its coupler rows, then its next link's.
        rows = np.concatenate(
            [p[:, idx[a:b]].reshape(-1, p.shape[-1]) for a, b in zip(starts, starts[1:])]
        )
        s_status = np.zeros(idx.size, np.int64)
        s_stop = np.zeros(idx.size, np.int64)
        s_summary = np.zeros((idx.size, layout.N_SUMMARY))
        rk4_blocks(
            code,
            rows,
            tables,
            table_of_case[idx],
            starts,
            block_steps,
            model,
            int(key[:-1].sum()),
            float(cycles),
            s_status,
            s_stop,
            s_summary,
        )
        status[idx] = s_status
        stop_step[idx] = s_stop
        summary[idx] = s_summary
    return status, stop_step, summary
