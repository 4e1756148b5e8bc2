"""The equations of motion the integrators step, by linkage: the one table at kernel level.

The integrators (``rk4``, ``generalized_alpha``) never name a linkage: they call these
functions with the linkage's code (``flexmech.core.layout``), and each function branches
to the linkage's own module. A new linkage adds its module (as ``slider_crank``) and one
branch to each function here; nothing else of ``core`` changes. The branch is taken on
an integer that is the same for a whole run, so it costs nothing measurable.

Every linkage follows the same array protocol, described in ``response``.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from .layout import SLIDER_CRANK
from .slider_crank import coupler


@njit(cache=True)
def scratch(linkage, n, B):
    """Scratch arrays of ``response`` for B cases of n masses: (work, acc, forces).

    Parameters
    ----------
    linkage : int
        Linkage code.
    n, B : int
        Masses per case, cases in the block.

    Returns
    -------
    work : ndarray, shape (rows, n, B)
    acc : ndarray, shape (rows, B)
    forces : ndarray, shape (B, joint force components)
    """
    # One linkage so far: its shapes. A second adds a branch returning its own.
    return (
        np.empty((coupler.N_WORK, n, B)),
        np.empty((coupler.N_ACC, B)),
        np.empty((B, coupler.N_FORCES)),
    )


@njit(cache=True)
def table_width(linkage):
    """Columns of the linkage's crank-angle tables (``rigid_table``)."""
    return coupler.N_RIGID


@njit(cache=True)
def rigid_table(linkage, theta0, dtheta, geometry, table):
    """Tabulate the linkage's crank-angle terms on a uniform grid.

    Parameters
    ----------
    linkage : int
        Linkage code.
    theta0, dtheta : float
        First crank angle and spacing [rad].
    geometry : ndarray, shape (g,)
        The linkage's dimensionless geometry (slider-crank: [L2/L3]).
    table : ndarray, shape (rows, N_RIGID)
        Output.
    """
    if linkage == SLIDER_CRANK:
        coupler.rigid_table(theta0, dtheta, geometry[0], table)


@njit(cache=True)
def response(
    linkage, rigid_tables, table_of_case, row, v, vd, p, nonlinear, vdd, work, acc, forces
):
    """Accelerations of the elastic coordinates, and the joint forces, for a block.

    Parameters
    ----------
    linkage : int
        Linkage code.
    rigid_tables : ndarray, shape (tables, rows, N_RIGID)
        Crank-angle terms (``rigid_table``), one table per geometry and step.
    table_of_case : ndarray of int64, shape (B,)
        The table of each case.
    row : int
        The table row at the crank angle of this evaluation.
    v, vd : ndarray, shape (n, B)
        Elastic coordinates [m] and their rates [m/s], cases innermost.
    p : ndarray, shape (B, N_CONSTANTS)
        Constants of each case.
    nonlinear : bool
        All terms, or the variant linearised in v.
    vdd : ndarray, shape (n, B)
        Output: accelerations [m/s^2].
    work, acc, forces : ndarray
        From ``scratch``; ``forces`` (B, components) is an output [N].
    """
    if linkage == SLIDER_CRANK:
        coupler.coupler_response(
            rigid_tables, table_of_case, row, v, vd, p, nonlinear, vdd, work, acc, forces
        )


@njit(cache=True)
def moments(linkage, work, p, acc, out):
    """Bending moments (n, B) [N m] from the scratch of the last ``response`` call."""
    if linkage == SLIDER_CRANK:
        coupler.bending_moments(work, p, acc, out)


@njit(cache=True)
def summarise(linkage, v, forces, p, c, last, summary, moments):
    """Fold one evaluation of case c into its running summary (N_SUMMARY columns)."""
    if linkage == SLIDER_CRANK:
        coupler.summarise(v, forces, p, c, last, summary, moments)


@njit(cache=True)
def finish_summary(linkage, summary, c, rms_samples):
    """Close case c's running summary: square roots of the RMS sum and force squares."""
    if linkage == SLIDER_CRANK:
        coupler.finish_summary(summary, c, rms_samples)


@njit(cache=True)
def histories(linkage, theta, geometry, V, VD, p, nonlinear, forces, moments):
    """Joint forces (k, components, B) [N] and moments (k, n, B) [N m] along histories.

    ``theta`` (k,) the crank angles [rad]; V, VD (k, n, B) the stored states of a block
    of one geometry (``rigid_table``).
    """
    if linkage == SLIDER_CRANK:
        coupler.response_histories(theta, geometry[0], V, VD, p, nonlinear, forces, moments)
