"""The labelled, self-describing dataset of one case (the data contract of docs/conventions.md)."""

from __future__ import annotations

import numpy as np
import xarray as xr

from ..core.layout import FOUR_BAR_ELASTIC, OK
from ..errors import ParameterError, SolverError
from ..model import LINKAGE_CLASSES, linkage_class
from ..model.four_bar import FOUR_BAR_SOURCE
from ..model.lumped import stations
from ..model.mechanism import THESIS_EXAMPLE_SOURCE, Mechanism
from ..model.validity import input_warnings, issue, response_warnings, step_warnings
from ..solve.drivers import Run, failed_run, histories, midpoint, run_case
from ..solve.linkages import linkage_of
from ..solve.settings import Settings
from .provenance import global_attributes
from .variables import label

#: Per-case variables without a crank_angle dimension.
CASE_SCALARS = ("steps_per_cycle", "time_step", "status", "failure_crank_angle")

CASE_COORDS = ("omega2", "mass_ratio", "length_ratio", "n_masses")
JOINT_FORCES = (
    "joint_force_A_axial",
    "joint_force_A_transverse",
    "joint_force_B_axial",
    "joint_force_B_transverse",
)

#: The ``title`` and ``summary`` global attributes (ACDD) of a case dataset.
TITLE = "flexmech case: elastic slider-crank coupler, one case"
SUMMARY = (
    "One case of the slider-crank (in-line or offset) with an elastic coupler of Çömen "
    "(2011), lumped-mass model: over crank angle, the coupler's transverse deflection, "
    "bending moment and bending stress at each lumped mass, its midpoint deflection, and the "
    "joint forces on it at the crank pin A and the slider pin B, with the case's mechanism "
    "and integration step."
)
#: The same of a four-bar's case dataset.
FOUR_BAR_TITLE = "flexmech case: four-bar with an elastic coupler and a rigid rocker, one case"
FOUR_BAR_SUMMARY = (
    "One case of the four-bar O2 A B O4 with an elastic coupler AB (the lumped-mass model of "
    "Çömen 2011) and a rigid rocker O4B: over crank angle, the coupler's transverse "
    "deflection, bending moment and bending stress at each lumped mass, its midpoint "
    "deflection, and the joint forces on it at the crank pin A and the rocker pin B, with "
    "the case's mechanism and integration step."
)

#: The same of a four-bar's case dataset whose rocker is elastic too.
ELASTIC_ROCKER_TITLE = "flexmech case: four-bar with an elastic coupler and an elastic rocker"
ELASTIC_ROCKER_SUMMARY = (
    "One case of the four-bar O2 A B O4 whose coupler AB and rocker O4B are both elastic "
    "(each the lumped-mass beam of Çömen 2011, coupled at the pin B): over crank angle, "
    "each link's transverse deflection, bending moment and bending stress at each lumped "
    "mass and its midpoint deflection, the joint forces at A, B and O4, and the crank's "
    "driving torque, with the case's mechanism and integration step."
)

#: The same of the rigid four-bar's (no elastic link).
RIGID_TITLE = "flexmech case: rigid four-bar, one case"
RIGID_SUMMARY = (
    "One case of the four-bar O2 A B O4 whose coupler AB (a bar of the given inertia) and "
    "rocker O4B are both rigid: over crank angle, the joint forces on the coupler at the "
    "crank pin A and the rocker pin B and the crank's driving torque of its kinematics "
    "(Newton-Euler), with the case's mechanism."
)
RIGID_SLIDER_CRANK_TITLE = "flexmech case: rigid slider-crank, one case"
RIGID_SLIDER_CRANK_SUMMARY = (
    "One case of the slider-crank whose coupler AB is rigid (a uniform bar of its section): "
    "over crank angle, the joint forces on the coupler at the crank pin A and the slider pin "
    "B and the crank's driving torque of its kinematics (Newton-Euler), with the case's "
    "mechanism."
)
RIGID_COUPLER_TITLE = "flexmech case: four-bar with a rigid coupler and an elastic rocker"
RIGID_COUPLER_SUMMARY = (
    "One case of the four-bar O2 A B O4 whose coupler AB is rigid (a bar of the given "
    "inertia) and whose rocker O4B is elastic (the lumped-mass beam of Çömen 2011): over "
    "crank angle, the rocker's transverse deflection, bending moment and bending stress at "
    "each lumped mass and its midpoint deflection, the joint forces at A, B and O4, and the "
    "crank's driving torque, with the case's mechanism and integration step."
)


