"""Stability charts: where the largest Floquet multiplier leaves the unit circle."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import xarray as xr

from ..solve.floquet import STABILITY_TOL


def cell_edges(values) -> np.ndarray:
    """Edges of the cells centred on ``values`` (sorted), for ``pcolormesh``.

    Midpoints between neighbours, and half a spacing beyond the ends; a single value gets
    a cell of 10 % of itself (or of 1 at zero), so that a chart of one row still shows.
    """
    v = np.asarray(values, dtype=float)
    if v.size == 1:
        half = 0.05 * (abs(v[0]) or 1.0)
        return np.array([v[0] - half, v[0] + half])
    mid = 0.5 * (v[1:] + v[:-1])
    return np.concatenate([[v[0] - (mid[0] - v[0])], mid, [v[-1] + (v[-1] - mid[-1])]])


def plot_stability_chart(ds: xr.Dataset, name: str):
    """Unstable regions (largest |Floquet multiplier| > 1 + tol) over omega2/omega1 and a
    second parameter, one panel per remaining value; colour: log10 of the largest modulus.

    Parameters
    ----------
    ds : xarray.Dataset
        A stability chart (``flexmech.studies.stability.chart``):
        ``largest_floquet_modulus`` [1] on (``speed_ratio``, ``length_ratio``,
        ``axial_load``) (one panel, at the first length ratio only) or on
        (``speed_ratio``, ``length_ratio``, ``mass_ratio``) (one panel per mass ratio);
        optionally the ``euler_speed_ratio`` attribute [1], drawn as a line.
    name : str
        The chart's name, for the title.

    Returns
    -------
    matplotlib.figure.Figure
        The chart; tol is ``flexmech.solve.floquet.STABILITY_TOL``.
    """
    second = "axial_load" if "axial_load" in ds.dims else "mass_ratio"
    panels = "length_ratio" if second == "mass_ratio" else None
    values = ds[second].values if panels else [None]
    if panels:
        values = ds["mass_ratio"].values
    fig, axes = plt.subplots(
        1, len(values), figsize=(4.6 * len(values), 4), squeeze=False, sharey=True
    )
    for k, value in enumerate(values):
        ax = axes[0, k]
        if panels:
            sub = (
                ds["largest_floquet_modulus"]
                .sel(mass_ratio=value)
                .transpose("length_ratio", "speed_ratio")
            )
            y, ylabel, title = (
                ds["length_ratio"],
                r"length ratio $L_2/L_3$",
                rf"$M_4/M_3$ = {value:g}",
            )
        else:
            sub = (
                ds["largest_floquet_modulus"]
                .isel(length_ratio=0)
                .transpose("axial_load", "speed_ratio")
            )
            y, ylabel = ds["axial_load"], r"axial load $M_4 L_2 \omega_2^2 / P_{Euler}$"
            title = rf"$L_2/L_3$ = {float(ds['length_ratio'][0]):g}"
        # Coloured where unstable only; stable points stay white.
        unstable = sub.values > 1 + STABILITY_TOL
        data = np.ma.masked_where(
            ~unstable | ~np.isfinite(sub.values), np.log10(np.clip(sub.values, 1.0, None))
        )
        mesh = ax.pcolormesh(
            cell_edges(ds["speed_ratio"]),
            cell_edges(y),
            data,
            shading="flat",
            cmap="magma_r",
            vmin=0,
        )
        # The compressive Euler load of the coupler's own inertia: M3 L2 omega2^2 = pi^2 EI/L3^2.
        euler = ds.attrs.get("euler_speed_ratio")
        if euler is not None:
            ax.axvline(euler, color="tab:blue", lw=1, ls="--", label="coupler inertia = Euler load")
            ax.legend(fontsize=7, loc="lower right")
        ax.set_title(title, fontsize=10)
        ax.set_xlabel(r"$\omega_2/\omega_1$")
        if k == 0:
            ax.set_ylabel(ylabel)
        fig.colorbar(mesh, ax=ax, label=r"$\log_{10}$ largest $|\mu|$")
    fig.suptitle(
        f"Stability chart '{name}': coloured where the largest Floquet multiplier exceeds 1 + "
        f"{STABILITY_TOL:g} "
        f"(unstable), white where stable; n = {int(ds['n_masses'])}",
        fontsize=10,
    )
    fig.tight_layout()
    return fig
