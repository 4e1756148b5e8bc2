"""The figures of Chapter 3 (Çömen 2011), each a function of a dataset (3.1: of the config).

Figures are written as PNG and PDF with no timestamps or version strings in their
metadata, through a temporary file renamed when complete, so reruns are byte-identical.
"""

from __future__ import annotations

import math
import os
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402

from .dataset import STATUS_FLAGS  # noqa: E402
from .parameters import Mechanism  # noqa: E402
from .storage import remove_stale_parts  # noqa: E402

LABELS = {
    "omega2": (r"$\omega_2$", "rad/s"),
    "mass_ratio": (r"$M_4/M_3$", ""),
    "length_ratio": (r"$L_2/L_3$", ""),
}


@dataclass(frozen=True)
class FigureSpec:
    """One thesis figure: its caption, the case values held fixed, and the one varied."""

    number: str
    caption: str
    fixed: dict = field(default_factory=dict)
    vary: str | None = None


def _chapter3() -> dict[str, FigureSpec]:
    figs = {
        "fig3_01": FigureSpec("3.1", "Mechanism with significant properties"),
        "fig3_02": FigureSpec(
            "3.2", "Elastic deflections of the midpoint of coupler", dict(omega2=50.0, mass_ratio=0.25, length_ratio=0.5)
        ),
        "fig3_03": FigureSpec(
            "3.3", "Elastic deflections for various mass properties", dict(omega2=50.0, length_ratio=0.5), "mass_ratio"
        ),
    }
    for k, mu in enumerate((0.10, 0.25, 0.50)):
        figs[f"fig3_{4 + k:02d}"] = FigureSpec(
            f"3.{4 + k}",
            f"Effect of the operation speed on elastic behavior for mass ratio {mu:.2f}",
            dict(mass_ratio=mu, length_ratio=0.5),
            "omega2",
        )
    for k, (mu, w) in enumerate((mu, w) for mu in (0.10, 0.25, 0.50) for w in (40.0, 50.0, 60.0)):
        figs[f"fig3_{7 + k:02d}"] = FigureSpec(
            f"3.{7 + k}",
            f"Effect of crank length for ω2 = {w:g} rad/s and mass ratio {mu:.2f}",
            dict(omega2=w, mass_ratio=mu),
            "length_ratio",
        )
    return figs


#: Every figure of Chapter 3, by file stem.
CHAPTER3 = _chapter3()


def _fmt(name, value):
    sym, unit = LABELS[name]
    return f"{sym} = {value:g}" + (f" {unit}" if unit else "")


