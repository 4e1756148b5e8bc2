"""The validation report's figure and the steady-state figure."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import xarray as xr


def plot_validation(ds: xr.Dataset):
    """The validation report in four panels: n, dt, and the Galerkin discretisation.

    Parameters
    ----------
    ds : xarray.Dataset
        The validation report (``flexmech.studies.validation``): frequency errors by
        ``n_ladder`` and ``mode``, peak deflections by n [m] with their Richardson
        limit, step errors by ``steps``, and the Galerkin and lumped-limit midpoint
        histories [m] on the Chapter 3 grid.

    Returns
    -------
    matplotlib.figure.Figure
        Natural frequency errors, peak deflection against n [mm], step errors, and the
        midpoint history of the thesis example by both discretisations [mm].
    """
    fig, ax = plt.subplots(2, 2, figsize=(11, 8))
    a = ax[0, 0]
    n = ds["n_ladder"].values
    for mode in ds["mode"].values:
        a.loglog(n, ds["frequency_error"].sel(mode=mode), "o-", label=f"mode {mode}")
    a.loglog(
        n,
        float(ds["frequency_error"].isel(mode=0)[0]) * (n / n[0]) ** -2.0,
        "k--",
        lw=0.8,
        label="slope -2",
    )
    a.set_xlabel("number of lumped masses n")
    a.set_ylabel("relative error of the natural frequency")
    a.set_title("natural frequencies against the pinned-pinned beam", fontsize=9)
    a.legend(fontsize=8)
    b = ax[0, 1]
    b.semilogx(n, 1e3 * ds["peak_midpoint_deflection_n"], "o-", label="lumped model")
    b.axhline(
        1e3 * float(ds["peak_limit"]),
        color="k",
        ls="--",
        lw=0.8,
        label=f"Richardson limit {1e3 * float(ds['peak_limit']):.4f} mm (order "
        f"{float(ds['peak_order_n']):.2f})",
    )
    b.set_xlabel("number of lumped masses n")
    b.set_ylabel("peak |midpoint deflection| [mm]")
    b.set_title("the thesis example, two revolutions", fontsize=9)
    b.legend(fontsize=8)
    c = ax[1, 0]
    steps = ds["steps"].values
    for key, label, p in (("rk4", "RK4", 4), ("generalized_alpha", "generalized-alpha", 2)):
        e = ds[f"step_error_{key}"]
        c.loglog(
            steps, e, "o-", label=f"{label} (observed order {float(ds[f'step_order_{key}']):.2f})"
        )
        c.loglog(steps, float(e[0]) * (steps / steps[0]) ** -float(p), "k:", lw=0.8)
    c.set_xlabel("steps per revolution")
    c.set_ylabel("max relative error of the midpoint deflection")
    c.set_title("time step, n = 9 (dotted: slopes -4 and -2)", fontsize=9)
    c.legend(fontsize=8)
    d = ax[1, 1]
    ex = dict(omega2=50.0, mass_ratio=0.25, length_ratio=0.5)
    sel = {k: v for k, v in ex.items() if v in ds[k].values}
    if len(sel) == 3:
        d.plot(
            ds["crank_angle"],
            1e3 * ds["lumped_limit_midpoint_deflection"].sel(sel),
            lw=2,
            label="lumped, n -> infinity",
        )
        d.plot(
            ds["crank_angle"],
            1e3 * ds["galerkin_midpoint_deflection"].sel(sel),
            "--",
            lw=1.2,
            label=f"Galerkin, {int(ds['galerkin_modes'])} sine modes",
        )
    worst = float(ds["galerkin_lumped_difference"].max())
    d.set_title(
        f"second discretisation (linear model); largest difference over the grid {worst:.1e}",
        fontsize=9,
    )
    d.set_xlabel(r"crank angle $\theta_2$ [degree]")
    d.set_ylabel("midpoint deflection [mm]")
    d.legend(fontsize=8)
    fig.suptitle("Validation of the lumped-mass model and its integrators", fontsize=11)
    fig.tight_layout()
    return fig


def plot_steady_state(ds: xr.Dataset):
    """Steady-state midpoint deflection over a revolution for the Chapter 3 cases, one
    panel per mass ratio (speeds and length ratios as curves), and its peak against omega2.

    Parameters
    ----------
    ds : xarray.Dataset
        The steady-state dataset (``flexmech.studies.steady``):
        ``steady_midpoint_deflection`` [m] on (omega2, mass_ratio, length_ratio,
        crank_angle), ``steady_peak_midpoint_deflection`` [m] on (``peak_speed``,
        length_ratio), and the ``damping_ratio`` attribute [1].

    Returns
    -------
    matplotlib.figure.Figure
        One panel per mass ratio [mm] and the peak curve [mm].
    """
    mus = ds["mass_ratio"].values
    fig, axes = plt.subplots(1, len(mus) + 1, figsize=(4.2 * (len(mus) + 1), 4.2), squeeze=False)
    styles = ["-", "--", ":"]
    for k, mu in enumerate(mus):
        ax = axes[0, k]
        for i, w in enumerate(ds["omega2"].values):
            for j, lam in enumerate(ds["length_ratio"].values):
                ax.plot(
                    ds["crank_angle"],
                    1e3
                    * ds["steady_midpoint_deflection"].sel(
                        omega2=w, mass_ratio=mu, length_ratio=lam
                    ),
                    ls=styles[j % 3],
                    color=f"C{i}",
                    lw=1.1,
                    label=rf"$\omega_2$ = {w:g}, $L_2/L_3$ = {lam:g}",
                )
        ax.set_title(rf"$M_4/M_3$ = {mu:g}", fontsize=10)
        ax.set_xlabel(r"crank angle $\theta_2$ [degree]")
        ax.set_xticks(np.arange(0, 361, 90))
        ax.grid(True, lw=0.3, alpha=0.5)
        if k == 0:
            ax.set_ylabel("steady-state midpoint deflection [mm]")
            ax.legend(fontsize=6, ncol=1)
    ax = axes[0, -1]
    for lam in ds["length_ratio"].values:
        ax.plot(
            ds["peak_speed"],
            1e3 * ds["steady_peak_midpoint_deflection"].sel(length_ratio=lam),
            label=rf"$L_2/L_3$ = {lam:g}",
        )
    ax.set_xlabel(r"crank speed $\omega_2$ [rad/s]")
    ax.set_ylabel("peak steady-state |midpoint deflection| [mm]")
    ax.set_title("peak against crank speed (mass ratio of the example)", fontsize=9)
    ax.legend(fontsize=8)
    ax.grid(True, lw=0.3, alpha=0.5)
    fig.suptitle(
        f"Steady state of the damped coupler (damping ratio {ds.attrs['damping_ratio']:g}, "
        f"n = {int(ds['n_masses'])}), found by shooting",
        fontsize=10,
    )
    fig.tight_layout()
    return fig
