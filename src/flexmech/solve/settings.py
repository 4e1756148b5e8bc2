"""How a case is integrated: the settings, their validation and the step they resolve to.

Arrays in, arrays out: nothing here labels data. The RK4 step limit comes from the lumped
model's spectrum at rest (``flexmech.model.lumped``), with its Rayleigh damping.
"""

from __future__ import annotations

import functools
import math
from dataclasses import asdict, dataclass

import numpy as np

from ..core import layout
from ..core.rk4 import RK4_STABILITY_BOUND
from ..errors import ParameterError
from ..model.checks import positive, positive_int, real
from ..model.lumped import highest_frequency, lumped_frequencies
from ..model.mechanism import Mechanism
from . import budget

INTEGRATORS = ("rk4", "generalized-alpha")
MODELS = ("nonlinear", "linear", "foreshortening")

#: The kernels' code of each model (``flexmech.core.layout``, ``MODEL_*``).
MODEL_CODES = {
    "linear": layout.MODEL_LINEAR,
    "nonlinear": layout.MODEL_NONLINEAR,
    "foreshortening": layout.MODEL_FORESHORTENING,
}

#: Fewest implicit steps per revolution: one per 10 degrees of crank angle. (An implicit
#: step that does not resolve omega1 is allowed, it damps that mode: a warning says so.)
MIN_STEPS_PER_CYCLE = 36

#: Newton increments are accepted below this fraction of the largest acceleration: about
#: 1e4 times the rounding floor of f, whose bending term is ~ (omega_max/omega_1)^2 larger
#: than the net acceleration it balances.
NEWTON_TOL = 1e-10


@dataclass(frozen=True)
class Settings:
    """How one case is integrated and sampled.

    Every field is checked on construction; the step itself is resolved against a
    mechanism by ``resolve_steps``. Defaults and units: ``docs/conventions.md``,
    Section 6.

    Parameters
    ----------
    cycles : float
        Number of crank revolutions from theta2 = 0 [1], > 0; cycles *
        samples_per_cycle must be a whole number.
    integrator : str
        ``"rk4"`` (explicit, step limited by the highest lumped frequency) or
        ``"generalized-alpha"`` (implicit, Chung & Hulbert 1993).
    steps_per_cycle : int or None
        Integration steps per crank revolution [1]; ``None`` picks a default (RK4: 80 %
        of its stability limit; generalized-alpha: 4096). Rounded up to a multiple of
        ``samples_per_cycle``.
    dt : float or None
        Step [s], an alternative to ``steps_per_cycle`` (not both); rounded down so that
        the samples fall on steps.
    samples_per_cycle : int
        Stored samples per revolution [1] (360: one per degree).
    model : str
        ``"nonlinear"`` (all terms of 2.79), ``"linear"`` (products with v dropped) or
        ``"foreshortening"`` (the chord between the pins shortens as the coupler bends:
        ``docs/model.md``, "Foreshortening").
    rho_inf : float
        Spectral radius at infinite step of generalized-alpha [1], in [0, 1].

    Raises
    ------
    ParameterError
        If a field is outside its range, both ``steps_per_cycle`` and ``dt`` are
        given, or cycles * samples_per_cycle is not a whole number.
    """

    cycles: float = 2.0
    integrator: str = "rk4"
    steps_per_cycle: int | None = None
    dt: float | None = None
    samples_per_cycle: int = 360
    model: str = "nonlinear"
    rho_inf: float = 0.9

    def __post_init__(self):
        object.__setattr__(
            self, "cycles", positive("cycles", self.cycles, "number of revolutions cycles [1]")
        )
        if self.integrator not in INTEGRATORS:
            raise ParameterError(
                f"integrator = {self.integrator!r} is not allowed: choose one of "
                f"{', '.join(INTEGRATORS)}"
            )
        if self.model not in MODELS:
            raise ParameterError(
                f"model = {self.model!r} is not allowed: choose one of {', '.join(MODELS)}"
            )
        if self.steps_per_cycle is not None and self.dt is not None:
            raise ParameterError(
                "steps_per_cycle and dt are both given: give one of them, or neither"
            )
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
            rho = real("rho_inf", self.rho_inf, "spectral radius rho_inf [1]")
        except ParameterError:
            rho = math.nan
        if not 0.0 <= rho <= 1.0:
            raise ParameterError(
                f"rho_inf = {self.rho_inf!r} is not allowed: it must lie in [0, 1]"
            )
        object.__setattr__(self, "rho_inf", rho)
        n_samples = self.cycles * self.samples_per_cycle
        if abs(n_samples - round(n_samples)) > 1e-9 * max(1.0, n_samples):
            raise ParameterError(
                f"cycles = {self.cycles!r} is not allowed with samples_per_cycle = "
                f"{self.samples_per_cycle}: "
                "cycles * samples_per_cycle must be a whole number of samples"
            )
        if round(n_samples) < 1:
            raise ParameterError(
                f"cycles = {self.cycles!r} is not allowed with samples_per_cycle = "
                f"{self.samples_per_cycle}: the run must hold at least one sample after the start"
            )

    def as_dict(self) -> dict:
        """The fields as a dict, name to value (the keywords of the constructor).

        Returns
        -------
        dict
            ``{field: value}`` for every field, in declaration order.
        """
        return asdict(self)


