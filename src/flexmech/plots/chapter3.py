"""The figures of Chapter 3 (Çömen 2011), each a function of a dataset (3.1: of the config)."""

from __future__ import annotations

import math

import matplotlib.pyplot as plt
import numpy as np
import xarray as xr

from ..io.variables import STATUS_FLAGS
from ..model.mechanism import Mechanism
from ..studies.figures import CHAPTER3, FigureSpec
from .common import LABELS, draw_elastic_link

# The figures' table (their captions and the cases each draws) is shared with the config
# check, which makes sure the grid holds those cases; it is re-exported here.
__all__ = ["CHAPTER3", "FigureSpec", "plot_histories", "plot_mechanism"]


def _fmt(name, value):
    sym, unit = LABELS[name]
    return f"{sym} = {value:g}" + (f" {unit}" if unit else "")


def _select(ds: xr.Dataset, n_masses: int, **values) -> xr.DataArray:
    try:
        return ds["midpoint_deflection"].sel(n_masses=n_masses, **values)
    except KeyError as exc:
        raise ValueError(
            f"the dataset has no case {values} with n_masses = {n_masses}: {exc}"
        ) from None


def _history_axes(ax, xlabel):
    ax.set_xlabel(xlabel)
    ax.set_ylabel("midpoint deflection v(L3/2) [mm]")
    ax.axhline(0.0, color="0.6", lw=0.6)
    ax.grid(True, lw=0.3, alpha=0.5)


def plot_histories(ds: xr.Dataset, spec: FigureSpec, n_masses: int):
    """Midpoint deflection against time, one curve per value of ``spec.vary``.

    When the crank speed varies, the time axis is the common window in which the fastest
    crank completes its revolutions (as in the thesis), and a second panel shows every
    curve against crank angle, so that each completes all its revolutions.

    Parameters
    ----------
    ds : xarray.Dataset
        The Chapter 3 grid (``flexmech.studies.grid.assemble``): ``midpoint_deflection``
        [m], ``status`` and ``failure_crank_angle`` [degree] on the case coordinates.
    spec : FigureSpec
        The figure.
    n_masses : int
        The number of masses whose cases are drawn.

    Returns
    -------
    matplotlib.figure.Figure
        The midpoint deflection [mm] against time [s] (and crank angle [degree]); a
        failed case is named in the legend, not drawn.

    Raises
    ------
    ValueError
        If ``ds`` lacks a case of the figure.
    """
    values = [None] if spec.vary is None else list(ds[spec.vary].values)
    two_panels = spec.vary == "omega2"
    fig, axes = plt.subplots(
        1, 2 if two_panels else 1, figsize=(11 if two_panels else 7, 4.2), squeeze=False
    )
    ax_t = axes[0, 0]
    cycles = float(ds["crank_angle"].values[-1]) / 360.0
    t_end = None
    if two_panels:
        t_end = 2 * math.pi * cycles / max(values)
    for value in values:
        sel = dict(spec.fixed) if value is None else {**spec.fixed, spec.vary: value}
        da = _select(ds, n_masses, **sel)
        label = None if value is None else _fmt(spec.vary, value)
        status = int(ds["status"].sel(n_masses=n_masses, **sel))
        if status != 0:  # a failed case is named in the legend, never drawn as data
            angle = float(ds["failure_crank_angle"].sel(n_masses=n_masses, **sel))
            for ax in axes[0]:
                ax.plot(
                    [],
                    [],
                    " ",
                    label=f"{label or 'case'}: failed at {angle:g}° ({STATUS_FLAGS[status]})",
                )
            continue
        t = da["time"].values
        mm = 1e3 * da.values
        keep = slice(None) if t_end is None else t <= t_end * (1 + 1e-12)
        ax_t.plot(t[keep], mm[keep], lw=1.2, label=label)
        if two_panels:
            axes[0, 1].plot(da["crank_angle"].values, mm, lw=1.2, label=label)
    _history_axes(ax_t, "time t [s]")
    if two_panels:
        ax_t.set_title(
            f"common time window: {cycles:g} revolutions of the fastest crank", fontsize=9
        )
        _history_axes(axes[0, 1], r"crank angle $\theta_2$ [degree]")
        axes[0, 1].set_title(
            f"against crank angle: {cycles:g} revolutions of every curve", fontsize=9
        )
        axes[0, 1].set_xticks(np.arange(0, 360 * cycles + 1, 90))
    if spec.vary != "omega2":
        # One crank speed: crank angle and time are the same axis, as the thesis notes.
        omega2 = spec.fixed["omega2"]
        top = ax_t.secondary_xaxis(
            "top", functions=(lambda t: np.degrees(t * omega2), lambda a: np.radians(a) / omega2)
        )
        top.set_xlabel(r"crank angle $\theta_2$ [degree]")
    for ax in axes[0]:
        if ax.get_legend_handles_labels()[1]:
            ax.legend(fontsize=9)
    case = ", ".join(_fmt(k, v) for k, v in spec.fixed.items())
    fig.suptitle(f"Figure {spec.number}. {spec.caption}\n{case}, n = {n_masses}", fontsize=10)
    fig.tight_layout()
    return fig