def _select(ds: xr.Dataset, n_masses: int, **values) -> xr.DataArray:
    try:
        return ds["midpoint_deflection"].sel(n_masses=n_masses, **values)
    except KeyError as exc:
        raise ValueError(f"the dataset has no case {values} with n_masses = {n_masses}: {exc}") from None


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
    """
    values = [None] if spec.vary is None else list(ds[spec.vary].values)
    two_panels = spec.vary == "omega2"
    fig, axes = plt.subplots(1, 2 if two_panels else 1, figsize=(11 if two_panels else 7, 4.2), squeeze=False)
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
                ax.plot([], [], " ", label=f"{label or 'case'}: failed at {angle:g}° ({STATUS_FLAGS[status]})")
            continue
        t = da["time"].values
        mm = 1e3 * da.values
        keep = slice(None) if t_end is None else t <= t_end * (1 + 1e-12)
        ax_t.plot(t[keep], mm[keep], lw=1.2, label=label)
        if two_panels:
            axes[0, 1].plot(da["crank_angle"].values, mm, lw=1.2, label=label)
    _history_axes(ax_t, "time t [s]")
    if two_panels:
        ax_t.set_title(f"common time window: {cycles:g} revolutions of the fastest crank", fontsize=9)
        _history_axes(axes[0, 1], r"crank angle $\theta_2$ [degree]")
        axes[0, 1].set_title(f"against crank angle: {cycles:g} revolutions of every curve", fontsize=9)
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
    """The slider-crank drawn to scale at crank angle ``theta2_deg``, with its properties."""
    th2 = math.radians(theta2_deg)
    L2, L3 = mech.L2, mech.L3
    A = np.array([L2 * math.cos(th2), L2 * math.sin(th2)])
    th3 = math.asin(-L2 / L3 * math.sin(th2))
    B = A + L3 * np.array([math.cos(th3), math.sin(th3)])
    fig, (ax, tx) = plt.subplots(1, 2, figsize=(10, 4.2), gridspec_kw=dict(width_ratios=[1.6, 1]))
    ax.plot([0, A[0]], [0, A[1]], color="tab:blue", lw=4, solid_capstyle="round", label="crank 2 (rigid)")
    s = np.linspace(0, 1, 50)
    # The first bending mode, exaggerated, to show the coupler is elastic.
    bow = 0.06 * L3 * np.sin(np.pi * s)
    e_x = np.array([math.cos(th3), math.sin(th3)])
    e_y = np.array([-math.sin(th3), math.cos(th3)])
    pts = A[None, :] + (s * L3)[:, None] * e_x + bow[:, None] * e_y
    ax.plot([A[0], B[0]], [A[1], B[1]], color="0.7", lw=1, ls="--", label="coupler 3, undeformed")
    ax.plot(pts[:, 0], pts[:, 1], color="tab:red", lw=2.5, label="coupler 3, elastic (deflection exaggerated)")
    w, hgt = 0.12 * L3, 0.07 * L3
    ax.add_patch(plt.Rectangle((B[0] - w / 2, -hgt / 2), w, hgt, fc="0.85", ec="k", label="slider 4"))
    ax.plot([-0.2 * L3, B[0] + 0.4 * L3], [-hgt / 2] * 2, color="k", lw=0.8)
    for P, name in ((np.zeros(2), "O"), (A, "A"), (B, "B")):
        ax.plot(*P, "ko", ms=5)
        ax.annotate(name, P, xytext=(6, 6), textcoords="offset points")
    ax.annotate(r"$\theta_2$", (0.25 * L2, 0.08 * L2))
    ax.annotate("X", (B[0] + 0.38 * L3, -hgt / 2), xytext=(0, 4), textcoords="offset points")
    ax.set_aspect("equal")
    ax.set_xlabel("X [m]")
    ax.set_ylabel("Y [m]")
    ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.28), ncol=2)
    ax.set_title(rf"in-line slider-crank at $\theta_2$ = {theta2_deg:g}°", fontsize=9)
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


#: The Chapter 3 grid, marked on the design maps.
CHAPTER3_SPEEDS = (40.0, 50.0, 60.0)
CHAPTER3_LENGTH_RATIOS = (0.3, 0.4, 0.5)


def plot_design_map(summary: xr.Dataset, name: str):
    """Maps of peak midpoint deflection and peak bending stress over (omega2, L2/L3), one
    column per mass ratio, with omega2/omega1 on the top axis and the Chapter 3 cases
    marked. Failed cases are left blank (grey), never coloured as data."""
    from .sweep import grid

    g = grid(summary)
    for k in [d for d in g.dims if d not in ("omega2", "length_ratio", "mass_ratio")]:
        g = g.isel({k: 0})
    mus = g["mass_ratio"].values if "mass_ratio" in g.dims else [None]
    fields = [("peak_midpoint_deflection", 1e3, "peak |midpoint deflection| [mm]"), ("peak_bending_stress", 1e-6, "peak |bending stress| [MPa]")]
    fig, axes = plt.subplots(2, len(mus), figsize=(4.2 * len(mus), 7), squeeze=False, sharex=True, sharey=True)
    omega1 = float(g["first_natural_frequency"].mean())
    for col, mu in enumerate(mus):
        sub = g if mu is None else g.sel(mass_ratio=mu)
        for row, (var, scale, label) in enumerate(fields):
            ax = axes[row, col]
            ax.set_facecolor("0.8")
            data = (sub[var] * scale).transpose("length_ratio", "omega2")
            mesh = ax.pcolormesh(sub["omega2"], sub["length_ratio"], np.ma.masked_invalid(data.values), shading="nearest", cmap="viridis")
            fig.colorbar(mesh, ax=ax, label=label)
            w, lam = np.meshgrid(CHAPTER3_SPEEDS, CHAPTER3_LENGTH_RATIOS)
            ax.plot(w.ravel(), lam.ravel(), "wx", ms=6, mew=1.5, label="Chapter 3 cases")
            if row == 0:
                ax.set_title("" if mu is None else rf"$M_4/M_3$ = {mu:g}", fontsize=10)
                top = ax.secondary_xaxis("top", functions=(lambda x: x / omega1, lambda r: r * omega1))
                top.set_xlabel(r"$\omega_2/\omega_1$")
            if row == 1:
                ax.set_xlabel(r"crank speed $\omega_2$ [rad/s]")
            if col == 0:
                ax.set_ylabel(r"length ratio $L_2/L_3$")
    axes[0, 0].legend(fontsize=8, loc="upper left")
    n = int(summary["n_masses"].values.ravel()[0]) if "n_masses" in summary.coords else 0
    fig.suptitle(f"Design map of sweep '{name}': peak deflection and stress (n = {n}, omega1 = {omega1:.4g} rad/s)", fontsize=10)
    fig.tight_layout()
    return fig


def plot_stability_chart(ds: xr.Dataset, name: str):
    """Unstable regions (largest |Floquet multiplier| > 1 + tol) over omega2/omega1 and a
    second parameter, one panel per remaining value; colour: log10 of the largest modulus."""
    from .stability import STABILITY_TOL

    second = "axial_load" if "axial_load" in ds.dims else "mass_ratio"
    panels = "length_ratio" if second == "mass_ratio" else None
    values = ds[second].values if panels else [None]
    if panels:
        values = ds["mass_ratio"].values
    fig, axes = plt.subplots(1, len(values), figsize=(4.6 * len(values), 4), squeeze=False, sharey=True)
    for k, value in enumerate(values):
        ax = axes[0, k]
        if panels:
            sub = ds["largest_floquet_modulus"].sel(mass_ratio=value).transpose("length_ratio", "speed_ratio")
            y, ylabel, title = ds["length_ratio"], r"length ratio $L_2/L_3$", rf"$M_4/M_3$ = {value:g}"
        else:
            sub = ds["largest_floquet_modulus"].isel(length_ratio=0).transpose("axial_load", "speed_ratio")
            y, ylabel = ds["axial_load"], r"axial load $M_4 L_2 \omega_2^2 / P_{Euler}$"
            title = rf"$L_2/L_3$ = {float(ds['length_ratio'][0]):g}"
        # Coloured where unstable only; stable points stay white.
        unstable = sub.values > 1 + STABILITY_TOL
        data = np.ma.masked_where(~unstable | ~np.isfinite(sub.values), np.log10(np.clip(sub.values, 1.0, None)))
        mesh = ax.pcolormesh(ds["speed_ratio"], y, data, shading="nearest", cmap="magma_r", vmin=0)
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
        f"Stability chart '{name}': coloured where the largest Floquet multiplier exceeds 1 + {STABILITY_TOL:g} "
        f"(unstable), white where stable; n = {int(ds['n_masses'])}",
        fontsize=10,
    )
    fig.tight_layout()
    return fig


def plot_validation(ds: xr.Dataset):
    """The validation report in four panels: n, dt, and the Galerkin discretisation."""
    fig, ax = plt.subplots(2, 2, figsize=(11, 8))
    a = ax[0, 0]
    n = ds["n_ladder"].values
    for mode in ds["mode"].values:
        a.loglog(n, ds["frequency_error"].sel(mode=mode), "o-", label=f"mode {mode}")
    a.loglog(n, float(ds["frequency_error"].isel(mode=0)[0]) * (n / n[0]) ** -2.0, "k--", lw=0.8, label="slope -2")
    a.set_xlabel("number of lumped masses n")
    a.set_ylabel("relative error of the natural frequency")
    a.set_title("natural frequencies against the pinned-pinned beam", fontsize=9)
    a.legend(fontsize=8)
    b = ax[0, 1]
    b.semilogx(n, 1e3 * ds["peak_midpoint_deflection_n"], "o-", label="lumped model")
    b.axhline(1e3 * float(ds["peak_limit"]), color="k", ls="--", lw=0.8,
              label=f"Richardson limit {1e3 * float(ds['peak_limit']):.4f} mm (order {float(ds['peak_order_n']):.2f})")
    b.set_xlabel("number of lumped masses n")
    b.set_ylabel("peak |midpoint deflection| [mm]")
    b.set_title("the thesis example, two revolutions", fontsize=9)
    b.legend(fontsize=8)
    c = ax[1, 0]
    steps = ds["steps"].values
    for key, label, p in (("rk4", "RK4", 4), ("generalized_alpha", "generalized-alpha", 2)):
        e = ds[f"step_error_{key}"]
        c.loglog(steps, e, "o-", label=f"{label} (observed order {float(ds[f'step_order_{key}']):.2f})")
        c.loglog(steps, float(e[0]) * (steps / steps[0]) ** -float(p), "k:", lw=0.8)
    c.set_xlabel("steps per revolution")
    c.set_ylabel("max relative error of the midpoint deflection")
    c.set_title("time step, n = 9 (dotted: slopes -4 and -2)", fontsize=9)
    c.legend(fontsize=8)
    d = ax[1, 1]
    ex = dict(omega2=50.0, mass_ratio=0.25, length_ratio=0.5)
    sel = {k: v for k, v in ex.items() if v in ds[k].values}
    if len(sel) == 3:
        d.plot(ds["crank_angle"], 1e3 * ds["lumped_limit_midpoint_deflection"].sel(sel), lw=2, label="lumped, n -> infinity")
        d.plot(ds["crank_angle"], 1e3 * ds["galerkin_midpoint_deflection"].sel(sel), "--", lw=1.2,
               label=f"Galerkin, {int(ds['galerkin_modes'])} sine modes")
    worst = float(ds["galerkin_lumped_difference"].max())
    d.set_title(f"second discretisation (linear model); largest difference over the grid {worst:.1e}", fontsize=9)
    d.set_xlabel(r"crank angle $\theta_2$ [degree]")
    d.set_ylabel("midpoint deflection [mm]")
    d.legend(fontsize=8)
    fig.suptitle("Validation of the lumped-mass model and its integrators", fontsize=11)
    fig.tight_layout()
    return fig


def plot_steady_state(ds: xr.Dataset):
    """Steady-state midpoint deflection over a revolution for the Chapter 3 cases, one
    panel per mass ratio (speeds and length ratios as curves), and its peak against omega2."""
    mus = ds["mass_ratio"].values
    fig, axes = plt.subplots(1, len(mus) + 1, figsize=(4.2 * (len(mus) + 1), 4.2), squeeze=False)
    styles = ["-", "--", ":"]
    for k, mu in enumerate(mus):
        ax = axes[0, k]
        for i, w in enumerate(ds["omega2"].values):
            for j, lam in enumerate(ds["length_ratio"].values):
                ax.plot(ds["crank_angle"], 1e3 * ds["steady_midpoint_deflection"].sel(omega2=w, mass_ratio=mu, length_ratio=lam),
                        ls=styles[j % 3], color=f"C{i}", lw=1.1, label=rf"$\omega_2$ = {w:g}, $L_2/L_3$ = {lam:g}")
        ax.set_title(rf"$M_4/M_3$ = {mu:g}", fontsize=10)
        ax.set_xlabel(r"crank angle $\theta_2$ [degree]")
        ax.set_xticks(np.arange(0, 361, 90))
        ax.grid(True, lw=0.3, alpha=0.5)
        if k == 0:
            ax.set_ylabel("steady-state midpoint deflection [mm]")
            ax.legend(fontsize=6, ncol=1)
    ax = axes[0, -1]
    for j, lam in enumerate(ds["length_ratio"].values):
        ax.plot(ds["peak_speed"], 1e3 * ds["steady_peak_midpoint_deflection"].sel(length_ratio=lam), label=rf"$L_2/L_3$ = {lam:g}")
    ax.set_xlabel(r"crank speed $\omega_2$ [rad/s]")
    ax.set_ylabel("peak steady-state |midpoint deflection| [mm]")
    ax.set_title("peak against crank speed (mass ratio of the example)", fontsize=9)
    ax.legend(fontsize=8)
    ax.grid(True, lw=0.3, alpha=0.5)
    fig.suptitle(f"Steady state of the damped coupler (damping ratio {ds.attrs['damping_ratio']:g}, "
                 f"n = {int(ds['n_masses'])}), found by shooting", fontsize=10)
    fig.tight_layout()
    return fig


def save(fig, paths) -> None:
    """Write ``fig`` to each path (.png, .pdf) atomically, with reproducible metadata."""
    for path in map(Path, paths):
        remove_stale_parts(path)
        fmt = path.suffix.lstrip(".")
        meta = {"Software": None} if fmt == "png" else {"Creator": None, "Producer": None, "CreationDate": None}
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=f".part.{fmt}", dir=path.parent)
        os.close(fd)
        try:
            fig.savefig(tmp, format=fmt, dpi=150, metadata=meta)
            os.chmod(tmp, 0o644)
            os.replace(tmp, path)
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise
    plt.close(fig)


def make(figure: str, ds: xr.Dataset | None, mech: Mechanism, n_masses: int, paths) -> None:
    """Draw Chapter 3 figure ``figure`` (e.g. 'fig3_04') and save it to ``paths``."""
    if figure not in CHAPTER3:
        raise ValueError(f"figure {figure!r} is not allowed: choose one of {', '.join(CHAPTER3)}")
    spec = CHAPTER3[figure]
    fig = plot_mechanism(mech) if figure == "fig3_01" else plot_histories(ds, spec, n_masses)
    save(fig, paths)