def model_code(model: str) -> int:
    """The kernels' code of a model (``MODEL_CODES``).

    Parameters
    ----------
    model : str
        A name of ``MODELS``.

    Returns
    -------
    int
        ``MODEL_LINEAR``, ``MODEL_NONLINEAR`` or ``MODEL_FORESHORTENING`` of
        ``flexmech.core.layout``.

    Raises
    ------
    ParameterError
        For a name not in ``MODELS``.
    """
    if model not in MODEL_CODES:
        raise ParameterError(f"model = {model!r} is not allowed: choose one of {', '.join(MODELS)}")
    return MODEL_CODES[model]


#: Largest |z| at which a ray from 0 into the left half-plane leaves the stability region
#: {|R(z)| <= 1} of RK4, R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24: 2.9602 where
#: cos(arg z) = -0.141 (2 sqrt 2 on the imaginary axis, 2.7853 on the real axis); every
#: such ray leaves the region once (``tests/test_verdicts.py``).
RK4_LARGEST_RADIUS = 2.9603


def rk4_exit_radius(x) -> np.ndarray:
    """Where each ray z = r e^(i phi), cos phi = x, leaves RK4's stability region.

    On the ray, |R(z)|^2 - 1 = r Q(r) with Q(r) = 2x + 2x^2 r + (4/3) x^3 r^2
    + (2/3) x^4 r^3 + (4x^3 - x)/12 r^4 + (6x^2 - 1)/72 r^5 + x/72 r^6 + r^7/576 (the
    products d^j conj(d)^l, d = e^(i phi), have real parts T_|j-l|(x), Chebyshev
    polynomials); for -1 <= x < 0, Q < 0 near r = 0, Q(4) > 0, and Q changes sign once:
    the radius is found by bisection on [0, 4].

    Parameters
    ----------
    x : array_like
        cos(arg z) of each ray [1], in [-1, 0).

    Returns
    -------
    ndarray
        The radius r* of each ray [1]: |R(z)| <= 1 on the ray for |z| <= r*.
    """
    x = np.asarray(x, float)

    def _q(r):
        return 2 * x + r * (
            2 * x**2
            + r
            * (
                4 / 3 * x**3
                + r
                * (
                    2 / 3 * x**4
                    + r * ((4 * x**3 - x) / 12 + r * ((6 * x**2 - 1) / 72 + r * (x / 72 + r / 576)))
                )
            )
        )

    lo, hi = np.zeros_like(x), np.full_like(x, 4.0)
    for _ in range(64):
        mid = 0.5 * (lo + hi)
        out = _q(mid) > 0
        hi = np.where(out, mid, hi)
        lo = np.where(out, lo, mid)
    return lo


def damped_rk4_limit(omega, alpha: float, beta: float) -> float:
    """Largest stable RK4 step for the modes ddq + (alpha + beta w^2) dq + w^2 q = 0.

    Each mode's eigenvalues are lambda = -zeta w +- i w sqrt(1 - zeta^2) (|lambda| = w)
    for zeta = alpha/(2w) + beta w/2 < 1, else real, the larger in modulus
    -w (zeta + sqrt(zeta^2 - 1)); RK4 multiplies that mode by R(lambda h) a step, so the
    limit is the least over the modes of ``rk4_exit_radius``(cos arg lambda)/|lambda|.

    Parameters
    ----------
    omega : array_like
        The undamped frequencies w of the modes [rad/s], > 0.
    alpha, beta : float
        Rayleigh damping [1/s], [s], >= 0.

    Returns
    -------
    float
        The step limit [s] (``inf`` for no modes).
    """
    w = np.asarray(omega, float)
    zeta = alpha / (2 * w) + beta * w / 2
    under = zeta < 1
    # w (zeta + sqrt(zeta^2 - 1)) without the overflow of zeta^2.
    over = w * zeta * (1 + np.sqrt(np.maximum(0.0, 1 - 1 / np.maximum(zeta, 1) ** 2)))
    modulus = np.where(under, w, over)
    x = np.where(under, -zeta, -1.0)
    return float(np.min(rk4_exit_radius(x) / modulus, initial=np.inf))


