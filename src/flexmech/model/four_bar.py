"""Typed, validated description of a four-bar with an elastic coupler and a rigid rocker.

Frames and names: ``docs/conventions.md``, Section 2 (the four-bar); the equations:
``docs/model.md``, Section 11. Lengths are given as ratios to the coupler length L3, as
the slider-crank's crank is (``length_ratio``): ground L1 (O2 to O4), rocker L4 (O4 to B).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from ..errors import ParameterError
from .checks import non_negative_int, positive
from .mechanism import FIELD_DESCRIPTIONS, Mechanism

#: The meaning and unit of each field the four-bar adds to ``Mechanism``'s.
FOUR_BAR_FIELDS = {
    "ground_ratio": "ground to coupler length ratio L1/L3 [1]",
    "rocker_ratio": "rocker to coupler length ratio L4/L3 [1]",
    "branch": "assembly branch, open or crossed",
    "rocker_inertia_ratio": "rocker inertia about O4 over M4 L4^2, I4/(M4 L4^2) [1]",
    "rocker_n_masses": "lumped masses of an elastic rocker, 0 for a rigid one [1]",
    "rocker_E": "Young's modulus of an elastic rocker [Pa] (None: the coupler's)",
    "rocker_rho": "density of an elastic rocker [kg/m^3] (None: the coupler's)",
    "rocker_b": "section width of an elastic rocker [m] (None: the coupler's)",
    "rocker_h": "section height of an elastic rocker [m] (None: the coupler's)",
    "coupler_inertia_ratio": "a rigid coupler's inertia about its centre over M3 L3^2 [1]",
}

#: The elastic rocker's section and material fields, and the coupler's they default to.
ROCKER_SECTION = {"rocker_E": "E", "rocker_rho": "rho", "rocker_b": "b", "rocker_h": "h"}

#: The assembly branches and their sign in ``flexmech.core.four_bar.kinematics``.
BRANCHES = {"open": 1.0, "crossed": -1.0}

#: Source of the defaults: a crank-rocker with the thesis's coupler, the rocker a uniform
#: bar (I4 = M4 L4^2/3) of the thesis slider's mass ratio.
FOUR_BAR_SOURCE = (
    "flexmech's own example: the coupler, speed and mass ratio of Çömen (2011), Section "
    "3.3.1, with crank L2 = 0.3 L3, ground L1 = 1.2 L3 and a uniform-bar rocker L4 = 0.9 L3 "
    "(a crank-rocker; peak midpoint deflection 3.7 mm, as the thesis example's 3.9 mm)"
)


def grashof_class(L1: float, L2: float, L3: float, L4: float) -> str:
    """The four-bar's class by Grashof's rule, s + l against p + q.

    Parameters
    ----------
    L1, L2, L3, L4 : float
        Ground, crank, coupler and rocker lengths [m].

    Returns
    -------
    str
        ``"crank-rocker"`` (Grashof, the crank shortest), ``"double-crank"`` (Grashof,
        the ground shortest), ``"double-rocker"`` (Grashof, the coupler or the rocker
        shortest), ``"change-point"`` (s + l = p + q) or ``"triple-rocker"``
        (non-Grashof, s + l > p + q).
    """
    lengths = sorted((L1, L2, L3, L4))
    excess = (lengths[0] + lengths[3]) - (lengths[1] + lengths[2])
    if abs(excess) <= 1e-12 * lengths[3]:
        return "change-point"
    if excess > 0:
        return "triple-rocker"
    shortest = min(L1, L2, L3, L4)
    if L2 == shortest:
        return "crank-rocker"
    if L1 == shortest:
        return "double-crank"
    return "double-rocker"


#: Within this of cos theta2 = -1 or 1, a linkage whose lengths were given as rounded
#: ratios is taken to reach its toggle.
TOGGLE_TOL = 1e-12


def _reach_cosines(L1, L2, L3, L4):
    """cos theta2 where d = |O4 - A| equals L3 + L4 and |L3 - L4| (arrays allowed)."""
    c_far = (L1 * L1 + L2 * L2 - (L3 + L4) ** 2) / (2.0 * L1 * L2)
    c_near = (L1 * L1 + L2 * L2 - (L3 - L4) ** 2) / (2.0 * L1 * L2)
    return c_far, c_near


def _turns(c_far, c_near):
    """The rule itself: d stays clear of L3 + L4 and of |L3 - L4| at every crank angle."""
    return (c_far <= -1.0 - TOGGLE_TOL) & (c_near >= 1.0 + TOGGLE_TOL)


def full_rotation_problem(L1: float, L2: float, L3: float, L4: float) -> str | None:
    """Why the crank cannot turn through a full revolution, or None if it can.

    The distance d from A to O4 runs over [|L1 - L2|, L1 + L2] as the crank turns
    (d^2 = L1^2 + L2^2 - 2 L1 L2 cos theta2); the loop closes where |L3 - L4| <= d <=
    L3 + L4, and at either end the coupler and the rocker are in line (transmission angle
    180 or 0 degrees: a toggle). The crank turns fully iff L1 + L2 < L3 + L4 and
    |L1 - L2| > |L3 - L4| (Grashof's crank-rockers and double-cranks).

    Parameters
    ----------
    L1, L2, L3, L4 : float
        Ground, crank, coupler and rocker lengths [m], each > 0.

    Returns
    -------
    str or None
        The toggle's crank angle, or the arc of crank angles where the loop cannot close.
    """
    c_far, c_near = _reach_cosines(L1, L2, L3, L4)
    if _turns(c_far, c_near):
        return None
    tol = TOGGLE_TOL
    if c_far >= 1.0 - tol or c_near <= -1.0 + tol or c_far >= c_near:
        return "it cannot be assembled at any crank angle"
    reach = "the coupler and the rocker cannot reach each other for crank angles"
    if c_far > -1.0 - tol:  # d reaches L3 + L4 about theta2 = 180 degrees
        if c_far < -1.0 + tol:
            return "the coupler and the rocker are in line (a toggle) at crank angle 180 degrees"
        edge = math.degrees(math.acos(c_far))
        return f"{reach} {edge:.4g} to {360.0 - edge:.4g} degrees"
    # Else d falls to |L3 - L4| about theta2 = 0.
    if c_near > 1.0 - tol:
        return "the coupler and the rocker are folded (a toggle) at crank angle 0 degrees"
    edge = math.degrees(math.acos(c_near))
    return f"{reach} {-edge:.4g} to {edge:.4g} degrees"


@dataclass(frozen=True)
class FourBar(Mechanism):
    """Four-bar O2 A B O4 with a rigid crank, an elastic pin-ended coupler, a rigid rocker.

    The coupler, its material and section, the crank, the speed, the masses and damping are
    the fields of ``Mechanism`` (``mass_ratio`` is the rocker's mass over M3); the fields
    below add the ground, the rocker and the assembly branch. ``offset_ratio`` is the
    slider-crank's and must stay 0. Defaults: ``FOUR_BAR_SOURCE``.

    Parameters
    ----------
    length_ratio : float
        Crank to coupler length ratio L2/L3 [1], default 0.3.
    ground_ratio : float
        Ground length over the coupler's, L1/L3 [1], > 0 (O2 to O4 along X).
    rocker_ratio : float
        Rocker length over the coupler's, L4/L3 [1], > 0.
    branch : str
        ``"open"`` (B to the left of the line from A to O4) or ``"crossed"``.
    rocker_inertia_ratio : float
        I4/(M4 L4^2) [1], > 0: the rigid rocker's moment of inertia about O4 over that of
        its mass at B; 1/3 (default) is a uniform bar, 1 a point mass at B.
    rocker_n_masses : int
        0 (default): the rocker is rigid, of mass ``mass_ratio`` M3 and inertia I4. n4 >= 1:
        the rocker is an elastic pinned-pinned beam of n4 lumped masses, modelled as the
        coupler (``docs/model.md``, Section 13), of the section and material below; its
        mass is then rho4 b4 h4 L4, and ``mass_ratio`` and ``rocker_inertia_ratio`` are
        not used.
    rocker_E, rocker_rho, rocker_b, rocker_h : float or None
        The elastic rocker's Young's modulus [Pa], density [kg/m^3], section width and
        height [m], each > 0; None (default): the coupler's ``E``, ``rho``, ``b``, ``h``.
    n_masses : int
        The coupler's lumped masses, as ``Mechanism``'s (default 9); 0: the coupler is
        rigid, a bar of mass M3 = rho b h L3 (its section's) with its centre at mid-chord
        and the inertia below (``docs/model.md``, Section 14); with a rigid rocker too, the
        linkage is the rigid four-bar, whose state is empty (its run gives the joint forces
        and the torque of its kinematics).
    coupler_inertia_ratio : float
        A rigid coupler's moment of inertia about its centre over M3 L3^2 [1], > 0; 1/12
        (default) is a uniform bar. Not used by an elastic coupler.

    Raises
    ------
    ParameterError
        If a field is outside its range, or the crank cannot turn through a full
        revolution (the message names the lengths, the Grashof class and the crank angles).
    """

    LINKAGE: ClassVar[str] = "four-bar"

    length_ratio: float = 0.3
    ground_ratio: float = 1.2
    rocker_ratio: float = 0.9
    branch: str = "open"
    rocker_inertia_ratio: float = 1.0 / 3.0
    rocker_n_masses: int = 0
    rocker_E: float | None = None
    rocker_rho: float | None = None
    rocker_b: float | None = None
    rocker_h: float | None = None
    coupler_inertia_ratio: float = 1.0 / 12.0

    def __post_init__(self):
        ratios = ("ground_ratio", "rocker_ratio", "rocker_inertia_ratio", "coupler_inertia_ratio")
        for name in ratios:
            value = positive(name, getattr(self, name), FOUR_BAR_FIELDS[name])
            object.__setattr__(self, name, value)
        n4 = non_negative_int(
            "rocker_n_masses", self.rocker_n_masses, FOUR_BAR_FIELDS["rocker_n_masses"]
        )
        object.__setattr__(self, "rocker_n_masses", n4)
        for name in ROCKER_SECTION:
            value = getattr(self, name)
            if value is not None:
                object.__setattr__(self, name, positive(name, value, FOUR_BAR_FIELDS[name]))
        if self.branch not in BRANCHES:
            raise ParameterError(
                f"branch = {self.branch!r} is not allowed: the assembly branch is "
                f"{' or '.join(repr(b) for b in BRANCHES)}"
            )
        if self.offset_ratio != 0:
            raise ParameterError(
                f"offset_ratio = {self.offset_ratio:g} is not allowed for a four-bar: the "
                "offset is the slider-crank's (the four-bar's ground is ground_ratio)"
            )
        super().__post_init__()

    def _checked_n_masses(self, value, what: str) -> int:
        """As ``Mechanism``'s, and 0, a rigid coupler (with a rigid rocker too: the rigid
        four-bar, ``docs/model.md``, Section 14)."""
        return non_negative_int("n_masses", value, what)

    @classmethod
    def turns_fully(cls, length_ratio, ground_ratio, rocker_ratio, **_):
        """Whether the crank turns through a full revolution (``full_rotation_problem``
        finds no problem), for arrays of cases at once (sweeps).

        Parameters
        ----------
        length_ratio, ground_ratio, rocker_ratio : float or ndarray
            L2/L3, L1/L3, L4/L3 of each case [1].
        **_
            The other fields (ignored).

        Returns
        -------
        bool or ndarray of bool
            True where the crank turns fully.
        """
        return _turns(
            *_reach_cosines(
                np.asarray(ground_ratio, float), np.asarray(length_ratio, float), 1.0, rocker_ratio
            )
        )

    def _check_geometry(self) -> None:
        L1, L2, L3, L4 = self.lengths
        problem = full_rotation_problem(L1, L2, L3, L4)
        if problem is None:
            return
        raise ParameterError(
            f"the four-bar with L1/L3 = {self.ground_ratio:g}, L2/L3 = {self.length_ratio:g}, "
            f"L4/L3 = {self.rocker_ratio:g} (a {grashof_class(L1, L2, L3, L4)}) cannot turn "
            f"its crank through a full revolution: {problem}; it needs L1 + L2 < L3 + L4 "
            "and |L1 - L2| > |L3 - L4| (a Grashof crank-rocker or double-crank)"
        )

    @classmethod
    def describe(cls, name: str) -> str:
        """The field's meaning with its unit (``FOUR_BAR_FIELDS``, else ``Mechanism``'s).

        Parameters
        ----------
        name : str
            A field name.

        Returns
        -------
        str
            Its description.
        """
        return FOUR_BAR_FIELDS.get(name) or FIELD_DESCRIPTIONS[name]

    @property
    def lengths(self) -> tuple[float, float, float, float]:
        """(L1, L2, L3, L4) [m]: ground, crank, coupler, rocker."""
        return (self.ground_ratio * self.L3, self.L2, self.L3, self.rocker_ratio * self.L3)

    @property
    def grashof(self) -> str:
        """The class by Grashof's rule (``grashof_class``)."""
        return grashof_class(*self.lengths)

    @property
    def I4(self) -> float:
        """The rigid rocker's moment of inertia about O4, rocker_inertia_ratio M4 L4^2
        [kg m^2]; an elastic rocker's, sum m_j x_j^2 = M4 L4^2 (1/3 - 1/(12 n4^2))."""
        if self.rocker_elastic:
            return self.M4 * self.lengths[3] ** 2 * (1 / 3 - 1 / (12 * self.rocker_n_masses**2))
        return self.rocker_inertia_ratio * self.M4 * self.lengths[3] ** 2

    @property
    def I3(self) -> float:
        """A rigid coupler's moment of inertia about its centre, coupler_inertia_ratio
        M3 L3^2 [kg m^2]."""
        return self.coupler_inertia_ratio * self.M3 * self.L3**2

    @property
    def rocker_elastic(self) -> bool:
        """Whether the rocker is an elastic beam (``rocker_n_masses`` >= 1)."""
        return self.rocker_n_masses > 0

    @property
    def M4(self) -> float:
        """The rocker's mass [kg]: mass_ratio M3, or an elastic rocker's rho4 b4 h4 L4."""
        if self.rocker_elastic:
            beam = self.rocker_beam()
            return beam.M3
        return self.mass_ratio * self.M3

    def rocker_beam(self) -> Mechanism:
        """An elastic rocker as a beam: a ``Mechanism`` whose coupler is the rocker (its
        length L4 in the place of L3, its section, material and n4), the speed and damping
        this four-bar's; only its beam's quantities (EI, M3, n_masses, omega1, the lumped
        operators) mean anything.

        Raises
        ------
        ParameterError
            If the rocker is rigid.
        """
        if not self.rocker_elastic:
            raise ParameterError("rocker_n_masses = 0: the rocker is rigid, it has no beam")
        section = {
            k: getattr(self, c) if getattr(self, k) is None else getattr(self, k)
            for k, c in ROCKER_SECTION.items()
        }
        return Mechanism(
            L3=self.lengths[3],
            E=section["rocker_E"],
            rho=section["rocker_rho"],
            b=section["rocker_b"],
            h=section["rocker_h"],
            n_masses=self.rocker_n_masses,
            omega2=self.omega2,
            rayleigh_alpha=self.rayleigh_alpha,
            rayleigh_beta=self.rayleigh_beta,
        )

    def link_beams(self) -> tuple[Mechanism, ...]:
        """The elastic links as beams: the coupler (this four-bar, its rocker rigid), and
        an elastic rocker's ``rocker_beam``; none for the rigid four-bar.

        Returns
        -------
        tuple of Mechanism
            One per elastic link, in the order of the state's coordinates.
        """
        if not self.rocker_elastic:
            return (self,) if self.coupler_elastic else ()
        if not self.coupler_elastic:
            return (self.rocker_beam(),)
        return self.replace(rocker_n_masses=0), self.rocker_beam()

    @property
    def n_coordinates(self) -> int:
        """Elastic coordinates of the state: the coupler's n, and an elastic rocker's n4."""
        return self.n_masses + self.rocker_n_masses
