"""Stability studies: the Floquet multipliers of one case, and stability charts.

The monodromy and its multipliers are ``flexmech.solve.floquet``; here they become
labelled datasets, one case or a chart over (omega2/omega1, L2/L3, M4/M3) or
(omega2/omega1, axial load).
"""

from __future__ import annotations

import math

import numpy as np
import xarray as xr

from ..io.provenance import global_attributes
from ..io.variables import label
from ..model.mechanism import Mechanism
from ..solve.floquet import STABILITY_TOL, largest_modulus, monodromy, multipliers
from .axes import axis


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
        ``largest_floquet_modulus`` and the attribute ``stable``.
    """
    mu = multipliers(monodromy(mech, steps_per_cycle))
    largest = float(np.abs(mu[0]))
    ds = xr.Dataset(
        {
            "floquet_multiplier_real": ("multiplier", mu.real),
            "floquet_multiplier_imag": ("multiplier", mu.imag),
            "floquet_multiplier_modulus": ("multiplier", np.abs(mu)),
            "largest_floquet_modulus": ((), largest),
            "speed_ratio": ((), mech.omega2 / mech.omega1),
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
    ds.attrs.update(
        global_attributes("flexmech stability: Floquet multipliers of the linearised coupler")
    )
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
    return ds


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
        ``largest_floquet_modulus`` on (speed_ratio, length_ratio, mass_ratio or axial_load).
    """
    base = Mechanism(**mechanism, n_masses=spec["n_masses"])
    ratio = axis("speed_ratio", spec["speed_ratio"])
    lams = axis("length_ratio", spec["length_ratio"])
    if "axial_load" in spec:
        second_name, second = "axial_load", axis("axial_load", spec["axial_load"])
    else:
        # No schema default for mass_ratio (it excludes axial_load): the base value if absent.
        second_name, second = (
            "mass_ratio",
            axis("mass_ratio", spec.get("mass_ratio", [base.mass_ratio])),
        )
    out = np.full((ratio.size, lams.size, second.size), np.nan)
    for i, r in enumerate(ratio):
        for j, lam in enumerate(lams):
            for k, q in enumerate(second):
                mech = base.replace(omega2=float(r) * base.omega1, length_ratio=float(lam))
                if second_name == "axial_load":
                    # M4 = q P_euler / (L2 omega2^2)
                    m4 = q * math.pi**2 * mech.EI / mech.L3**2 / (mech.L2 * mech.omega2**2)
                    mech = mech.replace(mass_ratio=m4 / mech.M3)
                else:
                    mech = mech.replace(mass_ratio=float(q))
                out[i, j, k] = largest_modulus(mech)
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
        global_attributes(f"flexmech stability chart {name!r}: largest Floquet modulus")
    )
    # Where the coupler's own inertia force M3 L2 omega2^2 reaches the Euler load, for the
    # largest L2/L3: beyond it the axial compression alone can buckle the coupler.
    euler_omega = math.sqrt(
        math.pi**2 * base.EI / base.L3**2 / (base.M3 * float(lams.max()) * base.L3)
    )
    ds.attrs.update(
        stability_tolerance=STABILITY_TOL,
        first_natural_frequency=base.omega1,
        chart_name=name,
        euler_speed_ratio=euler_omega / base.omega1,
    )
    return ds