def highest_frequency_bound(mech: Mechanism) -> float:
    """A lower bound of the highest lumped frequency at rest, without the spectrum [rad/s].

    The Rayleigh quotient of S = (EI/m) T W^-1 T at the alternating vector x_i = (-1)^i:
    T x = (2/l) x (every row, ends included; 4/(2l) for a single mass), so
    omega_n^2 >= (EI/m) (4/l^3) (4/3 + (n - 2)/2)/n (exact for n = 1; 2 % low at n = 9).

    Parameters
    ----------
    mech : Mechanism
        The coupler's length, section, material and ``n_masses``.

    Returns
    -------
    float
        The bound [rad/s], <= ``flexmech.model.lumped.highest_frequency``.
    """
    n = mech.n_masses
    l = mech.L3 / (2 * n)  # noqa: E741 - the half spacing of docs/model.md
    weights = 1.0 if n == 1 else 4.0 / 3.0 + (n - 2) / 2.0
    return math.sqrt(mech.EI / (mech.M3 / n) * 4.0 / l**3 * weights / n)


def rk4_step_limit_bound(mech: Mechanism) -> float:
    """An upper bound of ``rk4_step_limit``, without the spectrum [s].

    Parameters
    ----------
    mech : Mechanism
        The case.

    Returns
    -------
    float
        2 sqrt(2) / ``highest_frequency_bound`` [s]: the limit is never above the undamped
        one, 2 sqrt(2) / omega_n; with an elastic rocker, the smaller of its elastic
        links'.
    """
    links = mech.link_beams()
    if links != (mech,):  # the linkage's elastic links, each a beam of its own; none: inf
        return min((rk4_step_limit_bound(link) for link in links), default=math.inf)
    return RK4_STABILITY_BOUND / highest_frequency_bound(mech)


def _masses(mech: Mechanism) -> str:
    """The elastic links' masses, for a message: "n_masses = 9", or each link's."""
    links = mech.link_beams()
    if links == (mech,):
        return f"n_masses = {mech.n_masses}"
    return "the elastic links' masses " + " and ".join(str(b.n_masses) for b in links)


@functools.lru_cache(maxsize=256)
def rk4_step_limit(mech: Mechanism) -> float:
    """Largest stable RK4 step of the lumped coupler at rest, with its Rayleigh damping
    (with an elastic rocker: the smaller of its links').

    Undamped: 2 sqrt(2) / (highest lumped frequency), the bound of RK4 on the imaginary
    axis. Damped: the smaller of that and ``damped_rk4_limit`` over every lumped
    frequency (the damped modes lie in the left half-plane, where the region's edge is
    2.62 to 2.96 from 0, and a strongly damped mode's real eigenvalue, about -beta w^2,
    may set the limit; light damping is given no larger step than none). Cached by
    mechanism.

    Parameters
    ----------
    mech : Mechanism
        The case (its coupler, ``n_masses`` and damping).

    Returns
    -------
    float
        The step limit [s].

    Raises
    ------
    ParameterError
        If the dense eigenproblem of the spectrum would not fit in memory
        (``budget.require_memory``), or the damping leaves RK4 no stable step.
    """
    links = mech.link_beams()
    if links != (mech,):  # the highest frequency of all the elastic links; none: inf
        return min((rk4_step_limit(link) for link in links), default=math.inf)
    n = mech.n_masses
    budget.require_memory(
        f"the lumped spectrum of n_masses = {n} (a dense {n} x {n} eigenproblem)",
        budget.dense_bytes(n, budget.SPECTRUM_MATRICES),
    )
    undamped = RK4_STABILITY_BOUND / highest_frequency(mech)
    if mech.rayleigh_alpha == 0.0 and mech.rayleigh_beta == 0.0:
        return undamped
    # Never above the undamped limit: light damping widens the region a little (to 2.96
    # against 2 sqrt 2), but the crank-angle terms, left out at rest, move the spectrum
    # by more than that gain; strong damping's own limit is the smaller.
    limit = min(
        undamped,
        damped_rk4_limit(lumped_frequencies(mech), mech.rayleigh_alpha, mech.rayleigh_beta),
    )
    if not 0.0 < limit < math.inf:
        raise ParameterError(
            f"rayleigh_alpha = {mech.rayleigh_alpha!r}, rayleigh_beta = {mech.rayleigh_beta!r} "
            "leave RK4 no stable step: use integrator = 'generalized-alpha'"
        )
    return limit


