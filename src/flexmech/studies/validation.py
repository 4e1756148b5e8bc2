"""The validation report: how far the lumped model and its integrators can be trusted.

Three checks, each against something independent of the kernel under test:
convergence in n (natural frequencies against the analytic pinned beam; the peak
midpoint deflection with its Richardson limit and observed order), convergence in the
time step of both integrators (observed orders), and the Galerkin discretisation of the
continuous equation (``galerkin``) against the lumped model's n -> infinity limit over
the Chapter 3 grid.
"""

from __future__ import annotations

import itertools

import numpy as np
import xarray as xr

from ..io.provenance import global_attributes
from ..io.variables import label
from ..model.lumped import lumped_frequencies, pinned_beam_frequencies
from ..model.mechanism import Mechanism
from ..solve.drivers import midpoint, run_case
from ..solve.settings import Settings
from ..verification import galerkin
from .config import validation_grid

N_LADDER = (5, 9, 17, 33, 65)


def richardson(coarse: float, fine: float, ratio: float, order: float) -> float:
    """Extrapolated limit of a quantity with error ~ h^order, from h and h/ratio.

    Parameters
    ----------
    coarse, fine : float
        The quantity at h and at h/ratio.
    ratio : float
        The refinement ratio.
    order : float
        The order of the error.
    """
    return fine + (fine - coarse) / (ratio**order - 1.0)


def observed_order(a: float, b: float, c: float, ratio: float) -> float:
    """Order p from three values at h, h/ratio, h/ratio^2: ratio^p = (a - b)/(b - c).

    Parameters
    ----------
    a, b, c : float
        The quantity on three refinements.
    ratio : float
        The refinement ratio.
    """
    return float(np.log(abs(a - b) / abs(b - c)) / np.log(ratio))


def frequency_convergence(mech: Mechanism, ns=N_LADDER, modes: int = 3) -> xr.Dataset:
    """Lumped natural frequencies against the pinned-pinned beam, and their order in n.

    Parameters
    ----------
    mech : Mechanism
        The coupler.
    ns : sequence of int
        The numbers of masses.
    modes : int
        Number of modes.
    """
    exact = pinned_beam_frequencies(mech, modes)
    lumped = np.array([lumped_frequencies(mech.replace(n_masses=n))[:modes] for n in ns])
    err = np.abs(lumped / exact - 1.0)
    # n doubles (nearly: (2n - 1)): the order from successive pairs of spacing 1/n.
    order = np.log(err[:-1] / err[1:]) / np.log(np.array(ns[1:]) / np.array(ns[:-1]))[:, None]
    return xr.Dataset(
        {
            "lumped_frequency": (("n_ladder", "mode"), lumped),
            "analytic_frequency": (("mode",), exact),
            "frequency_error": (("n_ladder", "mode"), err),
            "frequency_order": (("n_pair", "mode"), order),
        },
        coords={
            "n_ladder": np.array(ns, np.int32),
            "mode": np.arange(1, modes + 1, dtype=np.int32),
            "n_pair": np.array(ns[1:], np.int32),
        },
    )


def deflection_convergence(mech: Mechanism, ns=N_LADDER, model: str = "nonlinear") -> xr.Dataset:
    """Peak midpoint deflection over n, its observed order and Richardson limit.

    Parameters
    ----------
    mech : Mechanism
        The case.
    ns : sequence of int
        The numbers of masses (the last three give the order).
    model : str
        "nonlinear" or "linear".
    """
    s = Settings(model=model)
    peaks = np.array(
        [float(np.abs(midpoint(run_case(mech.replace(n_masses=n), s).V)).max()) for n in ns]
    )
    ratio = (ns[-1] - 0.5) / (ns[-2] - 0.5)  # spacing 2l = L3/n: ~2 per step of the ladder
    p = observed_order(peaks[-3], peaks[-2], peaks[-1], ratio)
    limit = richardson(peaks[-2], peaks[-1], ratio, 2.0)
    return xr.Dataset(
        {
            "peak_midpoint_deflection_n": (("n_ladder",), peaks),
            "peak_limit": ((), limit),
            "peak_order_n": ((), p),
        },
        coords={"n_ladder": np.array(ns, np.int32)},
    )


def step_convergence(mech: Mechanism, base: int = 720, levels: int = 5) -> xr.Dataset:
    """Midpoint-deflection error of RK4 and generalized-alpha over halving steps.

    Parameters
    ----------
    mech : Mechanism
        The case.
    base : int
        Steps per revolution of the coarsest run.
    levels : int
        Number of halvings; the reference has 4x the finest steps.
    """
    steps = base * 2 ** np.arange(levels)
    ref = midpoint(run_case(mech, Settings(steps_per_cycle=int(steps[-1] * 4))).V)
    err = {}
    for integrator in ("rk4", "generalized-alpha"):
        err[integrator] = (
            np.array(
                [
                    np.abs(
                        midpoint(
                            run_case(
                                mech, Settings(integrator=integrator, steps_per_cycle=int(k))
                            ).V
                        )
                        - ref
                    ).max()
                    for k in steps
                ]
            )
            / np.abs(ref).max()
        )
    data = {f"step_error_{k.replace('-', '_')}": (("steps",), v) for k, v in err.items()}
    for k, v in err.items():
        ok = v > 1e-13  # below, rounding: no order to read
        pairs = np.log2(v[:-1] / v[1:])[ok[1:]]
        data[f"step_order_{k.replace('-', '_')}"] = ((), float(pairs[-1]) if pairs.size else np.nan)
    return xr.Dataset(data, coords={"steps": steps.astype(np.int32)})


#: Galerkin modes and tolerance: 6 modes are within 4e-5 of 12 on the example's history.
GALERKIN_MODES = 6
GALERKIN_RTOL = 1e-7


