"""The linkages the solvers know, and the kernel constants of their cases.

The one table at solver level (``LINKAGES``), as ``flexmech.core.eom`` is at kernel
level: a linkage's name, its kernel code, and the fields of its dimensionless geometry
that the kernels tabulate their crank-angle terms from. Drivers, studies and datasets
reach a linkage through this table and never name it otherwise.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from ..core import layout
from ..errors import ParameterError
from ..model.four_bar import BRANCHES, ROCKER_SECTION
from ..model.mechanism import Mechanism

#: Geometry fields given as text, and the number each stands for in the geometry row.
TEXT_FIELDS = {"branch": BRANCHES}


@dataclass(frozen=True)
class Linkage:
    """One linkage: its name, its code in ``flexmech.core.layout``, its geometry fields.

    Parameters
    ----------
    name : str
        Its name in ``LINKAGES`` (e.g. ``"slider-crank"``).
    code : int
        The code the kernels dispatch on (``flexmech.core.eom``).
    geometry_fields : tuple of str
        The mechanism fields of its dimensionless geometry, in the order of the kernels'
        geometry row (slider-crank: ``("length_ratio", "offset_ratio")``).
    """

    name: str
    code: int
    geometry_fields: tuple[str, ...]

    def geometry_rows(self, columns: Mapping, count: int) -> np.ndarray:
        """The kernels' geometry rows of many cases, from their mechanism fields.

        Parameters
        ----------
        columns : mapping
            The mechanism fields by name, each a scalar or an array of ``count`` values.
        count : int
            Number of cases.

        Returns
        -------
        ndarray of float64, shape (count, g)
            The values of ``geometry_fields`` of each case [1].
        """
        rows = []
        for k in self.geometry_fields:
            col = np.broadcast_to(np.asarray(columns[k]), count)
            if k in TEXT_FIELDS:
                col = np.array([TEXT_FIELDS[k][str(v)] for v in col])
            rows.append(np.asarray(col, dtype=np.float64))
        return np.column_stack(rows)

    def geometry(self, columns: Mapping) -> np.ndarray:
        """The kernels' geometry row of one case, from its mechanism fields.

        Parameters
        ----------
        columns : mapping
            The case's mechanism fields by name (e.g. ``Mechanism.as_dict()``), at least
            ``geometry_fields``; each a scalar.

        Returns
        -------
        ndarray of float64, shape (g,)
            The values of ``geometry_fields`` [1], g = len(geometry_fields).
        """
        return self.geometry_rows(columns, 1)[0]

    #: The mechanism fields the elastic links' lumped beams depend on (their spectra,
    #: hence RK4's step limit): the coupler's.
    beam_fields = ("n_masses", "L3", "E", "rho", "b", "h")
    #: The fields holding each elastic link's number of masses, in the state's order.
    mass_fields = ("n_masses",)

    def constants(self, columns: Mapping, count: int) -> np.ndarray:
        """The kernel constants of many cases, every elastic link's rows.

        Parameters
        ----------
        columns : mapping
            Every field of the linkage's mechanism class, each a scalar or an array of
            ``count`` values (SI units).
        count : int
            Number of cases.

        Returns
        -------
        ndarray, shape (links count, N_CONSTANTS)
            The rows of ``kernel_constants`` (links = len(``mass_fields``)), link-major:
            the coupler's rows of every case, then the next link's (as the kernels take
            a block's).
        """
        return kernel_constants(columns, count)


LINKAGES = {
    "slider-crank": Linkage("slider-crank", layout.SLIDER_CRANK, ("length_ratio", "offset_ratio")),
    # The columns G_* of flexmech.core.four_bar.kinematics, in their order.
    "four-bar": Linkage(
        "four-bar",
        layout.FOUR_BAR,
        ("length_ratio", "ground_ratio", "rocker_ratio", "branch", "rocker_inertia_ratio"),
    ),
}
#: The linkage of ``flexmech.Mechanism``, and of ``flexmech.model.four_bar.FourBar``.
SLIDER_CRANK = LINKAGES["slider-crank"]
FOUR_BAR = LINKAGES["four-bar"]


@dataclass(frozen=True)
class ElasticRockerLinkage(Linkage):
    """The four-bar whose rocker is elastic: its geometry row holds, in the place of the
    rigid rocker's inertia ratio, the lumped rocker's, sum m_j x_j^2/(M4 L4^2) = 1/3 -
    1/(12 n4^2), whose rigid-body condition at B its linearised kernel takes."""

    def geometry_rows(self, columns: Mapping, count: int) -> np.ndarray:
        """As ``Linkage.geometry_rows``, the inertia ratio the lumped rocker's.

        Parameters
        ----------
        columns : mapping
            The mechanism fields by name (``rocker_n_masses`` among them).
        count : int
            Number of cases.

        Returns
        -------
        ndarray of float64, shape (count, g)
            The geometry rows [1].
        """
        rows = super().geometry_rows(columns, count)
        n4 = np.broadcast_to(np.asarray(columns["rocker_n_masses"], float), count)
        rows[:, self.geometry_fields.index("rocker_inertia_ratio")] = 1 / 3 - 1 / (12 * n4**2)
        return rows

    beam_fields = (*Linkage.beam_fields, "rocker_ratio", "rocker_n_masses", *ROCKER_SECTION)
    mass_fields = ("n_masses", "rocker_n_masses")

    def constants(self, columns: Mapping, count: int) -> np.ndarray:
        """As ``Linkage.constants``: the coupler's rows, its ``P_M4`` the rocker's mass
        rho4 b4 h4 L4 (a rigid coupler's, n3 = 0: its mass M3 in ``P_M``, its inertia
        about A, M3 L3^2 (1/4 + coupler_inertia_ratio), in ``P_EI``); then the rocker's
        beam's rows (``FourBar.rocker_beam``), n3 in their ``P_SPLIT`` column
        (``layout.FOUR_BAR_ELASTIC``).

        Parameters
        ----------
        columns : mapping
            Every field of ``FourBar`` (``rocker_n_masses`` >= 1), scalars or arrays of
            ``count`` values; a rocker section field None is the coupler's.
        count : int
            Number of cases.

        Returns
        -------
        ndarray, shape (2 count, N_CONSTANTS)
            The coupler's rows, then the rocker's.
        """
        rocker = rocker_columns(columns, count)
        own = kernel_constants(columns, count)
        own[:, layout.P_M4] = rocker["rho"] * rocker["b"] * rocker["h"] * rocker["L3"]
        beam = kernel_constants(rocker, count)
        beam[:, layout.P_SPLIT] = np.broadcast_to(columns["n_masses"], count)
        return np.vstack([own, beam])


def rocker_columns(columns: Mapping, count: int) -> dict:
    """The fields of an elastic rocker's beam (``FourBar.rocker_beam``) for many cases.

    Parameters
    ----------
    columns : mapping
        Every field of ``FourBar``, scalars or arrays of ``count`` values.
    count : int
        Number of cases.

    Returns
    -------
    dict
        The ``kernel_constants`` fields of the rocker as a coupler: L4 in the place of
        L3, its section (the coupler's where None), n4, the speed and damping; the crank
        and slider fields, which its rows do not use, the ``Mechanism`` defaults'.
    """

    col = {k: np.broadcast_to(np.asarray(v), count) for k, v in columns.items()}
    section = {
        c: np.where(np.equal(col[k], None), col[c], col[k]).astype(float)
        for k, c in ROCKER_SECTION.items()
    }
    return {
        **section,
        "L3": col["rocker_ratio"] * col["L3"],
        "n_masses": col["rocker_n_masses"],
        "omega2": col["omega2"],
        "rayleigh_alpha": col["rayleigh_alpha"],
        "rayleigh_beta": col["rayleigh_beta"],
        "length_ratio": Mechanism.length_ratio,
        "mass_ratio": Mechanism.mass_ratio,
    }


#: The four-bar whose rocker is elastic too (``FourBar.rocker_n_masses`` >= 1): the same
#: linkage and geometry, on kernels of its own (``flexmech.core.four_bar.elastic``).
FOUR_BAR_ELASTIC = ElasticRockerLinkage(
    "four-bar", layout.FOUR_BAR_ELASTIC, FOUR_BAR.geometry_fields
)


def linkage_of(mech) -> Linkage:
    """The row of ``LINKAGES`` of a mechanism (its class's ``LINKAGE``).

    Parameters
    ----------
    mech : Mechanism
        A ``flexmech.Mechanism`` or a subclass (``FourBar``).

    Returns
    -------
    Linkage
        Its name, kernel code and geometry fields (``FOUR_BAR_ELASTIC`` for a four-bar
        with an elastic rocker).
    """
    if getattr(mech, "rocker_elastic", False):
        return FOUR_BAR_ELASTIC
    return LINKAGES[mech.LINKAGE]


def check_model(mech, model: str) -> None:
    """Refuse a model of the coupler that the mechanism has no kernel for.

    Every linkage has the three models of ``settings.MODELS``; the foreshortening model
    shortens the chord of each elastic link (``docs/model.md``, Sections 10, 11 and 15), and
    its kernels take an elastic coupler: ``n_masses`` >= 1.

    Parameters
    ----------
    mech : Mechanism
        The case (for a sweep, its fixed mechanism).
    model : str
        The model's name (``settings.MODELS``).

    Raises
    ------
    ParameterError
        In one line, naming the link and the models allowed.
    """
    if model == "foreshortening" and not mech.coupler_elastic:
        raise ParameterError(
            "model = 'foreshortening' is not allowed with a rigid coupler (n_masses = 0): "
            "choose 'nonlinear' or 'linear' (the foreshortening kernels shorten the chord of "
            "an elastic coupler, and of an elastic rocker beside it)"
        )


def kernel_constants(columns: Mapping, count: int) -> np.ndarray:
    """Rows of kernel constants (layout: ``flexmech.core.layout.P_*``) for many cases at once.

    Parameters
    ----------
    columns : mapping
        Every field of ``flexmech.Mechanism``, each a scalar or an array of ``count``
        values (SI units).
    count : int
        Number of cases.

    Returns
    -------
    ndarray, shape (count, N_CONSTANTS)
        L2 [m], L3 [m], omega2 [rad/s], m = M3/n [kg], M4 [kg], EI [N m^2],
        l = L3/(2n) [m], (h/2)/I [1/m^3], the divergence bound L3 [m], and the Rayleigh
        alpha [1/s], beta [s] of each case, in the columns ``P_*``. A rigid coupler
        (n = 0): its whole mass M3 in ``P_M``, its inertia about A,
        M3 L3^2 (1/4 + coupler_inertia_ratio), in ``P_EI`` (1/12 for the slider-crank's,
        a uniform bar), l = L3/2 (unused).
    """
    col = {k: np.broadcast_to(np.asarray(v), count) for k, v in columns.items()}
    rigid = col["n_masses"] == 0
    n = np.maximum(col["n_masses"], 1).astype(np.int64)
    A = col["b"] * col["h"]
    I = col["b"] * col["h"] ** 3 / 12  # noqa: E741 - the symbol of beam theory
    M3 = col["rho"] * A * col["L3"]
    p = np.empty((count, layout.N_CONSTANTS))
    p[:, layout.P_L2] = col["length_ratio"] * col["L3"]
    p[:, layout.P_L3] = col["L3"]
    p[:, layout.P_OMEGA2] = col["omega2"]
    p[:, layout.P_M] = M3 / n
    p[:, layout.P_M4] = col["mass_ratio"] * M3
    p[:, layout.P_EI] = col["E"] * I
    p[:, layout.P_L] = col["L3"] / (2 * n)
    p[:, layout.P_SIGMA] = 0.5 * col["h"] / I
    p[:, layout.P_BOUND] = col["L3"]
    p[:, layout.P_ALPHA] = col["rayleigh_alpha"]
    p[:, layout.P_BETA] = col["rayleigh_beta"]
    if rigid.any():  # the slider-crank's rigid coupler is a uniform bar
        kappa = 0.25 + np.broadcast_to(columns.get("coupler_inertia_ratio", 1.0 / 12.0), count)
        p[rigid, layout.P_EI] = (kappa * M3 * col["L3"] ** 2)[rigid]
    return p
