"""Stability studies: the Floquet multipliers of one case, and stability charts.

The monodromy and its multipliers are ``flexmech.solve.floquet``; here they become
labelled datasets, one case or a chart over (omega2/omega1, L2/L3, M4/M3) or
(omega2/omega1, axial load).
"""

from __future__ import annotations

import math

import numpy as np
import xarray as xr

from ..errors import SolverError
from ..io.case import link_warnings, linkage_part
from ..io.provenance import global_attributes
from ..io.variables import label
from ..model.mechanism import Mechanism
from ..model.validity import issue
from ..solve.floquet import STABILITY_TOL, largest_modulus, monodromy, multipliers
from .axes import chart_base, chart_points


def stability_dataset(mech: Mechanism, steps_per_cycle: int | None = None) -> xr.Dataset:
    """Floquet multipliers of one case, with their largest modulus and the verdict.

    Parameters
    ----------
    mech : Mechanism
        The case (its linearised equations about v = 0).
    steps_per_cycle : int, optional
        Steps per revolution of the monodromy; default ``floquet.monodromy``'s.

    Returns
    -------
    xarray.Dataset
        ``floquet_multiplier_real``, ``_imag``, ``_modulus`` (largest first),
        ``largest_floquet_modulus`` and the attribute ``stable``; doubts about the input
        (``flexmech.model.validity.input_warnings``) go to the ``warnings`` attribute,
        not issued.

    Raises
    ------
    ParameterError
        For a step count the monodromy cannot take, or a monodromy too large for memory
        or time (``floquet.monodromy``).
    SolverError
        If the monodromy could not be computed: a failure, never a verdict.
    """
    mu = multipliers(monodromy(mech, steps_per_cycle))
    largest = float(np.abs(mu[0]))
    linkage_data, linkage_attrs, _ = linkage_part(mech)
    ds = xr.Dataset(
        {
            "floquet_multiplier_real": ("multiplier", mu.real),
            "floquet_multiplier_imag": ("multiplier", mu.imag),
            "floquet_multiplier_modulus": ("multiplier", np.abs(mu)),
            "largest_floquet_modulus": ((), largest),
            "speed_ratio": ((), mech.omega2 / mech.link_omega1),
            **linkage_data,
        },
        coords={
            "multiplier": ("multiplier", np.arange(1, mu.size + 1, dtype=np.int32)),
            "omega2": mech.omega2,
            "mass_ratio": mech.mass_ratio,
            "length_ratio": mech.length_ratio,
            "n_masses": np.int32(mech.n_masses),
        },
    )
    label(ds)
    links = "coupler" if mech.coupler_elastic else "rocker"  # a rigid coupler's: the rocker
    ds.attrs.update(
        global_attributes(
            f"flexmech stability: Floquet multipliers of the linearised {links}",
            "The Floquet multipliers over one crank revolution of the equations of the "
            f"elastic {links} linearised about v = 0, for one mechanism and crank speed: the "
            f"undamped {links} is dynamically stable when the largest modulus is at most 1.",
        )
    )
    ds.attrs.update(linkage_attrs)
    ds.attrs.update(
        stable=np.int8(largest <= 1.0 + STABILITY_TOL),
        stability_tolerance=STABILITY_TOL,
        method="monodromy of the linearised equations about v = 0 over one revolution "
        "(trapezoidal rule)",
        references="Floquet theory: Nayfeh & Mook (1979), Nonlinear Oscillations, ch. 5; "
        "dynamic stability "
        "of elastic linkages: Jasinski, Lee & Sandor (1970); Badlani & Kleinhenz (1979); "
        "Tadjbakhsh & Younis "
        "(1986); Turhan (1993); Yang & Park (1998)",
    )
    doubts = link_warnings(mech)
    if doubts:
        ds.attrs["warnings"] = "; ".join(doubts)
    return ds


