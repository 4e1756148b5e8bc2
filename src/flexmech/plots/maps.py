"""Design maps of a sweep: peak deflection and stress over omega2 and a geometry ratio."""

from __future__ import annotations

import json
import textwrap

import matplotlib.pyplot as plt
import numpy as np
import xarray as xr
from matplotlib.colors import LogNorm

from ..studies.sweep import geometry_bands, grid, map_axis
from .common import LABELS

#: The Chapter 3 grid, marked on the slider-crank's maps over (omega2, L2/L3).
CHAPTER3_SPEEDS = (40.0, 50.0, 60.0)
CHAPTER3_LENGTH_RATIOS = (0.3, 0.4, 0.5)

#: How far past the swept range a map looks for the boundaries of its geometry, as a
#: fraction of the range: a boundary found there is drawn, with the band beyond it.
BOUNDARY_REACH = 0.5


#: Peaks spanning more than this ratio are coloured on a log scale (near a toggle the
#: four-bar's grow a hundredfold, which would leave the rest of a linear map one colour).
LOG_SPAN = 30.0


def _norm(data):
    positive = data.compressed()[data.compressed() > 0]
    if positive.size and positive.max() > LOG_SPAN * positive.min():
        return LogNorm(positive.min(), positive.max())
    return None


def _drawn_bands(summary: xr.Dataset, name: str, values: np.ndarray):
    """The geometry bands near the swept range, and the vertical limits that show them."""
    lo, hi = float(values.min()), float(values.max())
    span = hi - lo if hi > lo else abs(hi) or 1.0
    reach = (max(lo - BOUNDARY_REACH * span, 1e-6), hi + BOUNDARY_REACH * span)
    bands = geometry_bands(summary, name, *reach)
    cuts = [b[1] for b in bands[:-1]]
    # A margin of one cell beyond the data, widened to the nearest boundaries found.
    cell = span / max(len(values) - 1, 1)
    low = min([lo - cell] + [c - 0.15 * span for c in cuts if c < lo])
    high = max([hi + cell] + [c + 0.15 * span for c in cuts if c > hi])
    return bands, (max(low, reach[0]), min(high, reach[1]))


def _draw_bands(ax, bands, limits, label_bands: bool) -> None:
    for start, stop, label in bands:
        if stop < limits[0] or start > limits[1]:
            continue
        if label == "no full turn":
            ax.axhspan(start, stop, fc="none", ec="0.35", hatch="//", lw=0)
        if label_bands:
            mid = 0.5 * (max(start, limits[0]) + min(stop, limits[1]))
            ax.annotate(
                label,
                (0.98, mid),
                xycoords=("axes fraction", "data"),
                ha="right",
                va="center",
                fontsize=7,
                color="k",
                bbox=dict(fc="w", ec="none", alpha=0.7, pad=1),
            )
    for _, stop, _ in bands[:-1]:
        if limits[0] <= stop <= limits[1]:
            ax.axhline(stop, color="k", lw=1.0, ls="--")