def linkage_part(mech: Mechanism) -> tuple[dict, dict, tuple[str, str]]:
    """What a dataset of one mechanism records of its linkage.

    Parameters
    ----------
    mech : Mechanism
        The case (``Mechanism`` or ``FourBar``).

    Returns
    -------
    data : dict
        Scalar variables, name -> ((), value): the slider's offset e [m]; for the four-bar
        the ground and rocker lengths [m] and the rocker's inertia about O4 [kg m^2], an
        elastic rocker's section, material, n4 and omega1, a rigid coupler's inertia.
    attrs : dict
        Global attributes: ``mechanism_source`` (the source of the defaults); the
        four-bar's also ``linkage`` and ``branch``.
    text : tuple of str
        The case dataset's ACDD title and summary.
    """
    if mech.LINKAGE == "four-bar":
        L1, _, _, L4 = mech.lengths
        data = {
            "ground_length": ((), L1),
            "rocker_length": ((), L4),
            "rocker_inertia": ((), mech.I4),
        }
        if mech.rocker_elastic:
            beam = mech.rocker_beam()
            data.update(
                rocker_youngs_modulus=((), beam.E),
                rocker_density=((), beam.rho),
                rocker_section_width=((), beam.b),
                rocker_section_height=((), beam.h),
                rocker_n_masses=((), np.int32(beam.n_masses)),
                rocker_first_natural_frequency=((), beam.omega1),
            )
        if not mech.coupler_elastic:
            data["coupler_inertia"] = ((), mech.I3)
        attrs = {"linkage": "four-bar", "branch": mech.branch, "mechanism_source": FOUR_BAR_SOURCE}
        if not mech.coupler_elastic and not mech.rocker_elastic:
            attrs.update(coupler="rigid", rocker="rigid")
            return data, attrs, (RIGID_TITLE, RIGID_SUMMARY)
        if not mech.coupler_elastic:
            attrs.update(coupler="rigid", rocker="elastic")
            return data, attrs, (RIGID_COUPLER_TITLE, RIGID_COUPLER_SUMMARY)
        if mech.rocker_elastic:
            attrs["rocker"] = "elastic"
            return data, attrs, (ELASTIC_ROCKER_TITLE, ELASTIC_ROCKER_SUMMARY)
        return data, attrs, (FOUR_BAR_TITLE, FOUR_BAR_SUMMARY)
    attrs = {"mechanism_source": THESIS_EXAMPLE_SOURCE}
    if not mech.coupler_elastic:
        attrs["coupler"] = "rigid"
        data = {"slider_offset": ((), mech.e), "coupler_inertia": ((), mech.I3)}
        return data, attrs, (RIGID_SLIDER_CRANK_TITLE, RIGID_SLIDER_CRANK_SUMMARY)
    return {"slider_offset": ((), mech.e)}, attrs, (TITLE, SUMMARY)


#: The elastic rocker's joint forces, in its own frame (the components of
#: ``solve.drivers.histories`` after the coupler's).
ROCKER_FORCES = (
    "rocker_force_O4_axial",
    "rocker_force_O4_transverse",
    "rocker_force_B_axial",
    "rocker_force_B_transverse",
)


