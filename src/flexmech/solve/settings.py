"""How a case is integrated: the settings, their validation and the step they resolve to.

Arrays in, arrays out: nothing here labels data. The step limits come from the lumped
model's highest frequency at rest (``flexmech.model.lumped.highest_frequency``).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

from ..core.rk4 import RK4_STABILITY_BOUND
from ..errors import ParameterError
from ..model.checks import positive, positive_int
from ..model.lumped import highest_frequency
from ..model.mechanism import Mechanism

INTEGRATORS = ("rk4", "generalized-alpha")
MODELS = ("nonlinear", "linear")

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
        ``"nonlinear"`` (all terms of 2.79) or ``"linear"`` (products with v dropped).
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
            rho = float(self.rho_inf)
        except (TypeError, ValueError):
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

    def as_dict(self) -> dict:
        """The fields as a dict, name to value (the keywords of the constructor).

        Returns
        -------
        dict
            ``{field: value}`` for every field, in declaration order.
        """
        return asdict(self)


def rk4_step_limit(mech: Mechanism) -> float:
    """Largest stable RK4 step: 2 sqrt(2) / (highest lumped frequency at rest) [s].

    Parameters
    ----------
    mech : Mechanism
        The case (its coupler and ``n_masses`` set the highest frequency).

    Returns
    -------
    float
        The step limit [s].
    """
    return RK4_STABILITY_BOUND / highest_frequency(mech)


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
                f"limit {limit:.4g} s for n_masses = {mech.n_masses}: use at least {need} steps "
                "per "
                "revolution, or integrator = 'generalized-alpha'"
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