def issue_warnings(ds: xr.Dataset) -> list[str]:
    """Issue the doubts a stability dataset recorded, each as a ``FlexmechWarning``.

    Parameters
    ----------
    ds : xarray.Dataset
        A dataset of ``stability_dataset``.

    Returns
    -------
    list of str
        The messages of its ``warnings`` attribute (empty if it has none).
    """
    found = [w for w in ds.attrs.get("warnings", "").split("; ") if w]
    issue(found)
    return found


def axial_load_parameter(mech: Mechanism) -> float:
    """Slider inertia force amplitude over the Euler load: M4 L2 omega2^2 / (pi^2 EI / L3^2)."""
    return mech.M4 * mech.L2 * mech.omega2**2 / (math.pi**2 * mech.EI / mech.L3**2)


def chart(name: str, spec: dict, mechanism: dict) -> xr.Dataset:
    """Largest Floquet modulus over a chart of the config.

    Over a grid of speed ratio omega2/omega1 and either (length_ratio, mass_ratio) or
    axial_load (the mass ratio set at each speed to give that M4 L2 omega2^2 / P_Euler);
    one monodromy per point.

    Parameters
    ----------
    name : str
        The chart's name (for the title).
    spec : dict
        The chart's config section, defaults filled in (``config.validate_config``):
        speed_ratio, length_ratio, n_masses, and mass_ratio or axial_load (axes).
    mechanism : dict
        The fixed mechanism fields (SI units).

    Returns
    -------
    xarray.Dataset
        ``largest_floquet_modulus`` on (speed_ratio, length_ratio, mass_ratio or axial_load);
        NaN at a point whose monodromy failed (no verdict), counted with the first reason
        in the attribute ``failures``.
    """
    (ratio, lams, second_name, second), points = chart_points(spec, mechanism)
    out = np.full((ratio.size, lams.size, second.size), np.nan)
    failures = []
    for index, mech in points:
        try:
            out[index] = largest_modulus(mech)
        except SolverError as exc:
            failures.append(str(exc))
    base = chart_base(spec, mechanism)
    ds = xr.Dataset(
        {"largest_floquet_modulus": (("speed_ratio", "length_ratio", second_name), out)},
        coords={
            "speed_ratio": ratio,
            "length_ratio": lams,
            second_name: second,
            "n_masses": np.int32(base.n_masses),
        },
    )
    label(ds)
    ds.attrs.update(
        global_attributes(
            f"flexmech stability chart {name!r}: largest Floquet modulus",
            "The largest Floquet multiplier modulus over one crank revolution of the "
            "equations of the elastic coupler linearised about v = 0, on a chart of "
            f"omega2/omega1 against length_ratio and {second_name}: where it exceeds 1 the "
            "undamped coupler is parametrically unstable.",
        )
    )
    ds.attrs.update(
        stability_tolerance=STABILITY_TOL,
        first_natural_frequency=base.link_omega1,
        chart_name=name,
    )
    if base.coupler_elastic:
        # Where the coupler's own inertia force M3 L2 omega2^2 reaches the Euler load, for
        # the largest L2/L3: beyond it the axial compression alone can buckle the coupler.
        euler_omega = math.sqrt(
            math.pi**2 * base.EI / base.L3**2 / (base.M3 * float(lams.max()) * base.L3)
        )
        ds.attrs["euler_speed_ratio"] = euler_omega / base.omega1
    if base.LINKAGE == "four-bar":  # the slider-crank's charts keep their attributes
        ds.attrs.update(
            linkage="four-bar",
            branch=base.branch,
            ground_ratio=base.ground_ratio,
            rocker_ratio=base.rocker_ratio,
        )
        if base.rocker_elastic:  # its inertia is its beam's
            ds.attrs["rocker_n_masses"] = base.rocker_n_masses
        else:
            ds.attrs["rocker_inertia_ratio"] = base.rocker_inertia_ratio
        if not base.coupler_elastic:
            ds.attrs["coupler_inertia_ratio"] = base.coupler_inertia_ratio
    if failures:
        ds.attrs["failures"] = (
            f"{len(failures)} of {out.size} points: the monodromy failed (NaN), first: "
            f"{failures[0]}"
        )
    return ds
