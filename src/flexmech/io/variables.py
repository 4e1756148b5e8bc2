"""Every variable a flexmech dataset may hold, declared once: name, units, long_name.

All datasets are labelled from this registry (``label``); labelling a name that is not
declared here is an error, so a new output variable is added here first, with its units,
and documented in ``docs/conventions.md``. Names and units follow that document.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import xarray as xr

from ..core import layout
from ..solve.drivers import MESSAGES


@dataclass(frozen=True)
class Variable:
    """One variable: its CF ``units`` (None for a flag) and ``long_name``.

    Parameters
    ----------
    units : str or None
        CF/UDUNITS units string (``"1"``: dimensionless); None for the ``status`` flag,
        which has no units.
    long_name : str
        What the variable is, in words, with the symbol of ``docs/conventions.md``.
    """

    units: str | None
    long_name: str


#: The case status flags (CF flag_values / flag_meanings).
STATUS_FLAGS = {layout.OK: "ok", **{k: v.replace(" ", "_") for k, v in MESSAGES.items()}}

_FLOQUET = "largest modulus of the Floquet multipliers over one revolution"
_SPEED_RATIO = "crank speed over the first natural frequency, omega2/omega1"

#: The registry: every variable and coordinate a dataset may hold, by name.
VARIABLES: dict[str, Variable] = {
    name: Variable(*spec)
    for name, spec in {
        # Coordinates of histories and cases.
        "crank_angle": ("degree", "crank angle theta2 from the X axis"),
        "time": ("s", "time since the start from rest, theta2/omega2"),
        "station": ("1", "lumped mass index i"),
        "x": (
            "m",
            "position x_i of lumped mass i along the undeformed coupler from the crank pin A",
        ),
        "rocker_station": ("1", "lumped mass index j of the elastic rocker"),
        "rocker_x": (
            "m",
            "position x_j of the rocker's lumped mass j along its undeformed chord from O4",
        ),
        "omega2": ("rad/s", "crank speed omega2"),
        "mass_ratio": ("1", "slider to coupler mass ratio M4/M3"),
        "length_ratio": ("1", "crank to coupler length ratio L2/L3"),
        "offset_ratio": ("1", "slider offset ratio e/L3, the slider's line at Y = e"),
        "ground_ratio": ("1", "four-bar ground to coupler length ratio L1/L3"),
        "rocker_ratio": ("1", "four-bar rocker to coupler length ratio L4/L3"),
        "rocker_inertia_ratio": ("1", "four-bar rocker inertia about O4 over M4 L4^2"),
        "n_masses": ("1", "number of lumped masses n"),
        "L3": ("m", "coupler length L3"),
        "E": ("Pa", "Young's modulus E of the coupler"),
        "rho": ("kg m-3", "density rho of the coupler"),
        "b": ("m", "width b of the coupler's rectangular section"),
        "h": ("m", "height h of the coupler's section, in the plane of bending"),
        "case": ("1", "case index in the sweep's product order"),
        # Responses of one case.
        "deflection": ("m", "elastic transverse deflection v_i of the coupler at station i"),
        "midpoint_deflection": (
            "m",
            "elastic transverse deflection of the coupler at x = L3/2 (the middle mass for odd n; "
            "for even n the mean of the two middle masses, i.e. linear interpolation)",
        ),
        "bending_moment": (
            "N m",
            "bending moment M_i = EI (d2v/dx2)_i at station i, sagging positive",
        ),
        "bending_stress": ("Pa", "outer-fibre bending stress M_i (h/2)/I at station i"),
        "joint_force_A_axial": (
            "N",
            "force on the coupler by the crank at A, along the coupler (F23_x)",
        ),
        "joint_force_A_transverse": (
            "N",
            "force on the coupler by the crank at A, across the coupler (F23_y)",
        ),
        "joint_force_B_axial": (
            "N",
            "force on the coupler by the slider at B, along the coupler (F43_x)",
        ),
        "joint_force_B_transverse": (
            "N",
            "force on the coupler by the slider at B, across the coupler (F43_y)",
        ),
        "rocker_deflection": (
            "m",
            "elastic transverse deflection w_j of the rocker's lumped mass j from its chord "
            "O4->B, along the rocker frame's y axis",
        ),
        "rocker_midpoint_deflection": (
            "m",
            "elastic transverse deflection of the rocker at x = L4/2 (the middle mass for "
            "odd n4, the mean of the two middle masses for even n4)",
        ),
        "rocker_bending_moment": (
            "N m",
            "bending moment of the rocker EI4 (d2w/dx2)_j at station j, sagging positive",
        ),
        "rocker_bending_stress": ("Pa", "outer-fibre bending stress of the rocker at station j"),
        "rocker_force_O4_axial": (
            "N",
            "force on the rocker by the ground at O4, along the rocker (F14_x)",
        ),
        "rocker_force_O4_transverse": (
            "N",
            "force on the rocker by the ground at O4, across the rocker (F14_y)",
        ),
        "rocker_force_B_axial": (
            "N",
            "force on the rocker by the coupler at B, along the rocker (F34_x = -F43 . e4)",
        ),
        "rocker_force_B_transverse": (
            "N",
            "force on the rocker by the coupler at B, across the rocker (F34_y = -F43 . n4)",
        ),
        "rocker_youngs_modulus": ("Pa", "Young's modulus of the elastic rocker"),
        "rocker_density": ("kg m-3", "density of the elastic rocker"),
        "rocker_section_width": ("m", "width b4 of the elastic rocker's rectangular section"),
        "rocker_section_height": (
            "m",
            "height h4 of the elastic rocker's section, in the plane of bending",
        ),
        "rocker_n_masses": ("1", "number of lumped masses n4 of the elastic rocker"),
        "rocker_first_natural_frequency": (
            "rad/s",
            "first natural frequency of the pinned-pinned rocker at rest",
        ),
        "crank_torque": (
            "N m",
            "torque driving the crank at constant speed, T2 = (r_A x F23)_z, counter-clockwise "
            "positive (the motor's power is T2 omega2)",
        ),
        # The case's mechanism and run.
        "coupler_length": ("m", "coupler length L3"),
        "slider_offset": ("m", "offset e of the slider's line from the crank pivot O, along Y"),
        "ground_length": ("m", "four-bar ground length L1, from the crank pivot O2 to O4"),
        "rocker_length": ("m", "four-bar rocker length L4, from O4 to the pin B"),
        "rocker_inertia": ("kg m2", "four-bar rigid rocker's moment of inertia I4 about O4"),
        "coupler_inertia": (
            "kg m2",
            "four-bar rigid coupler's moment of inertia I3 about its centre",
        ),
        "youngs_modulus": ("Pa", "Young's modulus E of the coupler"),
        "density": ("kg m-3", "density rho of the coupler"),
        "section_width": ("m", "width b of the coupler's rectangular section"),
        "section_height": ("m", "height h of the coupler's section, in the plane of bending"),
        "first_natural_frequency": (
            "rad/s",
            "first natural frequency omega1 of the pinned-pinned coupler at rest",
        ),
        "steps_per_cycle": ("1", "integration steps per crank revolution"),
        "time_step": ("s", "integration time step"),
        "status": (None, "case status: ok, or why the integration was stopped"),
        "failure_crank_angle": (
            "degree",
            "crank angle at which a failed case was stopped (NaN if ok)",
        ),
        # Summary measures of a sweep.
        "peak_midpoint_deflection": ("m", "peak |midpoint deflection| over the run"),
        "rms_midpoint_deflection": ("m", "RMS of the midpoint deflection over the last revolution"),
        "peak_bending_stress": (
            "Pa",
            "peak |outer-fibre bending stress| over the run and the stations",
        ),
        "peak_bending_stress_x": (
            "m",
            "position x along the coupler where the peak bending stress occurs",
        ),
        "peak_joint_force_A": (
            "N",
            "peak magnitude of the joint force on the coupler at the crank pin A",
        ),
        "peak_joint_force_B": (
            "N",
            "peak magnitude of the joint force on the coupler at the slider pin B",
        ),
        "speed_ratio": ("1", _SPEED_RATIO),
        "peak_rocker_midpoint_deflection": (
            "m",
            "peak |midpoint deflection| of the elastic rocker over the run",
        ),
        "rms_rocker_midpoint_deflection": (
            "m",
            "RMS of the elastic rocker's midpoint deflection over the last revolution",
        ),
        "peak_rocker_bending_stress": (
            "Pa",
            "peak |outer-fibre bending stress| of the elastic rocker over the run and stations",
        ),
        "peak_rocker_bending_stress_x": (
            "m",
            "position x along the rocker from O4 where its peak bending stress occurs",
        ),
        "peak_joint_force_O4": (
            "N",
            "peak magnitude of the joint force on the elastic rocker by the ground at O4",
        ),
        # Dynamic stability.
        "largest_floquet_modulus": ("1", _FLOQUET),
        "floquet_multiplier_real": (
            "1",
            "real part of the Floquet multiplier over one crank revolution",
        ),
        "floquet_multiplier_imag": (
            "1",
            "imaginary part of the Floquet multiplier over one crank revolution",
        ),
        "floquet_multiplier_modulus": ("1", "modulus of the Floquet multiplier"),
        "multiplier": ("1", "multiplier index, largest modulus first"),
        "axial_load": (
            "1",
            "slider inertia force amplitude over the Euler load, M4 L2 omega2^2 L3^2/(pi^2 EI)",
        ),
        # Steady state.
        "steady_midpoint_deflection": (
            "m",
            "midpoint deflection over one revolution of the periodic steady state",
        ),
        "steady_peak_midpoint_deflection": (
            "m",
            "peak |midpoint deflection| of the steady state, mass ratio of the example",
        ),
        "peak_speed": ("rad/s", "crank speed omega2 of the peak curve"),
        "shooting_iterations": (
            "1",
            "Newton iterations of the shooting to a residual of 1e-10 (0: no steady state)",
        ),
        # Validation.
        "lumped_frequency": ("rad/s", "natural frequency of the lumped model at rest"),
        "analytic_frequency": (
            "rad/s",
            "natural frequency of the pinned-pinned Euler-Bernoulli beam",
        ),
        "frequency_error": ("1", "relative error of the lumped natural frequency"),
        "frequency_order": ("1", "observed order of convergence in n of the natural frequency"),
        "peak_midpoint_deflection_n": (
            "m",
            "peak |midpoint deflection| of the example over two revolutions, by n",
        ),
        "peak_limit": (
            "m",
            "Richardson limit n -> infinity of the peak midpoint deflection (order 2)",
        ),
        "peak_order_n": ("1", "observed order in n of the peak midpoint deflection"),
        "step_error_rk4": (
            "1",
            "max relative midpoint-deflection error of RK4 against a 4x finer run",
        ),
        "step_error_generalized_alpha": (
            "1",
            "max relative midpoint-deflection error of generalized-alpha",
        ),
        "step_order_rk4": ("1", "observed order in the time step, RK4"),
        "step_order_generalized_alpha": ("1", "observed order in the time step, generalized-alpha"),
        "galerkin_midpoint_deflection": (
            "m",
            "midpoint deflection, Galerkin on sine modes (linear model)",
        ),
        "lumped_limit_midpoint_deflection": (
            "m",
            "midpoint deflection, lumped model's Richardson limit n -> infinity (linear)",
        ),
        "galerkin_peak": ("m", "peak |midpoint deflection|, Galerkin on sine modes (linear)"),
        "lumped_limit_peak": (
            "m",
            "peak |midpoint deflection|, lumped model's Richardson limit (linear)",
        ),
        "galerkin_lumped_difference": (
            "1",
            "max over the history of |Galerkin - lumped limit| / peak",
        ),
        "n_ladder": ("1", "number of lumped masses"),
        "n_pair": ("1", "finer n of the pair an order is read from"),
        "mode": ("1", "mode number"),
        "steps": ("1", "integration steps per revolution"),
        "galerkin_modes": ("1", "number of sine modes of the Galerkin model"),
        "fe_midpoint_deflection": (
            "m",
            "midpoint deflection, finite-element beam (Exudyn ANCF cables, geometrically exact)",
        ),
        "thesis_midpoint_deflection": (
            "m",
            "midpoint deflection, thesis model's Richardson limit n -> infinity",
        ),
        "foreshortening_midpoint_deflection": (
            "m",
            "midpoint deflection, foreshortening model's Richardson limit n -> infinity",
        ),
        **{
            f"{model}_fe_{what}": ("1", f"{text}, {name}")
            for model, name in (
                ("thesis", "thesis model"),
                ("foreshortening", "foreshortening model"),
            )
            for what, text in (
                ("rms", "RMS of (model - FE) over the second revolution / FE peak"),
                ("max", "max |model - FE| over the second revolution / FE peak"),
                ("peak", "peak |model| / FE peak - 1, second revolution"),
            )
        },
        "fe_elements": ("1", "ANCF cable elements of the finite-element coupler"),
        "fe_steps_per_cycle": ("1", "finite-element time steps per revolution"),
    }.items()
}


#: ACDD ``coverage_content_type`` (ISO 19115-1) of the data variables that are not model
#: results: what a case was computed from (its mechanism and step), and its verdict. A
#: variable that is a coordinate of the dataset is a ``coordinate``.
COVERAGE_CONTENT = {
    **dict.fromkeys(
        (
            "coupler_length",
            "slider_offset",
            "ground_length",
            "rocker_length",
            "rocker_inertia",
            "youngs_modulus",
            "density",
            "section_width",
            "section_height",
            "first_natural_frequency",
            "steps_per_cycle",
            "time_step",
        ),
        "referenceInformation",
    ),
    **dict.fromkeys(("status", "failure_crank_angle", "shooting_iterations"), "qualityInformation"),
}


def label(ds: xr.Dataset, long_names: dict[str, str] | None = None) -> xr.Dataset:
    """Attach units, long_name and coverage_content_type to every variable and coordinate.

    Parameters
    ----------
    ds : xarray.Dataset
        Labelled in place (and returned).
    long_names : dict, optional
        A more specific long_name for some variables of this dataset (e.g. a crank angle
        over one revolution only); the units stay those of the registry.

    Returns
    -------
    xarray.Dataset
        ``ds``, with ``units`` (except on flags), ``long_name`` and the ACDD
        ``coverage_content_type`` (``COVERAGE_CONTENT``; ``modelResult`` otherwise) on
        every variable and coordinate, and CF ``flag_values``/``flag_meanings`` on
        ``status``.

    Raises
    ------
    KeyError
        If ``ds`` holds a variable the registry does not declare.
    """
    unknown = sorted(set(map(str, ds.variables)) - set(VARIABLES))
    if unknown:
        raise KeyError(
            f"variable {unknown[0]!r} is not declared in flexmech.io.variables.VARIABLES: "
            "declare its units "
            "and long_name there (and in docs/conventions.md) before writing it"
        )
    for name in ds.variables:
        var = VARIABLES[str(name)]
        if var.units is not None:
            ds[name].attrs["units"] = var.units
        ds[name].attrs["long_name"] = (long_names or {}).get(str(name), var.long_name)
        ds[name].attrs["coverage_content_type"] = (
            "coordinate" if name in ds.coords else COVERAGE_CONTENT.get(str(name), "modelResult")
        )
    if "status" in ds.variables:
        ds["status"].attrs.update(
            flag_values=np.array(list(STATUS_FLAGS), dtype=np.int8),
            flag_meanings=" ".join(STATUS_FLAGS.values()),
        )
    return ds
