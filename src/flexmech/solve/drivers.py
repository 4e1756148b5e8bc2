"""The drivers that run the kernels on one case: arrays in, arrays out.

One driver per integrator, in the table ``METHODS`` (as scipy's ``solve_ivp`` keeps
its methods), each taking the case's constants, geometry and start and returning the
stored states with a status; ``MESSAGES`` says why a status stopped a run. ``run_case``
chooses the step (``settings.resolve_steps``), calls the driver and raises SolverError
for a run that stopped early. Nothing here labels data (that is ``flexmech.io``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..core import eom, layout
from ..core.banded import band_cholesky
from ..core.generalized_alpha import generalized_alpha
from ..core.rk4 import rk4
from ..errors import SolverError
from ..model.lumped import stiffness_per_mass
from ..model.mechanism import Mechanism
from . import budget
from .linkages import check_model, linkage_of
from .settings import (
    NEWTON_TOL,
    Settings,
    generalized_alpha_coefficients,
    least_steps,
    model_code,
    resolve_steps,
)

#: Why a run stopped, by status.
MESSAGES = {
    layout.NONFINITE: "the state became non-finite",
    layout.NEWTON_FAILED: "Newton iterations did not converge",
    layout.DIVERGED: "the deflection grew beyond the coupler length L3",
}

#: Newton iterations allowed per generalized-alpha step.
MAX_NEWTON_ITERATIONS = 50


@dataclass(frozen=True)
class Run:
    """Raw result of one case: the stored states on the sample angles.

    Parameters
    ----------
    theta : ndarray, shape (samples,)
        Crank angle of each sample [rad], from 0 (``sample_angles``).
    V, VD : ndarray, shape (samples, n)
        Deflections [m] and rates [m/s] at the stations (NaN for a failed case).
    steps_per_cycle : int
        Integration steps per revolution [1].
    dt : float
        Time step [s].
    """

    theta: np.ndarray
    V: np.ndarray
    VD: np.ndarray
    steps_per_cycle: int
    dt: float


def midpoint(V: np.ndarray) -> np.ndarray:
    """Deflection at x = L3/2 from station histories: the middle mass for odd n, the mean
    of the two middle masses for even n (as ``flexmech.core.beam.midpoint``).

    Parameters
    ----------
    V : ndarray, shape (..., n)
        Deflections at the n stations, stations last [m].

    Returns
    -------
    ndarray, shape (...)
        The midpoint deflection [m].
    """
    n = V.shape[-1]
    if n % 2:
        return V[..., n // 2]
    return 0.5 * (V[..., n // 2 - 1] + V[..., n // 2])


def case_constants(mech: Mechanism) -> np.ndarray:
    """Kernel constants of one case (``linkages.kernel_constants``).

    Parameters
    ----------
    mech : Mechanism
        The case.

    Returns
    -------
    ndarray, shape (1, N_CONSTANTS), or (2, N_CONSTANTS)
        Its row of constants (``flexmech.core.layout``, ``P_*``; SI units); a four-bar
        with an elastic rocker: the coupler's row, then the rocker's beam's, n3 in its
        ``P_SPLIT`` column (``layout.FOUR_BAR_ELASTIC``). Blocks of B cases repeat each
        row B times (``np.repeat(..., B, axis=0)``).
    """
    return linkage_of(mech).constants(mech.as_dict(), 1)


def rigid_tables(mech: Mechanism, steps: int) -> np.ndarray:
    """One table of crank-angle terms on the half-step grid of RK4, over one revolution.

    Parameters
    ----------
    mech : Mechanism
        The case (its geometry: L2/L3).
    steps : int
        RK4 steps per revolution; the grid is k pi/steps, k = 0 .. 2 steps - 1 [rad].

    Returns
    -------
    ndarray, shape (1, 2 steps, width)
        The table for ``flexmech.core.rk4.rk4`` [scaled units, see
        ``flexmech.core.slider_crank.coupler.rigid_terms``].
    """
    linkage = linkage_of(mech)
    table = np.empty((1, 2 * steps, eom.table_width(linkage.code)))
    eom.rigid_table(linkage.code, 0.0, math.pi / steps, linkage.geometry(mech.as_dict()), table[0])
    return table


def _rk4(mech, settings, p, start_v, start_vd, steps, n_steps, stride, V, VD):
    status, stop_step = np.empty(1, np.int64), np.empty(1, np.int64)
    summary = np.empty((1, layout.N_SUMMARY))
    n = mech.n_coordinates
    if n_steps * n <= budget.PROGRESS_WORK:
        rk4(
            linkage_of(mech).code,
            p,
            rigid_tables(mech, steps),
            np.zeros(1, np.int64),
            model_code(settings.model),
            start_v,
            start_vd,
            steps,
            n_steps,
            stride,
            V,
            VD,
            status,
            stop_step,
            summary,
        )
        return int(status[0]), int(stop_step[0])
    # A long run: in segments of whole samples, with a progress line between them. The
    # kernel starts a segment at row 0 of its table, so segment k gets the view of a
    # table of two revolutions that starts at its own step's row: every step reads the
    # numbers it would read in one call, and the result is the same bit for bit.
    table = rigid_tables(mech, steps)
    doubled = np.concatenate([table, table], axis=1)
    segment = stride * max(1, round(budget.SEGMENT_WORK / (n * stride)))
    progress = budget.Progress(
        f"RK4, {n} masses, {settings.cycles:g} revolutions, {n_steps} steps", n_steps
    )
    done = 0
    try:
        while done < n_steps:
            count = min(segment, n_steps - done)
            row = 2 * (done % steps)
            first = done // stride
            rk4(
                linkage_of(mech).code,
                p,
                doubled[:, row : row + 2 * steps],
                np.zeros(1, np.int64),
                model_code(settings.model),
                V[first].copy(),
                VD[first].copy(),
                steps,
                count,
                stride,
                V[first : first + count // stride + 1],
                VD[first : first + count // stride + 1],
                status,
                stop_step,
                summary,
            )
            if status[0] != layout.OK:
                return int(status[0]), done + int(stop_step[0])
            done += count
            progress.update(done)
    finally:
        progress.close()
    return layout.OK, n_steps


def iteration_matrix(mech: Mechanism, dt: float, coeffs) -> np.ndarray:
    """Band Cholesky factor of the constant Newton matrix of generalized-alpha,
    I + beta' S + gamma' (alpha I + beta_R S), S = (EI/m) T W^-1 T [1/s^2].

    Newton solves x - f(vhat + beta' x, vdhat + gamma' x) = 0 for the acceleration x of
    the step's end, beta' = dt^2 beta (1 - af)/(1 - am), gamma' = dt gamma (1 - af)/(1 - am);
    at rest f = -S v - (alpha I + beta_R S) dv + ..., so the Jacobian is this matrix
    (the crank-angle terms left out are small at steps that resolve the physical band).
    Without damping (alpha = beta_R = 0) it is I + beta' S, the same numbers bit for bit.
    Symmetric positive definite and pentadiagonal.

    Parameters
    ----------
    mech : Mechanism
        The case (coupler, section, material, ``n_masses``, Rayleigh alpha and beta_R).
    dt : float
        Time step [s].
    coeffs : sequence of float, length 4
        alpha_m, alpha_f, gamma, beta [1] (``settings.generalized_alpha_coefficients``).

    Returns
    -------
    ndarray, shape (n, 3)
        Bands of the factor of the dimensionless matrix (``banded.band_cholesky``).

    Raises
    ------
    ParameterError
        If its dense n x n construction would not fit in memory (``budget``).
    """
    am, af, gamma, beta = coeffs
    n = mech.n_coordinates
    budget.require_memory(
        f"the generalized-alpha iteration matrix of n_masses = {n} (dense {n} x {n})",
        budget.dense_bytes(n, budget.ITERATION_MATRICES),
    )
    bp = dt * dt * beta * (1.0 - af) / (1.0 - am)
    # Each link's block on the diagonal (banded as one): the links couple only through
    # the crank-angle terms, which the matrix leaves out.
    S = np.zeros((n, n))
    at = 0
    for beam in mech.link_beams():
        S[at : at + beam.n_masses, at : at + beam.n_masses] = stiffness_per_mass(beam)
        at += beam.n_masses
    if mech.rayleigh_alpha == 0.0 and mech.rayleigh_beta == 0.0:
        return band_cholesky(np.eye(n) + bp * S)
    gp = dt * gamma * (1.0 - af) / (1.0 - am)
    return band_cholesky(
        (1.0 + gp * mech.rayleigh_alpha) * np.eye(n) + (bp + gp * mech.rayleigh_beta) * S
    )


def _generalized_alpha(mech, settings, p, start_v, start_vd, steps, n_steps, stride, V, VD):
    dt = mech.cycle_time / steps
    if n_steps * mech.n_coordinates > budget.PROGRESS_WORK:
        # Its steps carry the time and the acceleration-like state inside the kernel: a run
        # cannot be cut into segments that give the same numbers, so it says it is long.
        budget.notice(
            f"generalized-alpha, {mech.n_coordinates} masses, {n_steps} steps",
            float(n_steps) * mech.n_coordinates,
        )
    coeffs = np.array(generalized_alpha_coefficients(settings.rho_inf))
    status, step = generalized_alpha(
        linkage_of(mech).code,
        p,
        linkage_of(mech).geometry(mech.as_dict()),
        model_code(settings.model),
        start_v,
        start_vd,
        dt,
        n_steps,
        stride,
        V,
        VD,
        coeffs,
        iteration_matrix(mech, dt, coeffs),
        NEWTON_TOL,
        MAX_NEWTON_ITERATIONS,
    )
    return int(status), int(step)


#: The integrators, by name: each driver fills V, VD (samples, n, 1) and returns
#: (status, step reached).
METHODS = {"rk4": _rk4, "generalized-alpha": _generalized_alpha}


def sample_angles(settings: Settings) -> np.ndarray:
    """Crank angles of the stored samples of a run from theta2 = 0, both ends included.

    Parameters
    ----------
    settings : Settings
        Its ``cycles`` and ``samples_per_cycle``.

    Returns
    -------
    ndarray, shape (cycles * samples_per_cycle + 1,)
        0 .. 2 pi cycles, uniformly spaced [rad].
    """
    n_samples = round(settings.cycles * settings.samples_per_cycle)
    return np.linspace(0.0, 2.0 * np.pi * settings.cycles, n_samples + 1)


def failed_run(mech: Mechanism, settings: Settings) -> Run:
    """A Run of NaN, the shape of a completed one: a failed case keeps its place in a grid.

    Parameters
    ----------
    mech : Mechanism
        The case.
    settings : Settings
        How it was to be integrated (samples, and the step it would have taken).

    Returns
    -------
    Run
        ``theta`` of ``sample_angles``, ``V`` and ``VD`` (samples, n) of NaN, and the
        step of ``settings.resolve_steps``.

    Raises
    ------
    ParameterError
        If ``settings.resolve_steps`` refuses the step.
    """
    steps = resolve_steps(mech, settings)
    theta = sample_angles(settings)
    nan = np.full((theta.size, mech.n_coordinates), np.nan)
    return Run(theta=theta, V=nan, VD=nan.copy(), steps_per_cycle=steps, dt=mech.cycle_time / steps)


def check_run(mech: Mechanism, settings: Settings) -> int:
    """Resolve the step of a run after estimating what it costs; refuse what is too much.

    In order, so that nothing large is allocated or solved first: the stored histories
    (samples x n), the work of a lower bound of the step count (``least_steps``, no
    eigenproblem), then the step itself (``resolve_steps``), the work and the memory of
    the run with it (histories, RK4's crank-angle table).

    Parameters
    ----------
    mech : Mechanism
        The case.
    settings : Settings
        How it is integrated.

    Returns
    -------
    int
        Steps per revolution (``resolve_steps``).

    Raises
    ------
    ParameterError
        If the linkage has no kernel of the model (``linkages.check_model``), the step is
        refused, or the run's memory or work is above its limit
        (``budget.require_memory``, ``budget.require_work``).
    """
    check_model(mech, settings.model)
    n = mech.n_coordinates
    samples = round(settings.cycles * settings.samples_per_cycle) + 1
    article = "an RK4" if settings.integrator == "rk4" else f"a {settings.integrator}"
    what = (
        f"{article} run of {n} masses over {settings.cycles:g} revolutions "
        f"({samples} stored samples"
    )
    history = budget.history_bytes(samples, n)
    budget.require_memory(what + ")", history)
    least = least_steps(mech, settings)
    budget.require_work(
        what + f", at least {least} steps per revolution)", settings.cycles * least * n
    )
    steps = resolve_steps(mech, settings)
    what += f", {steps} steps per revolution)"
    budget.require_work(what, settings.cycles * steps * n)
    table = 0.0
    if settings.integrator == "rk4":
        long_run = settings.cycles * steps * n > budget.PROGRESS_WORK
        width = eom.table_width(linkage_of(mech).code)
        table = budget.table_bytes(steps, width, 3 if long_run else 1)
    budget.require_memory(what, history + table)
    return steps


def run_case(mech: Mechanism, settings: Settings, v0=None, vd0=None) -> Run:
    """Integrate one case from theta2 = 0.

    Parameters
    ----------
    mech : Mechanism
        The case.
    settings : Settings
        Integrator, step, samples, model.
    v0, vd0 : array_like, shape (n,), optional
        Start [m, m/s]; default from rest (2.84, 2.85).

    Returns
    -------
    Run
        The stored states on ``sample_angles(settings)``.

    Raises
    ------
    ParameterError
        If the step is refused (``settings.resolve_steps``), or the run's memory or work
        is above its limit (``check_run``).
    SolverError
        If the state became non-finite, Newton failed, or |v| grew beyond L3.

    Notes
    -----
    Memory and work are estimated before anything is allocated (``check_run``); a long
    RK4 run shows a progress line on stderr (``budget.PROGRESS_WORK``).
    """
    steps = check_run(mech, settings)
    stride = steps // settings.samples_per_cycle
    theta = sample_angles(settings)
    n_steps = (theta.size - 1) * stride
    dt = mech.cycle_time / steps
    n = mech.n_coordinates
    V = np.zeros((theta.size, n, 1))
    VD = np.zeros((theta.size, n, 1))
    zero = np.zeros((n, 1))
    start_v = zero if v0 is None else np.asarray(v0, float).reshape(n, 1).copy()
    start_vd = zero if vd0 is None else np.asarray(vd0, float).reshape(n, 1).copy()
    driver = METHODS[settings.integrator]
    status, step = driver(
        mech, settings, case_constants(mech), start_v, start_vd, steps, n_steps, stride, V, VD
    )
    if status != layout.OK:
        angle = math.degrees(mech.omega2 * step * dt)
        raise SolverError(f"{MESSAGES[status]} at crank angle {angle:.2f} degrees", status, angle)
    return Run(theta=theta, V=V[:, :, 0], VD=VD[:, :, 0], steps_per_cycle=steps, dt=dt)


def revolution(
    mech: Mechanism,
    v0: np.ndarray,
    vd0: np.ndarray,
    steps: int,
    model: str = "nonlinear",
    bound: float | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """States after one revolution of RK4 from many starts of one case, in lockstep.

    Parameters
    ----------
    mech : Mechanism
        The case.
    v0, vd0 : ndarray, shape (n, B)
        B starts [m, m/s], stepped together in one kernel call.
    steps : int
        Steps per revolution.
    model : str
        A name of ``settings.MODELS``.
    bound : float, optional
        Overrides the |v| > L3 stop [m].

    Returns
    -------
    v, vd : ndarray, shape (n, B)
        The states one revolution later, at theta2 = 2 pi [m], [m/s].

    Raises
    ------
    ParameterError
        If the mechanism has no kernel of the model (``linkages.check_model``), or the
        work or memory is above the limits of ``budget``.
    SolverError
        If any of the B runs stopped (its status: non-finite, or |v| beyond the bound).
    """
    check_model(mech, model)
    n, B = v0.shape
    what = f"a lockstep RK4 revolution of {B} runs of {n} masses at {steps} steps"
    budget.require_work(what, float(steps) * n * B)
    budget.require_memory(
        what, budget.table_bytes(steps, eom.table_width(linkage_of(mech).code)) + 40.0 * n * B
    )
    p = np.repeat(case_constants(mech), B, axis=0)
    if bound is not None:
        p[:, layout.P_BOUND] = bound
    V, VD = np.zeros((2, n, B)), np.zeros((2, n, B))
    status, stop_step = np.zeros(B, np.int64), np.zeros(B, np.int64)
    summary = np.zeros((B, layout.N_SUMMARY))
    rk4(
        linkage_of(mech).code,
        p,
        rigid_tables(mech, steps),
        np.zeros(B, np.int64),
        model_code(model),
        v0,
        vd0,
        steps,
        steps,
        steps,
        V,
        VD,
        status,
        stop_step,
        summary,
    )
    if np.any(status != layout.OK):
        bad = int(status.max())
        raise SolverError(f"a revolution failed: {MESSAGES[bad]}", bad, float("nan"))
    return V[1], VD[1]


def response(
    mech: Mechanism, theta2: float, v, vd, model: str = "nonlinear"
) -> tuple[np.ndarray, np.ndarray]:
    """The equation of motion of one case at one crank angle, from Python.

    Parameters
    ----------
    mech : Mechanism
        The case.
    theta2 : float
        Crank angle [rad].
    v, vd : array_like, shape (n,)
        Deflections [m] and rates [m/s].
    model : str
        A name of ``settings.MODELS``.

    Returns
    -------
    vdd : ndarray, shape (n,)
        Accelerations [m/s^2].
    forces : ndarray, shape (4,) or (8,)
        F23_x, F23_y, F43_x, F43_y on the coupler in its frame (the chord's, for the
        foreshortening model) [N]; with an elastic rocker then F14_x, F14_y, F34_x, F34_y
        on the rocker in its frame.

    Raises
    ------
    ParameterError
        If the mechanism has no kernel of the model (``linkages.check_model``).
    """
    check_model(mech, model)
    code = linkage_of(mech).code
    table = np.empty((1, 1, eom.table_width(code)))
    eom.rigid_table(code, theta2, 0.0, linkage_of(mech).geometry(mech.as_dict()), table[0])
    v2 = np.ascontiguousarray(np.asarray(v, float)[:, None])
    vd2 = np.ascontiguousarray(np.asarray(vd, float)[:, None])
    vdd = np.zeros((mech.n_coordinates, 1))
    work, acc, forces = eom.scratch(code, mech.n_coordinates, 1)
    eom.response(
        code,
        table,
        np.zeros(1, np.int64),
        0,
        v2,
        vd2,
        case_constants(mech),
        model_code(model),
        vdd,
        work,
        acc,
        forces,
    )
    return vdd[:, 0].copy(), forces[0].copy()


def histories(mech: Mechanism, run: Run, model: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Joint forces, bending moments and the crank's driving torque along a run, from its
    stored states.

    Parameters
    ----------
    mech : Mechanism
        The case.
    run : Run
        Its stored states.
    model : str
        The model the run was integrated with, a name of ``settings.MODELS``.

    Returns
    -------
    forces : ndarray, shape (samples, 4) or (samples, 8)
        F23_x, F23_y, F43_x, F43_y on the coupler in its frame [N]; with an elastic
        rocker then F14_x, F14_y (by the ground at O4), F34_x, F34_y (by the coupler at B)
        on the rocker in its frame.
    moments : ndarray, shape (samples, n)
        Bending moments M_i at the stations [N m], sagging positive (the coupler's, then
        an elastic rocker's).
    torque : ndarray, shape (samples,)
        The torque driving the crank at constant omega2 [N m], counter-clockwise positive.
    """
    components = eom.scratch(linkage_of(mech).code, 1, 1)[2].shape[1]
    forces = np.empty((run.theta.size, components, 1))
    moments = np.empty((*run.V.shape, 1))
    torque = np.empty((run.theta.size, 1))
    eom.histories(
        linkage_of(mech).code,
        run.theta,
        linkage_of(mech).geometry(mech.as_dict()),
        run.V[:, :, None],
        run.VD[:, :, None],
        case_constants(mech),
        model_code(model),
        forces,
        moments,
        torque,
    )
    return forces[:, :, 0], moments[:, :, 0], torque[:, 0]
