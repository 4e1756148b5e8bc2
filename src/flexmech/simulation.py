"""``simulate``: one case, from keywords to a labelled dataset."""

from __future__ import annotations

import xarray as xr

from .dataset import case_dataset
from .parameters import Mechanism, ParameterError
from .solver import Settings, run_case
from .validity import issue


def simulate(
    omega2: float = 50.0,
    mass_ratio: float = 0.25,
    length_ratio: float = 0.5,
    n_masses: int = 9,
    cycles: float = 2.0,
    integrator: str = "rk4",
    steps_per_cycle: int | None = None,
    dt: float | None = None,
    samples_per_cycle: int = 360,
    model: str = "nonlinear",
    rho_inf: float = 0.9,
    **mechanism,
) -> xr.Dataset:
    """Simulate the flexible slider-crank from rest at theta2 = 0 and return its dataset.

    ``omega2`` crank speed [rad/s]; ``mass_ratio`` M4/M3 [1]; ``length_ratio`` L2/L3 [1];
    ``n_masses`` lumped masses [1]; the integration keywords are those of
    ``flexmech.solver.Settings``; ``mechanism`` may set L3 [m], E [Pa], rho [kg/m^3], b [m],
    h [m] (defaults: the thesis example mechanism). The dataset follows the names and
    units of CONVENTIONS.md.
    """
    allowed = set(Mechanism.field_names()) - {"omega2", "mass_ratio", "length_ratio", "n_masses"}
    unknown = sorted(set(mechanism) - allowed)
    if unknown:
        raise ParameterError(
            f"unknown keyword {unknown[0]!r}: mechanism keywords are {', '.join(sorted(allowed))}"
        )
    mech = Mechanism(
        omega2=omega2, mass_ratio=mass_ratio, length_ratio=length_ratio, n_masses=n_masses, **mechanism
    )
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