def rocker_part(mech: Mechanism, W: np.ndarray, moments: np.ndarray, forces: np.ndarray):
    """The histories of an elastic rocker (its beam's scalars are ``linkage_part``'s).

    Parameters
    ----------
    mech : FourBar
        The case, its rocker elastic.
    W : ndarray, shape (samples, n4)
        The rocker's deflections [m].
    moments : ndarray, shape (samples, n4)
        Its bending moments [N m].
    forces : ndarray, shape (samples, 4)
        Its joint forces in its frame [N] (``ROCKER_FORCES``).

    Returns
    -------
    dict
        name -> (dims, values).
    """
    beam = mech.rocker_beam()
    hist = ("crank_angle",)
    per_station = ("crank_angle", "rocker_station")
    data = {
        "rocker_deflection": (per_station, W),
        "rocker_midpoint_deflection": (hist, midpoint(W)),
        "rocker_bending_moment": (per_station, moments),
        "rocker_bending_stress": (per_station, moments * (0.5 * beam.h) / beam.I),
    }
    data.update({name: (hist, forces[:, k]) for k, name in enumerate(ROCKER_FORCES)})
    return data


def link_warnings(
    mech: Mechanism, run: Run | None = None, integrator: str = "rk4", completed: bool = False
) -> list[str]:
    """The validity checks of each elastic link: its slenderness and speed ratio and, for a
    run, the step and (completed) its peak deflection (``flexmech.model.validity``).

    Parameters
    ----------
    mech : Mechanism
        The case.
    run : Run or None
        Its stored states; None checks the input alone.
    integrator : str
        The integrator of the run.
    completed : bool
        Whether the run completed (a failed one's deflections are NaN).

    Returns
    -------
    list of str
        The messages; an elastic rocker's begin "the elastic rocker: " and name its own
        length (h4/L4, its own omega1, its deflection over L4).
    """
    out, at = [], 0
    for k, beam in enumerate(mech.link_beams()):
        found = input_warnings(beam)
        if run is not None:
            found += step_warnings(beam, run.dt, integrator)
        if run is not None and completed:
            V = run.V[:, at : at + beam.n_masses]
            found += response_warnings(beam, float(np.max(np.abs(V))))
        at += beam.n_masses
        if k > 0 or not mech.coupler_elastic:  # the rocker as a beam: its L3 is L4
            found = [f"the elastic rocker: {m.replace('L3', 'L4')}" for m in found]
        out += found
    return out


