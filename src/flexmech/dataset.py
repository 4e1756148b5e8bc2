"""The labelled, self-describing dataset of one case (the data contract of CONVENTIONS.md)."""

from __future__ import annotations

import numpy as np
import xarray as xr

from .lumped import model_constants, response_histories, stations
from .parameters import THESIS_EXAMPLE_SOURCE, Mechanism
from .provenance import provenance_attributes
from .integrators import OK, REASONS
from .solver import Run, Settings, SolverError, failed_run, run_case
from .validity import input_warnings, response_warnings, step_warnings

REFERENCES = (
    "Çömen, D. (2011), Dynamic Analysis of Planar Flexible Mechanisms, MSc thesis, Izmir "
    "Institute of Technology; Sadler, J.P. and Sandor, G.N. (1973), A lumped parameter approach "
    "to vibration and stress analysis of elastic linkages, ASME J. Eng. Ind. 95(2):549-557"
)

#: name: (units, long_name) of every variable a case dataset holds.
VARIABLES = {
    "crank_angle": ("degree", "crank angle theta2 from the X axis"),
    "time": ("s", "time since the start from rest, theta2/omega2"),
    "station": ("1", "lumped mass index i"),
    "x": ("m", "position x_i of lumped mass i along the undeformed coupler from the crank pin A"),
    "omega2": ("rad/s", "crank speed omega2"),
    "mass_ratio": ("1", "slider to coupler mass ratio M4/M3"),
    "length_ratio": ("1", "crank to coupler length ratio L2/L3"),
    "n_masses": ("1", "number of lumped masses n"),
    "deflection": ("m", "elastic transverse deflection v_i of the coupler at station i"),
    "midpoint_deflection": (
        "m",
        "elastic transverse deflection of the coupler at x = L3/2 (the middle mass for odd n; "
        "for even n the mean of the two middle masses, i.e. linear interpolation)",
    ),
    "bending_moment": ("N m", "bending moment M_i = EI (d2v/dx2)_i at station i, sagging positive"),
    "bending_stress": ("Pa", "outer-fibre bending stress M_i (h/2)/I at station i"),
    "joint_force_A_axial": ("N", "force on the coupler by the crank at A, along the coupler (F23_x)"),
    "joint_force_A_transverse": ("N", "force on the coupler by the crank at A, across the coupler (F23_y)"),
    "joint_force_B_axial": ("N", "force on the coupler by the slider at B, along the coupler (F43_x)"),
    "joint_force_B_transverse": ("N", "force on the coupler by the slider at B, across the coupler (F43_y)"),
    "coupler_length": ("m", "coupler length L3"),
    "youngs_modulus": ("Pa", "Young's modulus E of the coupler"),
    "density": ("kg m-3", "density rho of the coupler"),
    "section_width": ("m", "width b of the coupler's rectangular section"),
    "section_height": ("m", "height h of the coupler's section, in the plane of bending"),
    "first_natural_frequency": ("rad/s", "first natural frequency omega1 of the pinned-pinned coupler at rest"),
    "steps_per_cycle": ("1", "integration steps per crank revolution"),
    "time_step": ("s", "integration time step"),
    "status": ("1", "case status: ok, or why the integration was stopped"),
    "failure_crank_angle": ("degree", "crank angle at which a failed case was stopped (NaN if ok)"),
}

#: Per-case variables without a crank_angle dimension.
CASE_SCALARS = ("steps_per_cycle", "time_step", "status", "failure_crank_angle")

#: The case status flags (CF flag_values / flag_meanings).
STATUS_FLAGS = {OK: "ok", **{k: v.replace(" ", "_") for k, v in REASONS.items()}}

CASE_COORDS = ("omega2", "mass_ratio", "length_ratio", "n_masses")
JOINT_FORCES = (
    "joint_force_A_axial",
    "joint_force_A_transverse",
    "joint_force_B_axial",
    "joint_force_B_transverse",
)


