"""Design maps of a sweep: peak deflection and stress over (omega2, L2/L3)."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import xarray as xr

from ..studies.sweep import grid

#: The Chapter 3 grid, marked on the design maps.
CHAPTER3_SPEEDS = (40.0, 50.0, 60.0)
CHAPTER3_LENGTH_RATIOS = (0.3, 0.4, 0.5)


def plot_design_map(summary: xr.Dataset, name: str):
    """Maps of peak midpoint deflection and peak bending stress over (omega2, L2/L3), one
    column per mass ratio, with omega2/omega1 on the top axis and the Chapter 3 cases
    marked. Failed cases are left blank (grey), never coloured as data.

    Parameters
    ----------
    summary : xarray.Dataset
        A sweep's summary on ``case`` (``flexmech.studies.sweep``): at least
        ``peak_midpoint_deflection`` [m], ``peak_bending_stress`` [Pa] and
        ``first_natural_frequency`` [rad/s], with omega2 and length_ratio swept. Any
        other swept axis is held at its first value.
    name : str
        The sweep's name, for the title.

    Returns
    -------
    matplotlib.figure.Figure
        Two rows (deflection [mm], stress [MPa]) by one column per mass ratio.
    """
    g = grid(summary)
    for k in [d for d in g.dims if d not in ("omega2", "length_ratio", "mass_ratio")]:
        g = g.isel({k: 0})
    mus = g["mass_ratio"].values if "mass_ratio" in g.dims else [None]
    fields = [
        ("peak_midpoint_deflection", 1e3, "peak |midpoint deflection| [mm]"),
        ("peak_bending_stress", 1e-6, "peak |bending stress| [MPa]"),
    ]
    fig, axes = plt.subplots(
        2, len(mus), figsize=(4.2 * len(mus), 7), squeeze=False, sharex=True, sharey=True
    )
    omega1 = float(g["first_natural_frequency"].mean())
    for col, mu in enumerate(mus):
        sub = g if mu is None else g.sel(mass_ratio=mu)
        for row, (var, scale, label) in enumerate(fields):
            ax = axes[row, col]
            ax.set_facecolor("0.8")
            data = (sub[var] * scale).transpose("length_ratio", "omega2")
            mesh = ax.pcolormesh(
                sub["omega2"],
                sub["length_ratio"],
                np.ma.masked_invalid(data.values),
                shading="nearest",
                cmap="viridis",
            )
            fig.colorbar(mesh, ax=ax, label=label)
            w, lam = np.meshgrid(CHAPTER3_SPEEDS, CHAPTER3_LENGTH_RATIOS)
            ax.plot(w.ravel(), lam.ravel(), "wx", ms=6, mew=1.5, label="Chapter 3 cases")
            if row == 0:
                ax.set_title("" if mu is None else rf"$M_4/M_3$ = {mu:g}", fontsize=10)
                top = ax.secondary_xaxis(
                    "top", functions=(lambda x: x / omega1, lambda r: r * omega1)
                )
                top.set_xlabel(r"$\omega_2/\omega_1$")
            if row == 1:
                ax.set_xlabel(r"crank speed $\omega_2$ [rad/s]")
            if col == 0:
                ax.set_ylabel(r"length ratio $L_2/L_3$")
    axes[0, 0].legend(fontsize=8, loc="upper left")
    n = int(summary["n_masses"].values.ravel()[0]) if "n_masses" in summary.coords else 0
    fig.suptitle(
        f"Design map of sweep '{name}': peak deflection and stress (n = {n}, omega1 = "
        f"{omega1:.4g} rad/s)",
        fontsize=10,
    )
    fig.tight_layout()
    return fig
