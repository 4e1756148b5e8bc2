"""Typed, validated description of the flexible slider-crank mechanism (in-line or offset).

Every field is in SI units, named as in ``docs/conventions.md``. The defaults are the
example mechanism of Çömen (2011), Section 3.3.1 (after Sadler & Sandor 1973).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, fields
from typing import ClassVar

import numpy as np

from ..errors import ParameterError
from .checks import in_open_unit_interval, non_negative, non_negative_int, positive, real

THESIS_EXAMPLE_SOURCE = (
    "Çömen, D. (2011), Dynamic Analysis of Planar Flexible Mechanisms, MSc thesis, "
    "Izmir Institute of Technology, Section 3.3.1 (example mechanism of Sadler & Sandor 1973)"
)


FIELD_DESCRIPTIONS = {
    "L3": "coupler length L3 [m]",
    "length_ratio": "length ratio L2/L3 [1]",
    "offset_ratio": "slider offset ratio e/L3 [1]",
    "mass_ratio": "mass ratio M4/M3 [1]",
    "E": "Young's modulus E [Pa]",
    "rho": "density rho [kg/m^3]",
    "b": "section width b [m]",
    "h": "section height h [m]",
    "omega2": "crank speed omega2 [rad/s]",
    "n_masses": "number of lumped masses n [1]",
    "rayleigh_alpha": "mass-proportional damping alpha [1/s]",
    "rayleigh_beta": "stiffness-proportional damping beta [s]",
}


#: The start of the one-line refusal of what needs an elastic link, for a rigid linkage;
#: the caller ends it with what is missing.
NO_ELASTIC_LINK = (
    "the linkage has no elastic link (n_masses = 0, a rigid coupler, and no elastic rocker), so "
)


@dataclass(frozen=True)
class Mechanism:
    """Slider-crank with a rigid crank and an elastic pin-ended coupler, in-line or offset.

    Every field is checked on construction (``flexmech.model.checks``) and stored as a
    float (``n_masses``: an int). Defaults: the thesis example mechanism, see
    ``THESIS_EXAMPLE_SOURCE``; names, frames and units: ``docs/conventions.md``, Section 6.

    Parameters
    ----------
    L3 : float
        Coupler length [m], > 0.
    length_ratio : float
        Crank to coupler length ratio L2/L3 [1], in (0, 1).
    offset_ratio : float
        Offset e of the slider's line from the crank pivot O, along Y, over L3 [1];
        default 0 (the thesis's in-line linkage). The crank turns through a full
        revolution only if L2/L3 + abs(e/L3) < 1.
    mass_ratio : float
        Slider to coupler mass ratio M4/M3 [1], > 0.
    E : float
        Young's modulus of the coupler [Pa], > 0.
    rho : float
        Density of the coupler [kg/m^3], > 0.
    b : float
        Width of the coupler's rectangular section [m], > 0.
    h : float
        Height of the section, in the plane of bending [m], > 0.
    omega2 : float
        Constant crank speed [rad/s], counter-clockwise, > 0.
    n_masses : int
        Number of equal lumped masses on the coupler [1], >= 1; 0: the coupler is rigid, a
        uniform bar of its section (mass M3, inertia M3 L3^2/12 about its centre), and the
        linkage is the rigid slider-crank, whose state is empty (``docs/model.md``,
        Section 14).
    rayleigh_alpha, rayleigh_beta : float
        Rayleigh damping [1/s], [s], >= 0, default 0 (the thesis is undamped); mode k
        then has damping ratio alpha/(2 omega_k) + beta omega_k/2 (see
        ``with_damping_ratio``).

    Raises
    ------
    ParameterError
        If a field is outside its range (the message names the field and the range), or
        the crank cannot turn through a full revolution (the message names the lengths,
        the rule and the crank angles).
    """

    #: The linkage's name in ``flexmech.solve.linkages.LINKAGES`` (not a field).
    LINKAGE: ClassVar[str] = "slider-crank"

    L3: float = 0.3048
    length_ratio: float = 0.5
    offset_ratio: float = 0.0
    mass_ratio: float = 0.25
    E: float = 6.9e10
    rho: float = 2770.0
    b: float = 0.0254
    h: float = 0.00206
    omega2: float = 50.0
    n_masses: int = 9
    rayleigh_alpha: float = 0.0
    rayleigh_beta: float = 0.0

    def __post_init__(self):
        for f in fields(Mechanism):  # a subclass checks its own fields first
            what = FIELD_DESCRIPTIONS[f.name]
            value = getattr(self, f.name)
            if f.name == "length_ratio":
                checked = in_open_unit_interval(f.name, value, what)
            elif f.name.startswith("rayleigh_"):
                checked = non_negative(f.name, value, what)
            elif f.name == "n_masses":
                checked = self._checked_n_masses(value, what)
            elif f.name == "offset_ratio":
                checked = real(f.name, value, what)
            else:
                checked = positive(f.name, value, what)
            object.__setattr__(self, f.name, checked)
        self._check_geometry()
        self._check_derived()

    def _checked_n_masses(self, value, what: str) -> int:
        """The coupler's number of masses, checked: n >= 1, or 0, a rigid coupler."""
        return non_negative_int("n_masses", value, what)

    def _check_geometry(self) -> None:
        """Refuse a linkage whose crank cannot turn through a full revolution.

        The loop closes as L2 sin theta2 + L3 sin theta3 = e (``docs/conventions.md``): a
        coupler of length L3 reaches the slider's line at every crank angle only if
        L2 + |e| < L3. At L2 + |e| = L3 it stands perpendicular to that line (a toggle:
        theta3 = -90 or +90 degrees, transmission angle 0) at theta2 = 270 degrees (e > 0)
        or 90 degrees (e < 0); beyond, it cannot reach the line over an arc of crank
        angles about that one.
        """
        lam, eps = self.length_ratio, self.offset_ratio
        reach = lam + abs(eps)
        if self.turns_fully(length_ratio=lam, offset_ratio=eps):
            return
        toggle = 270.0 if eps > 0 else 90.0
        lengths = (
            f"L2/L3 = {lam:g} and e/L3 = {eps:g} (L2 + |e| = {reach:g} L3)"
            if eps
            else f"L2/L3 = {lam:g}"
        )
        if reach == 1.0:
            where = (
                "the coupler is perpendicular to the slider's line (a toggle) at crank "
                f"angle {toggle:g} degrees"
            )
        else:
            half = math.degrees(math.acos((1.0 - abs(eps)) / lam))
            where = (
                f"the coupler cannot reach the slider's line for crank angles "
                f"{toggle - half:.4g} to {toggle + half:.4g} degrees"
            )
        raise ParameterError(
            f"the slider-crank with {lengths} cannot turn its crank through a full "
            f"revolution: {where}; it needs L2 + |e| < L3"
        )

    def _check_derived(self) -> None:
        """Refuse fields whose derived quantities overflow or underflow (e.g. rho = 1e-300):
        every quantity the model computes from them must be a finite number > 0."""
        L3, E, rho, b, h = self.L3, self.E, self.rho, self.b, self.h
        n = max(self.n_masses, 1)  # a rigid coupler (n = 0): its section's M3
        spacing = L3 / (2 * n)  # l: half the mass spacing [m]
        derived = {
            "section area A = b h [m^2]": lambda: b * h,
            "second moment of area I = b h^3/12 [m^4]": lambda: b * h**3 / 12.0,
            "bending stiffness EI [N m^2]": lambda: E * (b * h**3 / 12.0),
            "coupler mass M3 = rho b h L3 [kg]": lambda: rho * b * h * L3,
            "slider mass M4 [kg]": lambda: self.mass_ratio * (rho * b * h * L3),
            "crank length L2 [m]": lambda: self.length_ratio * L3,
            "revolution time 2 pi/omega2 [s]": lambda: 2.0 * math.pi / self.omega2,
            "first natural frequency omega1 [rad/s]": lambda: (
                math.pi**2 * math.sqrt(E * (b * h**3 / 12.0) / (rho * b * h * L3**4))
            ),
            # EI/(m l^3), m = M3/n, with a margin of 1e3 for the entries of the lumped
            # operator (up to ~16/l^3): its eigenvalues are the squared lumped frequencies.
            "lumped stiffness scale 1e3 EI n/(M3 l^3) [1/s^2]": lambda: (
                1e3 * E * (b * h**3 / 12.0) / (rho * b * h * L3 / n) / spacing**3
            ),
        }
        for what, compute in derived.items():
            try:
                value = compute()
            except (OverflowError, ZeroDivisionError):
                value = math.nan
            if not (math.isfinite(value) and value > 0.0):
                given = ", ".join(
                    f"{k} = {getattr(self, k):g}" for k in self.field_names() if "rayleigh" not in k
                )
                raise ParameterError(
                    f"the mechanism {given} is not allowed: its {what} comes to {value:g}, "
                    "but it must be a finite number > 0 (give the fields of a physical coupler)"
                )

    @classmethod
    def turns_fully(cls, length_ratio, offset_ratio, **_):
        """Whether the crank turns through a full revolution: L2 + |e| < L3.

        The rule of ``_check_geometry``, for arrays of cases at once (sweeps).

        Parameters
        ----------
        length_ratio, offset_ratio : float or ndarray
            L2/L3 and e/L3 of each case [1].
        **_
            The other fields (ignored).

        Returns
        -------
        bool or ndarray of bool
            True where the crank turns fully.
        """
        return np.asarray(length_ratio) + np.abs(offset_ratio) < 1.0

    @classmethod
    def field_names(cls) -> tuple[str, ...]:
        """The names of the fields, in declaration order (``L3`` .. ``rayleigh_beta``).

        Returns
        -------
        tuple of str
            The field names, as keywords of the constructor.
        """
        return tuple(f.name for f in fields(cls))

    @classmethod
    def describe(cls, name: str) -> str:
        """The field's meaning with its unit, e.g. ``'coupler length L3 [m]'``.

        Parameters
        ----------
        name : str
            A field name (``field_names``).

        Returns
        -------
        str
            Its entry in ``FIELD_DESCRIPTIONS``.

        Raises
        ------
        KeyError
            If ``name`` is not a field.
        """
        return FIELD_DESCRIPTIONS[name]

    def replace(self, **changes) -> Mechanism:
        """A copy with some fields changed, validated as a new mechanism.

        Parameters
        ----------
        **changes
            New values of fields, by name, in the units of the fields.

        Returns
        -------
        Mechanism
            The changed copy.

        Raises
        ------
        ParameterError
            If a name is not a field, or a new value is outside its range.
        """
        unknown = sorted(set(changes) - set(self.field_names()))
        if unknown:
            raise ParameterError(
                f"unknown mechanism parameter {unknown[0]!r}: allowed are "
                f"{', '.join(self.field_names())}"
            )
        return type(self)(**{**asdict(self), **changes})

    def as_dict(self) -> dict:
        """The fields as a dict, name to value (SI units).

        Returns
        -------
        dict
            ``{field: value}`` for every field, in declaration order.
        """
        return asdict(self)

    # Derived quantities -------------------------------------------------------------
    @property
    def L2(self) -> float:
        """Crank length L2 = length_ratio L3 [m]."""
        return self.length_ratio * self.L3

    @property
    def e(self) -> float:
        """Offset of the slider's line e = offset_ratio L3 [m]."""
        return self.offset_ratio * self.L3

    @property
    def A(self) -> float:
        """Section area A = b h [m^2]."""
        return self.b * self.h

    @property
    def I(self) -> float:  # noqa: E743 - the symbol of beam theory
        """Second moment of area I = b h^3/12 about the bending axis [m^4]."""
        return self.b * self.h**3 / 12.0

    @property
    def EI(self) -> float:
        """Bending stiffness EI [N m^2]."""
        return self.E * self.I

    @property
    def M3(self) -> float:
        """Coupler mass M3 = rho A L3 [kg]."""
        return self.rho * self.A * self.L3

    @property
    def M4(self) -> float:
        """Slider mass M4 = mass_ratio M3 [kg]."""
        return self.mass_ratio * self.M3

    @property
    def n_coordinates(self) -> int:
        """Elastic coordinates of the state: the coupler's n lumped deflections."""
        return self.n_masses

    @property
    def link_omega1(self) -> float:
        """First natural frequency at rest of the first elastic link [rad/s]: the coupler's
        ``omega1``; a four-bar's rigid coupler's: its elastic rocker's.

        Raises
        ------
        ParameterError
            For a rigid linkage (no elastic link): it has no natural frequency.
        """
        self.require_elastic_link("it has no natural frequency")
        return self.link_beams()[0].omega1

    def require_elastic_link(self, why: str) -> None:
        """Refuse, in one line, what needs an elastic link, for a rigid linkage.

        Parameters
        ----------
        why : str
            The end of the message: what the linkage lacks without one.

        Raises
        ------
        ParameterError
            If the linkage has no elastic link (``link_beams`` is empty).
        """
        if not self.link_beams():
            raise ParameterError(NO_ELASTIC_LINK + why)

    @property
    def coupler_elastic(self) -> bool:
        """Whether the coupler is an elastic beam (``n_masses`` >= 1), not a rigid bar."""
        return self.n_masses > 0

    @property
    def I3(self) -> float:
        """A rigid coupler's moment of inertia about its centre: a uniform bar's,
        M3 L3^2/12 [kg m^2] (a four-bar's: its ``coupler_inertia_ratio``)."""
        return self.M3 * self.L3**2 / 12.0

    def link_beams(self) -> tuple[Mechanism, ...]:
        """The elastic links as beams, in the order of the state's coordinates: each a
        ``Mechanism`` whose coupler is the link (the slider-crank: itself; none with a
        rigid coupler).

        Returns
        -------
        tuple of Mechanism
            One per elastic link.
        """
        return (self,) if self.coupler_elastic else ()

    @property
    def omega1(self) -> float:
        """First natural frequency of the pinned-pinned coupler at rest, omega1 [rad/s]."""
        return math.pi**2 * math.sqrt(self.EI / (self.rho * self.A * self.L3**4))

    def with_damping_ratio(self, zeta: float) -> Mechanism:
        """A copy with Rayleigh damping of ratio ``zeta`` in the pinned beam's modes 1, 2.

        alpha = 2 zeta w1 w2/(w1 + w2), beta = 2 zeta/(w1 + w2), w2 = 4 w1 (Chopra,
        Dynamics of Structures, sec. 11.4), with w1 = ``link_omega1`` (the coupler's
        ``omega1``; a rigid coupler's elastic rocker's); the fields
        ``rayleigh_alpha`` and ``rayleigh_beta`` given before are replaced.

        Parameters
        ----------
        zeta : float
            Modal damping ratio [1], >= 0.

        Returns
        -------
        Mechanism
            The damped copy.

        Raises
        ------
        ParameterError
            If ``zeta`` is negative or not a finite number.
        """
        zeta = non_negative("damping_ratio", zeta, "modal damping ratio [1]")
        w1, w2 = self.link_omega1, 4.0 * self.link_omega1
        return self.replace(
            rayleigh_alpha=2 * zeta * w1 * w2 / (w1 + w2), rayleigh_beta=2 * zeta / (w1 + w2)
        )

    @property
    def cycle_time(self) -> float:
        """Duration of one crank revolution, 2 pi/omega2 [s]."""
        return 2.0 * math.pi / self.omega2
