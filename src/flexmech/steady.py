"""The periodic steady state of a damped coupler, by shooting.

With damping the response settles, after the start-up transient, on a motion of period
one revolution: y(T) = y(0) for the state y = (v, dv) at theta2 = 0. Shooting finds
that y(0) by Newton's method on the one-revolution map P: solve (J - I) dy = -(P(y) - y)
with J = dP/dy by finite differences, all 2n + 1 runs of an iteration in one lockstep
RK4 call. The result is compared with simply integrating many revolutions from rest.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from .dataset import case_dataset, global_attributes, label, midpoint
from .parameters import Mechanism, ParameterError
from .solver import Settings, SolverError, resolve_steps, revolution, run_case


def shoot(mech: Mechanism, settings: Settings | None = None, tol: float = 1e-10, max_iter: int = 20):
    """(v0, vd0, residuals): the periodic state at theta2 = 0 and |P(y) - y| per iteration
    (scaled by L3 and L3 omega1, relative to the largest state)."""
    settings = settings or Settings()
    steps = resolve_steps(mech, settings)
    n = mech.n_masses
    sv, svd = mech.L3, mech.L3 * mech.omega1
    y = np.zeros(2 * n)  # scaled (v/sv, dv/svd); Newton from rest
    eps = 1e-6
    residuals = []
    for _ in range(max_iter):
        cols = np.repeat(y[:, None], 2 * n + 1, axis=1)
        cols[np.arange(2 * n), np.arange(1, 2 * n + 1)] += eps
        try:
            v, vd = revolution(mech, cols[:n] * sv, cols[n:] * svd, steps, settings.model == "nonlinear")
        except SolverError as exc:
            raise ParameterError(f"shooting: {exc}") from None
        P = np.vstack([v / sv, vd / svd])
        r = P[:, 0] - y
        residuals.append(float(np.abs(r).max() / max(np.abs(P[:, 0]).max(), 1e-300)))
        if residuals[-1] <= tol:
            return y[:n] * sv, y[n:] * svd, residuals
        J = (P[:, 1:] - P[:, :1]) / eps
        y = y + np.linalg.solve(J - np.eye(2 * n), -r)
    raise ParameterError(
        f"shooting did not converge in {max_iter} iterations (last residual {residuals[-1]:.2e}): "
        "is the case damped and stable?"
    )


def steady_state_dataset(mech: Mechanism, settings: Settings | None = None) -> xr.Dataset:
    """One revolution of the periodic steady state, labelled like a case dataset."""
    settings = Settings(**{**(settings or Settings()).as_dict(), "cycles": 1.0})
    v0, vd0, residuals = shoot(mech, settings)
    ds = case_dataset(mech, settings, run_case(mech, settings, v0, vd0))
    ds.attrs.update(
        title="flexmech steady state: one revolution of the periodic response (shooting)",
        shooting_iterations=np.int32(len(residuals)),
        shooting_residuals=np.array(residuals),
        initial_conditions="periodic: the state at theta2 = 0 found by Newton shooting on the one-revolution map",
    )
    return ds


def settled(mech: Mechanism, settings: Settings | None = None, tol: float = 1e-9, max_cycles: int = 400):
    """Integrate from rest until two successive revolutions differ by < tol (relative):
    the brute-force steady state; returns (last revolution's midpoint, revolutions)."""
    settings = settings or Settings()
    state_v, state_vd = None, None
    previous = None
    for k in range(1, max_cycles + 1):
        run = run_case(mech, Settings(**{**settings.as_dict(), "cycles": 1.0}), state_v, state_vd)
        mid = midpoint(run.V)
        state_v, state_vd = run.V[-1], run.VD[-1]
        if previous is not None and np.abs(mid - previous).max() <= tol * np.abs(mid).max():
            return mid, k
        previous = mid
    raise ParameterError(f"no steady state within {max_cycles} revolutions")


def chapter3(config: dict) -> xr.Dataset:
    """Steady-state midpoint deflection over a revolution for the Chapter 3 cases, and its
    peak against omega2 (config ``steady_state``: damping_ratio, n_masses, peak_speeds)."""
    from .sweep import axis

    spec = config["steady_state"]
    base = Mechanism(**config["mechanism"], n_masses=spec.get("n_masses", 9)).with_damping_ratio(spec["damping_ratio"])
    grid = config["grid"]
    s = Settings(cycles=1.0, samples_per_cycle=360)
    keys = ("omega2", "mass_ratio", "length_ratio")
    shape = [len(grid[k]) for k in keys]
    hist = np.empty((*shape, 361))
    iterations = np.zeros(shape, np.int32)
    def periodic(mech):
        # A case without a steady state (unstable, or shooting does not converge) is NaN:
        # kept in place, never drawn as data; 0 iterations.
        try:
            v0, vd0, residuals = shoot(mech, s)
            return midpoint(run_case(mech, s, v0, vd0).V), len(residuals)
        except (ParameterError, SolverError):
            return np.full(361, np.nan), 0

    for idx in np.ndindex(*shape):
        mech = base.replace(**{k: grid[k][i] for k, i in zip(keys, idx)}).with_damping_ratio(spec["damping_ratio"])
        hist[idx], iterations[idx] = periodic(mech)
    speeds = axis("omega2", spec["peak_speeds"])
    peaks = np.empty((speeds.size, len(grid["length_ratio"])))
    for i, w in enumerate(speeds):
        for j, lam in enumerate(grid["length_ratio"]):
            mech = base.replace(omega2=float(w), length_ratio=lam).with_damping_ratio(spec["damping_ratio"])
            peaks[i, j] = np.abs(periodic(mech)[0]).max()
    ds = xr.Dataset(
        {
            "steady_midpoint_deflection": ((*keys, "crank_angle"), hist),
            "steady_peak_midpoint_deflection": (("peak_speed", "length_ratio"), peaks),
            "shooting_iterations": (keys, iterations),
        },
        coords={k: np.asarray(grid[k], float) for k in keys}
        | {"crank_angle": np.arange(0, 361, 1.0), "peak_speed": speeds, "n_masses": np.int32(base.n_masses)},
    )
    label(
        ds,
        {
            "steady_midpoint_deflection": ("m", "midpoint deflection over one revolution of the periodic steady state"),
            "steady_peak_midpoint_deflection": ("m", "peak |midpoint deflection| of the steady state, mass ratio of the example"),
            "peak_speed": ("rad/s", "crank speed omega2 of the peak curve"),
            "shooting_iterations": ("1", "Newton iterations of the shooting to a residual of 1e-10 (0: no steady state)"),
        },
    )
    ds["crank_angle"].attrs["long_name"] = "crank angle theta2 over one revolution of the steady state"
    ds.attrs.update(global_attributes("flexmech steady state of the damped Chapter 3 cases (shooting)"))
    ds.attrs.update(damping_ratio=float(spec["damping_ratio"]), rayleigh_alpha=base.rayleigh_alpha, rayleigh_beta=base.rayleigh_beta)
    return ds