def _check_countable(T: float, settings: Settings, limit: float) -> None:
    """Refuse steps beyond counting (a subnormal dt, a crank at 1e-300 rad/s) before
    math.ceil meets an infinite count (an OverflowError)."""
    ratios = [T / settings.dt] if settings.dt is not None else []
    ratios += [T / limit] if settings.integrator == "rk4" else []
    if not all(math.isfinite(r) for r in ratios):
        raise ParameterError(
            f"a revolution of {T:.4g} s needs more steps than can be counted (dt = "
            f"{settings.dt!r}, RK4 step limit {limit:.4g} s): give a larger dt or crank speed"
        )


def least_steps(mech: Mechanism, settings: Settings) -> int:
    """A lower bound of ``resolve_steps``, without the spectrum: to refuse a run too long
    before its eigenproblem is solved.

    Parameters
    ----------
    mech : Mechanism
        The case.
    settings : Settings
        How it is integrated.

    Returns
    -------
    int
        Steps per revolution [1]: ``resolve_steps``'s own for a given step count or
        ``dt`` (when it accepts it), at most it for the RK4 default.
    """
    spc = settings.samples_per_cycle
    T = mech.cycle_time
    _check_countable(T, settings, rk4_step_limit_bound(mech))
    if settings.steps_per_cycle is not None:
        wanted = settings.steps_per_cycle
    elif settings.dt is not None:
        wanted = math.ceil(T / settings.dt * (1.0 - 1e-12))
    elif settings.integrator == "rk4":
        wanted = math.ceil(T / (0.8 * rk4_step_limit_bound(mech)))
    else:
        wanted = 4096
    return spc * max(1, math.ceil(wanted / spc))


def resolve_steps(mech: Mechanism, settings: Settings) -> int:
    """Steps per revolution actually used: a multiple of samples_per_cycle.

    The wanted count (``steps_per_cycle``, or one revolution over ``dt``, or the
    integrator's default) is rounded up to a multiple of ``samples_per_cycle``.

    Parameters
    ----------
    mech : Mechanism
        The case.
    settings : Settings
        How it is integrated.

    Returns
    -------
    int
        Steps per crank revolution [1]; the step is ``mech.cycle_time`` / steps [s].

    Raises
    ------
    ParameterError
        For an RK4 step above its stability limit (the message gives the least step
        count allowed), or fewer than ``MIN_STEPS_PER_CYCLE`` generalized-alpha steps.
    """
    spc = settings.samples_per_cycle
    T = mech.cycle_time
    limit = rk4_step_limit(mech) if settings.integrator == "rk4" else math.nan
    _check_countable(T, settings, limit)
    if settings.steps_per_cycle is not None:
        wanted = settings.steps_per_cycle
    elif settings.dt is not None:
        wanted = math.ceil(T / settings.dt * (1.0 - 1e-12))
    elif settings.integrator == "rk4":
        wanted = math.ceil(T / (0.8 * limit))
    else:
        wanted = 4096
    steps = spc * max(1, math.ceil(wanted / spc))
    if settings.integrator == "rk4":
        if T / steps > limit:
            need = spc * math.ceil(T / limit / spc)
            damped = mech.rayleigh_alpha != 0.0 or mech.rayleigh_beta != 0.0
            raise ParameterError(
                f"RK4 step {T / steps:.4g} s ({steps} steps per revolution) is above its stability "
                f"limit {limit:.4g} s for {_masses(mech)}"
                f"{' with its Rayleigh damping' if damped else ''}: use at least {need} steps "
                "per revolution, or integrator = 'generalized-alpha'"
            )
    elif steps < MIN_STEPS_PER_CYCLE:
        raise ParameterError(
            f"generalized-alpha with {steps} steps per revolution is not allowed: the crank-angle "
            f"dependent coefficients need at least {MIN_STEPS_PER_CYCLE} steps per revolution"
        )
    return steps


def generalized_alpha_coefficients(rho_inf: float) -> tuple[float, float, float, float]:
    """alpha_m, alpha_f, gamma, beta of Chung & Hulbert (1993) for spectral radius rho_inf.

    Parameters
    ----------
    rho_inf : float
        Spectral radius at infinite step [1], in [0, 1] (1: the trapezoidal rule).

    Returns
    -------
    alpha_m, alpha_f, gamma, beta : float
        alpha_m = (2 rho_inf - 1)/(rho_inf + 1), alpha_f = rho_inf/(rho_inf + 1),
        gamma = 1/2 + alpha_f - alpha_m, beta = (gamma + 1/2)^2 / 4 [1]
        (``docs/model.md``, Section 5).
    """
    am = (2.0 * rho_inf - 1.0) / (rho_inf + 1.0)
    af = rho_inf / (rho_inf + 1.0)
    gamma = 0.5 + af - am
    beta = 0.25 * (gamma + 0.5) ** 2
    return am, af, gamma, beta