def galerkin_comparison(mech: Mechanism, grid: dict, ns=(31, 63)) -> xr.Dataset:
    """Midpoint deflection: Galerkin against the lumped Richardson limit (linear models).

    Parameters
    ----------
    mech : Mechanism
        The fixed mechanism fields.
    grid : dict
        Lists of omega2 [rad/s], mass_ratio, length_ratio: every combination is compared.
    ns : tuple of int
        The two numbers of masses of the Richardson limit (order 2).

    Returns
    -------
    xarray.Dataset
        Both histories over two revolutions, their peaks and the largest difference per case.
    """
    keys = ("omega2", "mass_ratio", "length_ratio")
    shape = [len(grid[k]) for k in keys]
    theta = np.arange(0, 721, 1.0)
    g_hist, l_hist = np.empty((*shape, theta.size)), np.empty((*shape, theta.size))
    ratio = (ns[1] - 0.5) / (ns[0] - 0.5)
    for idx in itertools.product(*(range(s) for s in shape)):
        case = mech.replace(**{k: grid[k][i] for k, i in zip(keys, idx)})
        g_hist[idx] = galerkin.midpoint_history(case, theta, GALERKIN_MODES, rtol=GALERKIN_RTOL)
        coarse, fine = (
            midpoint(run_case(case.replace(n_masses=n), Settings(model="linear")).V) for n in ns
        )
        l_hist[idx] = richardson(coarse, fine, ratio, 2.0)
    peak = np.abs(l_hist).max(-1)
    dims = (*keys, "crank_angle")
    ds = xr.Dataset(
        {
            "galerkin_midpoint_deflection": (dims, g_hist),
            "lumped_limit_midpoint_deflection": (dims, l_hist),
            "galerkin_peak": (keys, np.abs(g_hist).max(-1)),
            "lumped_limit_peak": (keys, peak),
            "galerkin_lumped_difference": (keys, np.abs(g_hist - l_hist).max(-1) / peak),
        },
        coords={k: np.asarray(grid[k], float) for k in keys}
        | {"crank_angle": theta, "galerkin_modes": np.int32(GALERKIN_MODES)},
        attrs=global_attributes(
            "flexmech validation: Galerkin discretisation against the lumped model",
            "The midpoint deflection of the linear model by a second discretisation, "
            "Galerkin on the pinned beam's sine modes, against the lumped model's Richardson "
            "limit n -> infinity, and the largest difference relative to the peak.",
        ),
    )
    return label(ds)  # a file of its own in the workflow (results/validation/)


def galerkin_part(config: dict, index: int) -> xr.Dataset:
    """The Galerkin comparison at the ``index``-th crank speed of the validation grid.

    The validation grid is the config's ``validation.grid`` over its ``grid`` (one workflow
    job per speed: the Galerkin model is plain scipy, ~1.4 s a case).

    Parameters
    ----------
    config : dict
        The validated config.
    index : int
        The crank speed.
    """
    base = validation_grid(config)
    return galerkin_comparison(
        Mechanism(**config["mechanism"]), {**base, "omega2": [base["omega2"][index]]}
    )


def convergence(config: dict) -> xr.Dataset:
    """The convergence studies of the report (the thesis example mechanism of the config)."""
    mech = Mechanism(**config["mechanism"])
    # Labelled here too, not only in ``finish``: this part is a file of its own.
    ds = label(
        xr.merge(
            [
                frequency_convergence(mech),
                deflection_convergence(mech),
                step_convergence(mech.replace(n_masses=9)),
            ]
        )
    )
    ds.attrs.update(
        global_attributes(
            "flexmech validation: convergence in n and in the time step",
            "Convergence of the lumped model of the thesis example: its natural frequencies "
            "at rest against the pinned Euler-Bernoulli beam, its peak midpoint deflection "
            "against the number of masses n with the Richardson limit, and the error of RK4 "
            "and generalized-alpha against the time step, with the observed orders.",
        )
    )
    return ds


def finish(parts: list[xr.Dataset]) -> xr.Dataset:
    """Merge the report's parts and label them."""
    ds = xr.merge([p.drop_attrs() for p in parts], compat="no_conflicts", join="outer")
    label(ds)
    ds.attrs.update(
        global_attributes(
            "flexmech validation: convergence and a second discretisation",
            "The validation report of flexmech: convergence of the lumped model in the "
            "number of masses and in the time step (natural frequencies, peak midpoint "
            "deflection, RK4 and generalized-alpha errors, observed orders), and a second "
            "discretisation, Galerkin on sine modes, against the lumped model's limit.",
        )
    )
    return ds


def table(ds: xr.Dataset) -> str:
    """The report's numbers as a small CSV table."""
    rows = [("check", "value", "expected")]
    for mode in ds["mode"].values:
        rows.append(
            (
                f"order in n, frequency of mode {mode}",
                f"{float(ds['frequency_order'].sel(mode=mode)[-1]):.3f}",
                "2",
            )
        )
    rows.append(("order in n, peak midpoint deflection", f"{float(ds['peak_order_n']):.3f}", "2"))
    rows.append(("Richardson limit of the peak [m]", f"{float(ds['peak_limit']):.6g}", ""))
    rows.append(("order in dt, RK4", f"{float(ds['step_order_rk4']):.3f}", "4"))
    rows.append(
        ("order in dt, generalized-alpha", f"{float(ds['step_order_generalized_alpha']):.3f}", "2")
    )
    d = ds["galerkin_lumped_difference"]
    rows.append(
        (
            "Galerkin vs lumped limit, largest difference over the grid",
            f"{float(d.max()):.2e}",
            "small",
        )
    )
    return "\n".join(",".join(r) for r in rows) + "\n"
