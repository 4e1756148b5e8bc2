"""A design-space sweep of your own, run in this process (no dask, no Snakemake).

Shows ``flexmech.studies.sweep.Sweep`` (ranges over crank speed, length ratio and mass
ratio), ``run_summary`` (summary measures per case: peak and RMS midpoint deflection,
peak bending stress and where, peak joint forces, omega2/omega1, status), ``grid`` (the
summary on the sweep's own axes) and ``plot_design_map``. Writes, into the folder given
by FLEXMECH_EXAMPLES_OUT (default: examples/output/):

    custom_sweep.nc      the summary, one value of each measure per case (NetCDF-4)
    custom_sweep.png     its design map: peak deflection and stress over (omega2, L2/L3)

Run it with::

    .venv/bin/python examples/custom_sweep.py

FLEXMECH_EXAMPLES_QUICK=1 uses 5 crank speeds and 5 lumped masses (for the test suite).
"""

import os
from pathlib import Path

import numpy as np

from flexmech.io.storage import write_dataset
from flexmech.plots.common import save
from flexmech.plots.maps import plot_design_map
from flexmech.studies.sweep import Sweep, grid, run_summary, sweep_attributes

QUICK = os.environ.get("FLEXMECH_EXAMPLES_QUICK") == "1"
OUT = Path(os.environ.get("FLEXMECH_EXAMPLES_OUT", Path(__file__).resolve().parent / "output"))
OUT.mkdir(parents=True, exist_ok=True)

# Each axis is a list or an array; {"linspace": [a, b, count]} works too (as in the config).
sweep = Sweep(
    "custom",
    axes={
        "omega2": np.linspace(20.0, 100.0, 5 if QUICK else 21),
        "length_ratio": [0.3, 0.4, 0.5],
        "mass_ratio": [0.1, 0.5],
        "n_masses": [5 if QUICK else 9],
    },
    cycles=2.0,
)
print(f"sweep {sweep.name!r}: {sweep.n_cases} cases over {', '.join(sweep.names)}")

summary = run_summary(sweep, 0, sweep.n_cases)  # all cases, one numba-parallel kernel call
summary.attrs.update(sweep_attributes(sweep))  # provenance and the sweep itself, as JSON
write_dataset(summary, OUT / "custom_sweep.nc")
save(plot_design_map(summary, sweep.name), [OUT / "custom_sweep.png"])

failed = int((summary["status"] != 0).sum())
print(f"{failed} of {sweep.n_cases} cases failed")
worst = summary.isel(case=int(summary["peak_midpoint_deflection"].argmax("case")))
print(
    f"largest peak |midpoint deflection|: {1e3 * float(worst.peak_midpoint_deflection):.6f} mm"
    f" at omega2 = {float(worst.omega2):g} rad/s (omega2/omega1 = {float(worst.speed_ratio):.3f}),"
    f" L2/L3 = {float(worst.length_ratio):g}, M4/M3 = {float(worst.mass_ratio):g}"
    f" (case {int(worst.case)})"
)
# On the sweep's own axes a summary is selected by value:
g = grid(summary).sel(n_masses=sweep.axes["n_masses"][0])
peak = 1e3 * g["peak_midpoint_deflection"].sel(length_ratio=0.5, mass_ratio=0.5)
print("peak |midpoint deflection| [mm] at L2/L3 = 0.5, M4/M3 = 0.5 against omega2 [rad/s]:")
print("  " + ", ".join(f"{w:g}: {d:.3f}" for w, d in zip(peak.omega2.values, peak.values)))
print(f"wrote {OUT / 'custom_sweep.nc'} and {OUT / 'custom_sweep.png'}")