def plot_mechanism(mech: Mechanism, theta2_deg: float = 60.0):
    """The slider-crank drawn to scale at crank angle ``theta2_deg``, with its properties.

    Parameters
    ----------
    mech : Mechanism
        The mechanism (its lengths are drawn to scale, its properties listed).
    theta2_deg : float
        Crank angle of the drawing [degree].

    Returns
    -------
    matplotlib.figure.Figure
        Figure 3.1: the linkage [m] with an exaggerated first bending mode, and a table
        of the properties.
    """
    th2 = math.radians(theta2_deg)
    L2, L3 = mech.L2, mech.L3
    A = np.array([L2 * math.cos(th2), L2 * math.sin(th2)])
    # The slider's line is Y = e (docs/conventions.md): L2 sin theta2 + L3 sin theta3 = e.
    e = mech.offset_ratio * L3
    th3 = math.asin(-(L2 * math.sin(th2) - e) / L3)
    B = A + L3 * np.array([math.cos(th3), math.sin(th3)])
    fig, (ax, tx) = plt.subplots(1, 2, figsize=(10, 4.2), gridspec_kw=dict(width_ratios=[1.6, 1]))
    ax.plot(
        [0, A[0]],
        [0, A[1]],
        color="tab:blue",
        lw=4,
        solid_capstyle="round",
        label="crank 2 (rigid)",
    )
    draw_elastic_link(ax, A, B, "coupler 3")
    w, hgt = 0.12 * L3, 0.07 * L3
    ax.add_patch(
        plt.Rectangle((B[0] - w / 2, e - hgt / 2), w, hgt, fc="0.85", ec="k", label="slider 4")
    )
    ax.plot([-0.2 * L3, B[0] + 0.4 * L3], [e - hgt / 2] * 2, color="k", lw=0.8)
    for P, name in ((np.zeros(2), "O"), (A, "A"), (B, "B")):
        ax.plot(*P, "ko", ms=5)
        ax.annotate(name, P, xytext=(6, 6), textcoords="offset points")
    ax.annotate(r"$\theta_2$", (0.25 * L2, 0.08 * L2))
    ax.annotate("X", (B[0] + 0.38 * L3, e - hgt / 2), xytext=(0, 4), textcoords="offset points")
    ax.set_aspect("equal")
    ax.set_xlabel("X [m]")
    ax.set_ylabel("Y [m]")
    ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.28), ncol=2)
    kind = "in-line" if e == 0 else f"offset (e = {mech.offset_ratio:g} L3)"
    ax.set_title(rf"{kind} slider-crank at $\theta_2$ = {theta2_deg:g}°", fontsize=9)
    tx.axis("off")
    lines = [
        rf"$L_3$ = {mech.L3:g} m (coupler length)",
        rf"$L_2$ = {mech.length_ratio:g} $L_3$ = {mech.L2:.4g} m",
        rf"$M_4$ = {mech.mass_ratio:g} $M_3$ = {mech.M4 * 1e3:.4g} g",
        rf"$M_3$ = $\rho b h L_3$ = {mech.M3 * 1e3:.4g} g",
        rf"$E$ = {mech.E:.3g} N/m$^2$",
        rf"$\rho$ = {mech.rho:g} kg/m$^3$",
        rf"$b$ = {mech.b:g} m,  $h$ = {mech.h:g} m",
        rf"$\omega_2$ = {mech.omega2:g} rad/s",
        rf"$EI$ = {mech.EI:.4g} N m$^2$",
        rf"$\omega_1$ = {mech.omega1:.4g} rad/s (pinned-pinned coupler)",
    ]
    tx.text(0.0, 0.95, "\n".join(lines), va="top", fontsize=10, linespacing=1.6)
    fig.suptitle("Figure 3.1. Mechanism with significant properties", fontsize=10)
    fig.tight_layout()
    return fig