def case_dataset(
    mech: Mechanism, settings: Settings, run: Run, failure: SolverError | None = None
) -> xr.Dataset:
    """Dataset of one case: histories on crank_angle, stations, case and mechanism labels.

    A failed case (``failure`` given, ``run`` of NaN) keeps the same layout, with its
    status and the crank angle where it was stopped.

    Parameters
    ----------
    mech : Mechanism
        The case.
    settings : Settings
        How it was integrated (recorded in the attributes).
    run : Run
        Its stored states (``solve.drivers.run_case``), or NaN (``failed_run``).
    failure : SolverError, optional
        Why the run stopped; None for a completed run.

    Returns
    -------
    xarray.Dataset
        Deflections, bending moments [N m] and stresses [Pa] on (crank_angle, station),
        midpoint deflection [m] and joint forces [N] on crank_angle, the case's scalars
        and coordinates, labelled from ``io.variables`` (``docs/conventions.md``,
        Section 5); doubts go to the ``warnings`` attribute, not issued.
    """
    n = mech.n_masses
    forces, moments, torque = histories(mech, run, settings.model)
    hist = ("crank_angle",)
    per_station = ("crank_angle", "station")
    V = run.V[:, :n]
    data, coupler_coords = {}, {}
    if mech.coupler_elastic:
        data = {
            "deflection": (per_station, V),
            "midpoint_deflection": (hist, midpoint(V)),
            "bending_moment": (per_station, moments[:, :n]),
            "bending_stress": (per_station, moments[:, :n] * (0.5 * mech.h) / mech.I),
        }
        coupler_coords = {
            "station": ("station", np.arange(1, n + 1, dtype=np.int32)),
            "x": ("station", stations(n, mech.L3)),
        }
    data.update({name: (hist, forces[:, k]) for k, name in enumerate(JOINT_FORCES)})
    data["crank_torque"] = (hist, torque)
    rocker_coords = {}
    if linkage_of(mech).code == FOUR_BAR_ELASTIC:
        data.update(rocker_part(mech, run.V[:, n:], moments[:, n:], forces[:, 4:]))
        n4 = mech.rocker_n_masses
        rocker_coords = {
            "rocker_station": ("rocker_station", np.arange(1, n4 + 1, dtype=np.int32)),
            "rocker_x": ("rocker_station", stations(n4, mech.lengths[3])),
        }
    data.update(
        coupler_length=((), mech.L3),
        youngs_modulus=((), mech.E),
        density=((), mech.rho),
        section_width=((), mech.b),
        section_height=((), mech.h),
        steps_per_cycle=((), np.int32(run.steps_per_cycle)),
        time_step=((), run.dt),
        status=((), np.int8(OK if failure is None else failure.status)),
        failure_crank_angle=((), np.nan if failure is None else failure.crank_angle_deg),
    )
    if mech.coupler_elastic:  # a rigid coupler (a four-bar's) has no deflection, no mode
        data["first_natural_frequency"] = ((), mech.omega1)
    linkage_data, linkage_attrs, (title, summary) = linkage_part(mech)
    data.update(linkage_data)
    coords = {
        "crank_angle": ("crank_angle", np.degrees(run.theta)),
        "time": ("crank_angle", run.theta / mech.omega2),
        **coupler_coords,
        "omega2": mech.omega2,
        "mass_ratio": mech.mass_ratio,
        "length_ratio": mech.length_ratio,
        "n_masses": np.int32(n),
        **rocker_coords,
    }
    ds = xr.Dataset(data, coords=coords)
    ds.attrs.update(global_attributes(title, summary))
    ds.attrs.update(linkage_attrs)
    ds.attrs.update(
        integrator=settings.integrator,
        model=settings.model,
        cycles=settings.cycles,
        samples_per_cycle=np.int32(settings.samples_per_cycle),
        initial_conditions="from rest, v = dv/dt = 0 at theta2 = 0 (eqs. 2.84, 2.85)",
    )
    if settings.integrator == "generalized-alpha":
        ds.attrs["rho_inf"] = settings.rho_inf
    doubts = link_warnings(mech, run, settings.integrator, failure is None)
    if doubts:
        ds.attrs["warnings"] = "; ".join(doubts)
    ds = label(ds)
    if mech.LINKAGE == "four-bar":  # link 4 is the rocker: the registry names the slider
        for name in JOINT_FORCES[2:]:
            text = ds[name].attrs["long_name"]
            ds[name].attrs["long_name"] = text.replace("the slider", "the rocker")
    return ds


def case_or_failure(mech: Mechanism, settings: Settings) -> xr.Dataset:
    """The case's dataset, or, if its integration failed, the same layout of NaN marked
    with the status and the crank angle where it stopped: a grid keeps going.

    Parameters
    ----------
    mech : Mechanism
        The case.
    settings : Settings
        How it is integrated.

    Returns
    -------
    xarray.Dataset
        As ``case_dataset``; ``status`` is nonzero for a failed case.

    Raises
    ------
    ParameterError
        If ``settings`` is refused for ``mech`` (the step, ``resolve_steps``, or the
        memory or work of the run, ``solve.drivers.check_run``): that is not a failure
        of the case, but of the input.
    """
    try:
        return case_dataset(mech, settings, run_case(mech, settings))
    except SolverError as failure:
        return case_dataset(mech, settings, failed_run(mech, settings), failure)


