"""Time-integration settings, their validation, and the run of one case.

Between the numba kernels (``integrators``) and the labelled dataset (``dataset``):
this module turns a Mechanism and a Settings into arrays of (v, dv) on a uniform
crank-angle grid, refusing steps an integrator cannot take.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from . import integrators
from .lumped import N_RIGID, ONE, P_BOUND, model_constants, rigid_table, stiffness_operator
from .modes import highest_frequency
from .parameters import Mechanism, ParameterError, positive, positive_int

INTEGRATORS = ("rk4", "generalized-alpha")
MODELS = ("nonlinear", "linear")

#: Fewest implicit steps per revolution: one per 10 degrees of crank angle. (An implicit
#: step that does not resolve omega1 is allowed, it damps that mode: a warning says so.)
MIN_STEPS_PER_CYCLE = 36

#: Newton increments are accepted below this fraction of the largest acceleration: about
#: 1e4 times the rounding floor of f, whose bending term is ~ (omega_max/omega_1)^2 larger
#: than the net acceleration it balances.
NEWTON_TOL = 1e-10


class SolverError(RuntimeError):
    """The integration could not be carried to the end (the state or Newton failed)."""

    def __init__(self, message: str, status: int, crank_angle_deg: float):
        super().__init__(message)
        self.status = status
        self.crank_angle_deg = crank_angle_deg


@dataclass(frozen=True)
class Settings:
    """How one case is integrated and sampled.

    - ``cycles``: number of crank revolutions from theta2 = 0 [1], > 0
    - ``integrator``: ``"rk4"`` (explicit, step limited by the highest lumped frequency)
      or ``"generalized-alpha"`` (implicit, Chung & Hulbert 1993)
    - ``steps_per_cycle``: integration steps per crank revolution [1]; ``None`` picks a
      default (RK4: 80 % of its stability limit; generalized-alpha: 4096)
    - ``dt``: step [s], an alternative to ``steps_per_cycle``; rounded down so that the
      samples fall on steps
    - ``samples_per_cycle``: stored samples per revolution [1] (360: one per degree)
    - ``model``: ``"nonlinear"`` (all terms of 2.79) or ``"linear"`` (products with v dropped)
    - ``rho_inf``: spectral radius at infinite step of generalized-alpha [1], in [0, 1]
    """

    cycles: float = 2.0
    integrator: str = "rk4"
    steps_per_cycle: int | None = None
    dt: float | None = None
    samples_per_cycle: int = 360
    model: str = "nonlinear"
    rho_inf: float = 0.9

    def __post_init__(self):
        object.__setattr__(self, "cycles", positive("cycles", self.cycles, "number of revolutions cycles [1]"))
        if self.integrator not in INTEGRATORS:
            raise ParameterError(
                f"integrator = {self.integrator!r} is not allowed: choose one of {', '.join(INTEGRATORS)}"
            )
        if self.model not in MODELS:
            raise ParameterError(f"model = {self.model!r} is not allowed: choose one of {', '.join(MODELS)}")
        if self.steps_per_cycle is not None and self.dt is not None:
            raise ParameterError("steps_per_cycle and dt are both given: give one of them, or neither")
        if self.steps_per_cycle is not None:
            object.__setattr__(
                self,
                "steps_per_cycle",
                positive_int("steps_per_cycle", self.steps_per_cycle, "steps per revolution [1]"),
            )
        if self.dt is not None:
            object.__setattr__(self, "dt", positive("dt", self.dt, "time step dt [s]"))
        object.__setattr__(
            self,
            "samples_per_cycle",
            positive_int("samples_per_cycle", self.samples_per_cycle, "samples per revolution [1]"),
        )
        try:
            rho = float(self.rho_inf)
        except (TypeError, ValueError):
            rho = math.nan
        if not 0.0 <= rho <= 1.0:
            raise ParameterError(f"rho_inf = {self.rho_inf!r} is not allowed: it must lie in [0, 1]")
        object.__setattr__(self, "rho_inf", rho)
        n_samples = self.cycles * self.samples_per_cycle
        if abs(n_samples - round(n_samples)) > 1e-9 * max(1.0, n_samples):
            raise ParameterError(
                f"cycles = {self.cycles!r} is not allowed with samples_per_cycle = {self.samples_per_cycle}: "
                "cycles * samples_per_cycle must be a whole number of samples"
            )

    def as_dict(self) -> dict:
        return asdict(self)


def rk4_step_limit(mech: Mechanism) -> float:
    """Largest stable RK4 step: 2 sqrt(2) / (highest lumped frequency at rest) [s]."""
    return integrators.RK4_STABILITY_BOUND / highest_frequency(mech)


def resolve_steps(mech: Mechanism, settings: Settings) -> int:
    """Steps per revolution actually used: a multiple of samples_per_cycle.

    Raises ParameterError for an RK4 step above its stability limit.
    """
    spc = settings.samples_per_cycle
    T = mech.cycle_time
    if settings.steps_per_cycle is not None:
        wanted = settings.steps_per_cycle
    elif settings.dt is not None:
        wanted = math.ceil(T / settings.dt * (1.0 - 1e-12))
    elif settings.integrator == "rk4":
        wanted = math.ceil(T / (0.8 * rk4_step_limit(mech)))
    else:
        wanted = 4096
    steps = spc * max(1, math.ceil(wanted / spc))
    if settings.integrator == "rk4":
        limit = rk4_step_limit(mech)
        if T / steps > limit:
            need = spc * math.ceil(T / limit / spc)
            raise ParameterError(
                f"RK4 step {T / steps:.4g} s ({steps} steps per revolution) is above its stability "
                f"limit {limit:.4g} s for n_masses = {mech.n_masses}: use at least {need} steps per "
                "revolution, or integrator = 'generalized-alpha'"
            )
    elif steps < MIN_STEPS_PER_CYCLE:
        raise ParameterError(
            f"generalized-alpha with {steps} steps per revolution is not allowed: the crank-angle "
            f"dependent coefficients need at least {MIN_STEPS_PER_CYCLE} steps per revolution"
        )
    return steps


@dataclass(frozen=True)
class Run:
    """Raw result of one case: crank angle [rad], (v, dv) histories and the step used."""

    theta: np.ndarray
    V: np.ndarray
    VD: np.ndarray
    steps_per_cycle: int
    dt: float


def failed_run(mech: Mechanism, settings: Settings) -> Run:
    """A Run of NaN, the shape of a completed one: a failed case keeps its place in a grid."""
    steps = resolve_steps(mech, settings)
    n_samples = round(settings.cycles * settings.samples_per_cycle)
    nan = np.full((n_samples + 1, mech.n_masses), np.nan)
    theta = np.linspace(0.0, 2.0 * np.pi * settings.cycles, n_samples + 1)
    return Run(theta=theta, V=nan, VD=nan.copy(), steps_per_cycle=steps, dt=mech.cycle_time / steps)


def run_case(mech: Mechanism, settings: Settings, v0=None, vd0=None) -> Run:
    """Integrate one case from theta2 = 0: from rest (2.84, 2.85), or from (v0, vd0) [m, m/s]."""
    steps = resolve_steps(mech, settings)
    stride = steps // settings.samples_per_cycle
    n_samples = round(settings.cycles * settings.samples_per_cycle)
    n_steps = n_samples * stride
    dt = mech.cycle_time / steps
    n = mech.n_masses
    p = model_constants(mech)[None, :]
    nonlinear = settings.model == "nonlinear"
    V = np.zeros((n_samples + 1, n, 1))
    VD = np.zeros((n_samples + 1, n, 1))
    zero = np.zeros((n, 1))
    start_v = zero if v0 is None else np.asarray(v0, float).reshape(n, 1).copy()
    start_vd = zero if vd0 is None else np.asarray(vd0, float).reshape(n, 1).copy()
    lam = mech.length_ratio
    if settings.integrator == "rk4":
        status, at = np.empty(1, np.int64), np.empty(1, np.int64)
        summary = np.empty((1, integrators.N_SUMMARY))
        bank = np.empty((1, 2 * steps, N_RIGID))
        rigid_table(0.0, math.pi / steps, lam, bank[0])
        integrators.rk4(p, bank, ONE, nonlinear, start_v, start_vd, steps, n_steps, stride, V, VD, status, at, summary)
        status, at = int(status[0]), int(at[0])
    else:
        coeffs = np.array(integrators.generalized_alpha_coefficients(settings.rho_inf))
        am, af, _, beta = coeffs
        bp = dt * dt * beta * (1.0 - af) / (1.0 - am)
        S = mech.EI / (mech.M3 / n) * stiffness_operator(n, mech.L3 / (2 * n))
        J_chol = integrators.band_cholesky(np.eye(n) + bp * S)
        status, at = integrators.generalized_alpha(
            p, lam, nonlinear, start_v, start_vd, dt, n_steps, stride, V, VD, coeffs, J_chol, NEWTON_TOL, 50
        )
    if status != integrators.OK:
        angle = math.degrees(mech.omega2 * at * dt)
        raise SolverError(f"{integrators.REASONS[status]} at crank angle {angle:.2f} degrees", status, angle)
    V, VD = V[:, :, 0], VD[:, :, 0]
    theta = np.linspace(0.0, 2.0 * np.pi * settings.cycles, n_samples + 1)
    return Run(theta=theta, V=V, VD=VD, steps_per_cycle=steps, dt=dt)


def revolution(mech: Mechanism, v0: np.ndarray, vd0: np.ndarray, steps: int, nonlinear: bool = True,
               bound: float | None = None):
    """States (v, dv) after one revolution of RK4 from the columns (v0, vd0) (n, B) of one
    case, all stepped in lockstep in one kernel call; ``bound`` overrides the |v| > L3 stop."""
    n, B = v0.shape
    p = np.repeat(model_constants(mech)[None, :], B, axis=0)
    if bound is not None:
        p[:, P_BOUND] = bound
    bank = np.empty((1, 2 * steps, N_RIGID))
    rigid_table(0.0, math.pi / steps, mech.length_ratio, bank[0])
    V, VD = np.zeros((2, n, B)), np.zeros((2, n, B))
    status, at = np.zeros(B, np.int64), np.zeros(B, np.int64)
    summary = np.zeros((B, integrators.N_SUMMARY))
    integrators.rk4(p, bank, np.zeros(B, np.int64), nonlinear, v0, vd0, steps, steps, steps, V, VD, status, at, summary)
    if np.any(status != integrators.OK):
        bad = int(status.max())
        raise SolverError(f"a revolution failed: {integrators.REASONS[bad]}", bad, float("nan"))
    return V[1], VD[1]


def warm_up() -> None:
    """Compile (or load from numba's cache) every kernel, on a tiny case of each integrator."""
    from .dataset import case_dataset

    from .sweep import Sweep, run_summary

    mech = Mechanism(n_masses=3)
    for integrator in INTEGRATORS:
        settings = Settings(cycles=0.05, integrator=integrator, samples_per_cycle=20, steps_per_cycle=200)
        case_dataset(mech, settings, run_case(mech, settings))
    run_summary(Sweep("warm-up", axes={"n_masses": [3]}, cycles=0.05), 0, 1)