def plot_design_map(summary: xr.Dataset, name: str):
    """Maps of peak midpoint deflection and peak bending stress over omega2 and the
    sweep's geometry ratio (``studies.sweep.map_axis``: L2/L3, else L4/L3, L1/L3, e/L3),
    one column per mass ratio, with omega2/omega1 on the top axis. The boundaries of the
    geometry near the swept range are drawn as dashed lines: where the crank stops
    turning fully (the band beyond hatched) and, for the four-bar, where its Grashof
    class changes, each band named. The slider-crank's maps over L2/L3 mark the Chapter
    3 cases. Failed cases are left blank (grey), never coloured as data.

    Parameters
    ----------
    summary : xarray.Dataset
        A sweep's summary on ``case`` (``flexmech.studies.sweep``): at least
        ``peak_midpoint_deflection`` [m], ``peak_bending_stress`` [Pa] (or a rigid
        coupler's elastic rocker's, ``peak_rocker_*``) and
        ``first_natural_frequency`` [rad/s], with omega2 and a geometry ratio swept, and
        the ``sweep`` attribute. Any other swept axis is held at its first value.
    name : str
        The sweep's name, for the title.

    Returns
    -------
    matplotlib.figure.Figure
        Two rows (deflection [mm], stress [MPa]) per elastic link (an elastic rocker's:
        ``peak_rocker_*``), by one column per mass ratio.
    """
    g = grid(summary)
    y_name = map_axis(dict(g.sizes))
    for k in [d for d in g.dims if d not in ("omega2", y_name, "mass_ratio")]:
        g = g.isel({k: 0})
    linkage = json.loads(summary.attrs["sweep"])["linkage"]
    bands, limits = _drawn_bands(summary, y_name, g[y_name].values)
    mus = g["mass_ratio"].values if "mass_ratio" in g.dims else [None]
    fields = [
        (var, scale, label)
        for var, scale, label in (
            ("peak_midpoint_deflection", 1e3, "peak |midpoint deflection| [mm]"),
            ("peak_bending_stress", 1e-6, "peak |bending stress| [MPa]"),
            ("peak_rocker_midpoint_deflection", 1e3, "rocker: peak |midpoint deflection| [mm]"),
            ("peak_rocker_bending_stress", 1e-6, "rocker: peak |bending stress| [MPa]"),
        )
        if var in g
    ]
    fig, axes = plt.subplots(
        len(fields),
        len(mus),
        figsize=(4.2 * len(mus), 3.5 * len(fields)),
        squeeze=False,
        sharex=True,
        sharey=True,
    )
    # The first elastic link's omega1: the coupler's, a rigid coupler's elastic rocker's.
    first = "first_natural_frequency"
    omega1 = float(g[first if first in g else f"rocker_{first}"].mean())
    marks = linkage == "slider-crank" and y_name == "length_ratio"
    for col, mu in enumerate(mus):
        sub = g if mu is None else g.sel(mass_ratio=mu)
        for row, (var, scale, label) in enumerate(fields):
            ax = axes[row, col]
            ax.set_facecolor("0.8")
            data = np.ma.masked_invalid((sub[var] * scale).transpose(y_name, "omega2").values)
            mesh = ax.pcolormesh(
                sub["omega2"],
                sub[y_name],
                data,
                shading="nearest",
                cmap="viridis",
                norm=_norm(data),
            )
            fig.colorbar(mesh, ax=ax, label=label)
            _draw_bands(ax, bands, limits, label_bands=linkage != "slider-crank")
            ax.set_ylim(*limits)
            if marks:
                w, lam = np.meshgrid(CHAPTER3_SPEEDS, CHAPTER3_LENGTH_RATIOS)
                ax.plot(w.ravel(), lam.ravel(), "wx", ms=6, mew=1.5, label="Chapter 3 cases")
            if row == 0:
                ax.set_title("" if mu is None else rf"$M_4/M_3$ = {mu:g}", fontsize=10)
                top = ax.secondary_xaxis(
                    "top", functions=(lambda x: x / omega1, lambda r: r * omega1)
                )
                top.set_xlabel(r"$\omega_2/\omega_1$")
            if row == len(fields) - 1:
                ax.set_xlabel(r"crank speed $\omega_2$ [rad/s]")
            if col == 0:
                ax.set_ylabel(f"length ratio {LABELS[y_name][0]}")
    if marks:
        axes[0, 0].legend(fontsize=8, loc="upper left")
    n = int(summary["n_masses"].values.ravel()[0]) if "n_masses" in summary.coords else 0
    title = (
        f"Design map of sweep '{name}' ({linkage}): peak deflection and stress (n = {n}, "
        f"omega1 = {omega1:.4g} rad/s); dashed: where the crank stops turning fully or the "
        "linkage's class changes"
    )
    # Wrapped to the figure's width: a map of one column is narrower than its title.
    fig.suptitle("\n".join(textwrap.wrap(title, 48 * len(mus))), fontsize=10)
    fig.tight_layout()
    return fig