def simulate(
    omega2: float | None = None,
    mass_ratio: float | None = None,
    length_ratio: float | None = None,
    n_masses: int | None = None,
    cycles: float = 2.0,
    integrator: str = "rk4",
    steps_per_cycle: int | None = None,
    dt: float | None = None,
    samples_per_cycle: int = 360,
    model: str = "nonlinear",
    rho_inf: float = 0.9,
    linkage: str = "slider-crank",
    **mechanism,
) -> xr.Dataset:
    """Simulate a linkage with an elastic coupler from rest at theta2 = 0; its dataset.

    Parameters
    ----------
    omega2 : float, optional
        Crank speed [rad/s]; default 50 (the linkage's default, as every field left out).
    mass_ratio : float, optional
        Slider (four-bar: rigid rocker) to coupler mass ratio M4/M3 [1]; default 0.25.
    length_ratio : float, optional
        Crank to coupler length ratio L2/L3 [1], in (0, 1); default 0.5 (four-bar 0.3).
    n_masses : int, optional
        Lumped masses on the coupler [1]; default 9.
    cycles, integrator, steps_per_cycle, dt, samples_per_cycle, model, rho_inf
        How the case is integrated: see ``flexmech.Settings``.
    linkage : str
        ``"slider-crank"`` (``flexmech.Mechanism``; default) or ``"four-bar"``
        (``flexmech.model.FourBar``: ``mass_ratio`` is then the rigid rocker's mass over
        M3); ``model="foreshortening"`` takes an elastic coupler (and shortens an elastic
        rocker's chord too).
    **mechanism
        offset_ratio e/L3 [1] (slider-crank), ground_ratio L1/L3 [1], rocker_ratio L4/L3
        [1], branch, rocker_inertia_ratio [1] (four-bar), rocker_n_masses [1] (an elastic
        rocker, n4 >= 1) with rocker_E [Pa], rocker_rho [kg/m^3], rocker_b [m], rocker_h
        [m] (each the coupler's when not given), L3 [m], E [Pa], rho [kg/m^3],
        b [m], h [m], rayleigh_alpha [1/s], rayleigh_beta [s]; defaults: the thesis example
        mechanism (offset_ratio 0: in-line; the four-bar's: ``FOUR_BAR_SOURCE``).

    Returns
    -------
    xarray.Dataset
        Histories on ``crank_angle`` (and ``station``), named and in the units of
        ``docs/conventions.md``; doubtful input is warned about (FlexmechWarning) and
        recorded in the ``warnings`` attribute.

    Raises
    ------
    ParameterError
        For a value outside what the model allows (one line: field and allowed range),
        or a run whose estimated memory or work is above the limits of
        ``flexmech.solve.budget`` (one line: the estimate and the limit).
    SolverError
        If the integration stopped early.
    """
    kind = linkage_class(linkage)
    allowed = set(kind.field_names()) - {"omega2", "mass_ratio", "length_ratio", "n_masses"}
    unknown = sorted(set(mechanism) - allowed)
    if unknown:
        owner = [k for k, c in LINKAGE_CLASSES.items() if unknown[0] in c.field_names()]
        hint = f" ({unknown[0]} is the {owner[0]}'s: give linkage {owner[0]!r})" if owner else ""
        raise ParameterError(
            f"unknown keyword {unknown[0]!r}: the {linkage}'s mechanism keywords are "
            f"{', '.join(sorted(allowed))}{hint}"
        )
    grid = dict(omega2=omega2, mass_ratio=mass_ratio, length_ratio=length_ratio, n_masses=n_masses)
    mech = kind(**{k: v for k, v in grid.items() if v is not None}, **mechanism)
    settings = Settings(
        cycles=cycles,
        integrator=integrator,
        steps_per_cycle=steps_per_cycle,
        dt=dt,
        samples_per_cycle=samples_per_cycle,
        model=model,
        rho_inf=rho_inf,
    )
    ds = case_dataset(mech, settings, run_case(mech, settings))
    if "warnings" in ds.attrs:
        issue(ds.attrs["warnings"].split("; "))
    return ds
