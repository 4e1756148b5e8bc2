"""Steady-state studies: the periodic response of damped cases, found by shooting.

The shooting itself is ``flexmech.solve.shooting``; here it becomes labelled datasets:
one case, and the Chapter 3 cases with a peak curve over crank speed.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from ..errors import ParameterError, SolverError
from ..io.case import case_dataset
from ..io.provenance import global_attributes
from ..io.variables import label
from ..model.mechanism import Mechanism
from ..solve.drivers import midpoint, run_case
from ..solve.settings import Settings
from ..solve.shooting import shoot
from .axes import axis


def steady_state_dataset(mech: Mechanism, settings: Settings | None = None) -> xr.Dataset:
    """One revolution of the periodic steady state, labelled like a case dataset.

    Parameters
    ----------
    mech : Mechanism
        A damped case (``Mechanism.with_damping_ratio``).
    settings : Settings, optional
        Integration settings (``cycles`` is set to 1).

    Raises
    ------
    ParameterError
        If the shooting does not converge.
    """
    settings = Settings(**{**(settings or Settings()).as_dict(), "cycles": 1.0})
    v0, vd0, residuals = shoot(mech, settings)
    ds = case_dataset(mech, settings, run_case(mech, settings, v0, vd0))
    ds.attrs.update(
        title="flexmech steady state: one revolution of the periodic response (shooting)",
        summary="One crank revolution of the periodic steady state of a case of the elastic "
        "slider-crank coupler, found by Newton shooting on the one-revolution map: the "
        "histories of a case dataset, from the periodic state at theta2 = 0.",
        shooting_iterations=np.int32(len(residuals)),
        shooting_residuals=np.array(residuals),
        initial_conditions="periodic: the state at theta2 = 0 found by Newton shooting on the "
        "one-revolution map",
    )
    return ds


def chapter3(config: dict) -> xr.Dataset:
    """Steady-state midpoint deflection over a revolution for the Chapter 3 cases, and its
    peak against omega2 (config ``steady_state``: damping_ratio, n_masses, peak_speeds)."""
    spec = config["steady_state"]
    base = Mechanism(**config["mechanism"], n_masses=spec["n_masses"]).with_damping_ratio(
        spec["damping_ratio"]
    )
    grid = config["grid"]
    s = Settings(cycles=1.0, samples_per_cycle=360)
    keys = ("omega2", "mass_ratio", "length_ratio")
    shape = [len(grid[k]) for k in keys]
    hist = np.empty((*shape, 361))
    iterations = np.zeros(shape, np.int32)

    def periodic(mech):
        """The steady midpoint deflection of one case and its iterations, or NaN and 0."""
        # A case without a steady state (unstable, or shooting does not converge) is NaN:
        # kept in place, never drawn as data; 0 iterations.
        try:
            v0, vd0, residuals = shoot(mech, s)
            return midpoint(run_case(mech, s, v0, vd0).V), len(residuals)
        except (ParameterError, SolverError):
            return np.full(361, np.nan), 0

    for idx in np.ndindex(*shape):
        mech = base.replace(**{k: grid[k][i] for k, i in zip(keys, idx)}).with_damping_ratio(
            spec["damping_ratio"]
        )
        hist[idx], iterations[idx] = periodic(mech)
    speeds = axis("omega2", spec["peak_speeds"])
    peaks = np.empty((speeds.size, len(grid["length_ratio"])))
    for i, w in enumerate(speeds):
        for j, lam in enumerate(grid["length_ratio"]):
            mech = base.replace(omega2=float(w), length_ratio=lam).with_damping_ratio(
                spec["damping_ratio"]
            )
            peaks[i, j] = np.abs(periodic(mech)[0]).max()
    ds = xr.Dataset(
        {
            "steady_midpoint_deflection": ((*keys, "crank_angle"), hist),
            "steady_peak_midpoint_deflection": (("peak_speed", "length_ratio"), peaks),
            "shooting_iterations": (keys, iterations),
        },
        coords={k: np.asarray(grid[k], float) for k in keys}
        | {
            "crank_angle": np.arange(0, 361, 1.0),
            "peak_speed": speeds,
            "n_masses": np.int32(base.n_masses),
        },
    )
    label(
        ds, long_names={"crank_angle": "crank angle theta2 over one revolution of the steady state"}
    )
    ds.attrs.update(
        global_attributes(
            "flexmech steady state of the damped Chapter 3 cases (shooting)",
            "The periodic steady state of the Chapter 3 cases with Rayleigh damping, found by "
            "Newton shooting on the one-revolution map: the midpoint deflection over one "
            "crank revolution, and its peak against crank speed for the example's mass ratio.",
        )
    )
    ds.attrs.update(
        damping_ratio=float(spec["damping_ratio"]),
        rayleigh_alpha=base.rayleigh_alpha,
        rayleigh_beta=base.rayleigh_beta,
    )
    return ds
