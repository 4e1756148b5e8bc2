"""The four-bar study's figures: the mechanism (of the config), the coupler's midpoint
deflection at a few speeds (of the study's dataset)."""

from __future__ import annotations

import math

import matplotlib.pyplot as plt
import numpy as np
import xarray as xr

from ..core.four_bar.kinematics import angles
from ..io.variables import STATUS_FLAGS
from ..model.four_bar import BRANCHES, FourBar
from .common import draw_elastic_link


def joints(mech: FourBar, theta2: float) -> dict:
    """The pins of the rigid four-bar at a crank angle.

    Parameters
    ----------
    mech : FourBar
        The four-bar.
    theta2 : float
        Crank angle [rad].

    Returns
    -------
    dict
        ``"O2"``, ``"A"``, ``"B"``, ``"O4"``: each pin's position (X, Y) [m].
    """
    L1, L2, L3, L4 = mech.lengths
    theta3, _ = angles(theta2, L1, L2, L3, L4, BRANCHES[mech.branch])
    A = L2 * np.array([math.cos(theta2), math.sin(theta2)])
    return {
        "O2": np.zeros(2),
        "A": A,
        "B": A + L3 * np.array([math.cos(theta3), math.sin(theta3)]),
        "O4": np.array([L1, 0.0]),
    }


def plot_four_bar(mech: FourBar, theta2_deg: float = 60.0):
    """The four-bar drawn to scale at crank angle ``theta2_deg``, with its properties (as
    Figure 3.1 draws the slider-crank).

    Parameters
    ----------
    mech : FourBar
        The four-bar (its lengths drawn to scale, its properties listed).
    theta2_deg : float
        Crank angle of the drawing [degree].

    Returns
    -------
    matplotlib.figure.Figure
        The linkage [m] (the coupler bowed in an exaggerated first mode) and a table of
        the properties.
    """
    p = joints(mech, math.radians(theta2_deg))
    L1, L2, L3, L4 = mech.lengths
    fig, (ax, tx) = plt.subplots(1, 2, figsize=(10, 4.4), gridspec_kw=dict(width_ratios=[1.6, 1]))
    ax.plot(
        *zip(p["O2"], p["A"]),
        color="tab:blue",
        lw=4,
        solid_capstyle="round",
        label="crank 2 (rigid)",
    )
    draw_elastic_link(ax, p["A"], p["B"], "coupler 3")
    if mech.rocker_elastic:
        draw_elastic_link(ax, p["O4"], p["B"], "rocker 4", color="tab:green")
    else:
        ax.plot(
            *zip(p["O4"], p["B"]),
            color="tab:green",
            lw=4,
            solid_capstyle="round",
            label="rocker 4 (rigid)",
        )
    ax.plot(*zip(p["O2"], p["O4"]), color="k", lw=0.8, ls=":", label="ground 1")
    for name, point in p.items():
        ax.plot(*point, "ko", ms=5)
        ax.annotate(name, point, xytext=(6, 6), textcoords="offset points")
    ax.set_aspect("equal")
    ax.set_xlabel("X [m]")
    ax.set_ylabel("Y [m]")
    ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.22), ncol=2)
    ax.set_title(
        rf"four-bar ({mech.branch} branch, a {mech.grashof}) at $\theta_2$ = {theta2_deg:g}°",
        fontsize=9,
    )
    tx.axis("off")
    lines = [
        rf"$L_3$ = {L3:g} m (coupler length)",
        rf"$L_1$ = {mech.ground_ratio:g} $L_3$ = {L1:.4g} m (ground)",
        rf"$L_2$ = {mech.length_ratio:g} $L_3$ = {L2:.4g} m (crank)",
        rf"$L_4$ = {mech.rocker_ratio:g} $L_3$ = {L4:.4g} m (rocker)",
        (
            rf"$M_4$ = {mech.M4 * 1e3:.4g} g, $n_4$ = {mech.rocker_n_masses} (elastic rocker)"
            if mech.rocker_elastic
            else rf"$M_4$ = {mech.mass_ratio:g} $M_3$ = {mech.M4 * 1e3:.4g} g (rocker)"
        ),
        rf"$I_4$ = {mech.I4 / (mech.M4 * L4**2):.4g} $M_4 L_4^2$ = {mech.I4:.4g} kg m$^2$",
        rf"$M_3$ = $\rho b h L_3$ = {mech.M3 * 1e3:.4g} g",
        rf"$E$ = {mech.E:.3g} N/m$^2$,  $\rho$ = {mech.rho:g} kg/m$^3$",
        rf"$b$ = {mech.b:g} m,  $h$ = {mech.h:g} m",
        rf"$EI$ = {mech.EI:.4g} N m$^2$",
        rf"$\omega_1$ = {mech.omega1:.4g} rad/s (pinned-pinned coupler)",
    ]
    tx.text(0.0, 0.95, "\n".join(lines), va="top", fontsize=10, linespacing=1.6)
    rocker = "an elastic rocker" if mech.rocker_elastic else "a rigid rocker"
    fig.suptitle(f"The four-bar with an elastic coupler, {rocker}, and its properties", fontsize=10)
    fig.tight_layout()
    return fig


#: The links a study's histories may hold: (variable, the axis label).
LINKS = (
    ("midpoint_deflection", "coupler midpoint deflection v(L3/2) [mm]"),
    ("rocker_midpoint_deflection", "rocker midpoint deflection w(L4/2) [mm]"),
)


def plot_four_bar_histories(ds: xr.Dataset):
    """The links' midpoint deflections against crank angle, one curve per crank speed: the
    coupler's, and beside it the rocker's when it is elastic.

    Parameters
    ----------
    ds : xarray.Dataset
        The study's histories (``flexmech.studies.four_bar.study_histories``):
        ``midpoint_deflection`` (and ``rocker_midpoint_deflection``) [m] on (case,
        crank_angle), ``omega2``, ``status`` and ``failure_crank_angle`` per case.

    Returns
    -------
    matplotlib.figure.Figure
        One panel a link: the midpoint deflection [mm] against crank angle [degree]; a
        failed case is named in the legend, not drawn.
    """
    links = [(var, label) for var, label in LINKS if var in ds]
    fig, axes = plt.subplots(1, len(links), figsize=(8 * len(links), 4.2), squeeze=False)
    cycles = float(ds["crank_angle"].values[-1]) / 360.0
    for ax, (var, ylabel) in zip(axes[0], links, strict=True):
        for case in ds["case"].values:
            one = ds.sel(case=case)
            label = rf"$\omega_2$ = {float(one['omega2']):g} rad/s"
            status = int(one["status"])
            if status != 0:
                angle = float(one["failure_crank_angle"])
                ax.plot(
                    [], [], " ", label=f"{label}: failed at {angle:g}° ({STATUS_FLAGS[status]})"
                )
                continue
            ax.plot(one["crank_angle"].values, 1e3 * one[var].values, lw=1.2, label=label)
        ax.set_xticks(np.arange(0, 360 * cycles + 1, 90))
        ax.set_xlabel(r"crank angle $\theta_2$ [degree]")
        ax.set_ylabel(ylabel)
        ax.axhline(0.0, color="0.6", lw=0.6)
        ax.grid(True, lw=0.3, alpha=0.5)
        ax.legend(fontsize=9)
    n = int(np.ravel(ds["n_masses"].values)[0])
    fig.suptitle(
        f"Four-bar: midpoint deflections from rest over {cycles:g} revolutions (n = {n}, "
        f"{ds.attrs['model']} model)",
        fontsize=10,
    )
    fig.tight_layout()
    return fig
