"""The lumped models against the finite-element beam: one figure of the validation report."""

from __future__ import annotations

import itertools

import matplotlib.pyplot as plt
import numpy as np
import xarray as xr

KEYS = ("omega2", "mass_ratio", "length_ratio")
NAMES = {"thesis": "thesis model", "foreshortening": "foreshortening model"}


def _example(ds: xr.Dataset) -> dict:
    """The thesis example where the dataset holds it, else the case the thesis model misses
    most (the one worth looking at)."""
    example = dict(omega2=50.0, mass_ratio=0.25, length_ratio=0.5)
    if all(v in ds[k].values for k, v in example.items()):
        return example
    worst = ds["thesis_fe_rms"].argmax(...)
    return {k: float(ds[k][int(worst[k])]) for k in KEYS}


def plot_fidelity(ds: xr.Dataset):
    """Histories, differences and the RMS over the cases, of both models against FE.

    Parameters
    ----------
    ds : xarray.Dataset
        The comparison of ``flexmech.studies.fidelity``: ``fe_midpoint_deflection``,
        ``thesis_midpoint_deflection``, ``foreshortening_midpoint_deflection`` [m] over
        ``crank_angle`` [degree] per case, and the measures ``<model>_fe_rms`` [1].

    Returns
    -------
    matplotlib.figure.Figure
        Top: the midpoint deflection of one case by FE and both models [mm]; middle: each
        model minus FE [% of the FE peak]; bottom: the RMS difference over the second
        revolution of every case [% of the FE peak].
    """
    fig, ax = plt.subplots(3, 1, figsize=(9, 10))
    at = _example(ds)
    theta = ds["crank_angle"].values
    fe = ds["fe_midpoint_deflection"].sel(at).values
    peak = np.abs(fe[theta >= 360.0]).max()
    ax[0].plot(theta, 1e3 * fe, "k", lw=2.2, label="finite elements (Exudyn)")
    for (name, text), style in zip(NAMES.items(), ("--", "-")):
        v = ds[f"{name}_midpoint_deflection"].sel(at).values
        ax[0].plot(theta, 1e3 * v, style, lw=1.2, label=f"{text}, n -> infinity")
        ax[1].plot(theta, 100 * (v - fe) / peak, style, lw=1.2, label=text)
    case = ", ".join(f"{k} = {v:g}" for k, v in at.items())
    ax[0].set_title(f"midpoint deflection, {case}", fontsize=9)
    ax[0].set_ylabel("midpoint deflection v(L3/2) [mm]")
    ax[1].set_ylabel("model - FE [% of the FE peak]")
    for a in ax[:2]:
        a.set_xlabel(r"crank angle $\theta_2$ [degree]")
        a.legend(fontsize=8)
    cases = list(itertools.product(*(range(ds.sizes[k]) for k in KEYS)))
    x = np.arange(len(cases))
    for (name, text), offset in zip(NAMES.items(), (-0.2, 0.2)):
        rms = [100 * float(ds[f"{name}_fe_rms"].isel(dict(zip(KEYS, c)))) for c in cases]
        ax[2].bar(x + offset, rms, width=0.4, label=text)
    ax[2].set_xticks(x)
    ax[2].set_xticklabels(
        ["/".join(f"{float(ds[k][i]):g}" for k, i in zip(KEYS, c)) for c in cases],
        rotation=90,
        fontsize=6,
    )
    ax[2].set_xlabel(r"case $\omega_2$ / $M_4/M_3$ / $L_2/L_3$")
    ax[2].set_ylabel("RMS of model - FE, 2nd revolution [% of peak]")
    ax[2].legend(fontsize=8)
    fig.suptitle("The lumped models against the finite-element beam", fontsize=11)
    fig.tight_layout()
    return fig