def midpoint(V: np.ndarray) -> np.ndarray:
    """Deflection at x = L3/2 from the station histories V (..., n)."""
    n = V.shape[-1]
    if n % 2:
        return V[..., n // 2]
    return 0.5 * (V[..., n // 2 - 1] + V[..., n // 2])


def label(ds: xr.Dataset, extra: dict | None = None) -> xr.Dataset:
    """Attach units and long_name to every known variable and coordinate of ``ds``: those
    of the data contract (VARIABLES) and a module's own ``extra`` {name: (units, long_name)}."""
    known = {**VARIABLES, **(extra or {})}
    for name in list(ds.variables):
        if name in known:
            units, long_name = known[name]
            ds[name].attrs.update(units=units, long_name=long_name)
    if "status" in ds.variables:
        ds["status"].attrs.update(
            flag_values=np.array(list(STATUS_FLAGS), dtype=np.int8), flag_meanings=" ".join(STATUS_FLAGS.values())
        )
        del ds["status"].attrs["units"]
    return ds


def case_dataset(mech: Mechanism, settings: Settings, run: Run, failure: SolverError | None = None) -> xr.Dataset:
    """Dataset of one case: histories on crank_angle, stations, case and mechanism labels.

    A failed case (``failure`` given, ``run`` of NaN) keeps the same layout, with its
    status and the crank angle where it was stopped.
    """
    n = mech.n_masses
    p = model_constants(mech)[None, :]
    forces3 = np.empty((run.theta.size, 4, 1))
    moments3 = np.empty((*run.V.shape, 1))
    response_histories(
        run.theta, mech.length_ratio, run.V[:, :, None], run.VD[:, :, None], p,
        settings.model == "nonlinear", forces3, moments3,
    )
    forces, moments = forces3[:, :, 0], moments3[:, :, 0]
    hist = ("crank_angle",)
    per_station = ("crank_angle", "station")
    data = {
        "deflection": (per_station, run.V),
        "midpoint_deflection": (hist, midpoint(run.V)),
        "bending_moment": (per_station, moments),
        "bending_stress": (per_station, moments * (0.5 * mech.h) / mech.I),
    }
    data.update({name: (hist, forces[:, k]) for k, name in enumerate(JOINT_FORCES)})
    data.update(
        coupler_length=((), mech.L3),
        youngs_modulus=((), mech.E),
        density=((), mech.rho),
        section_width=((), mech.b),
        section_height=((), mech.h),
        first_natural_frequency=((), mech.omega1),
        steps_per_cycle=((), np.int32(run.steps_per_cycle)),
        time_step=((), run.dt),
        status=((), np.int8(OK if failure is None else failure.status)),
        failure_crank_angle=((), np.nan if failure is None else failure.crank_angle_deg),
    )
    coords = {
        "crank_angle": ("crank_angle", np.degrees(run.theta)),
        "time": ("crank_angle", run.theta / mech.omega2),
        "station": ("station", np.arange(1, n + 1, dtype=np.int32)),
        "x": ("station", stations(n, mech.L3)),
        "omega2": mech.omega2,
        "mass_ratio": mech.mass_ratio,
        "length_ratio": mech.length_ratio,
        "n_masses": np.int32(n),
    }
    ds = xr.Dataset(data, coords=coords)
    ds.attrs.update(global_attributes("flexmech case: elastic slider-crank coupler, one case"))
    ds.attrs.update(
        integrator=settings.integrator,
        model=settings.model,
        cycles=settings.cycles,
        samples_per_cycle=np.int32(settings.samples_per_cycle),
        initial_conditions="from rest, v = dv/dt = 0 at theta2 = 0 (eqs. 2.84, 2.85)",
        mechanism_source=THESIS_EXAMPLE_SOURCE,
    )
    if settings.integrator == "generalized-alpha":
        ds.attrs["rho_inf"] = settings.rho_inf
    doubts = input_warnings(mech) + step_warnings(mech, run.dt)
    if failure is None:
        doubts += response_warnings(mech, float(np.max(np.abs(run.V))))
    if doubts:
        ds.attrs["warnings"] = "; ".join(doubts)
    return label(ds)


def case_or_failure(mech: Mechanism, settings: Settings) -> xr.Dataset:
    """The case's dataset, or, if its integration failed, the same layout of NaN marked
    with the status and the crank angle where it stopped: a grid keeps going."""
    try:
        return case_dataset(mech, settings, run_case(mech, settings))
    except SolverError as failure:
        return case_dataset(mech, settings, failed_run(mech, settings), failure)


def global_attributes(title: str) -> dict:
    """CF-1.11 global attributes with provenance (no timestamps: reruns are identical)."""
    return {
        "Conventions": "CF-1.11",
        "title": title,
        "institution": "flexmech project",
        "source": "flexmech lumped-mass model of Çömen (2011), eqs. 2.65-2.85 as corrected in docs/model.md",
        "references": REFERENCES,
        "history": "created by flexmech",
        **provenance_attributes(),
    }
