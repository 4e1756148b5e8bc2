"""A dynamic-stability chart: where the coupler's small vibrations grow parametrically.

Shows ``flexmech.studies.stability.chart``: the largest Floquet multiplier modulus of the
equations linearised about v = 0 (one monodromy over a revolution per point), over the
speed ratio omega2/omega1 and the length ratio L2/L3, for the thesis mechanism at
M4/M3 = 0.25, and ``plot_stability_chart``. A point is unstable where the largest
modulus exceeds 1 + STABILITY_TOL. Writes, into the folder given by
FLEXMECH_EXAMPLES_OUT (default: examples/output/):

    stability_chart.nc   the largest modulus over (speed_ratio, length_ratio, mass_ratio)
    stability_chart.png  the chart: coloured where unstable, white where stable

Run it with::

    .venv/bin/python examples/stability_chart.py

FLEXMECH_EXAMPLES_QUICK=1 uses 4 speed ratios instead of 30 (for the test suite).
"""

import os
from pathlib import Path

import numpy as np

from flexmech.io.storage import write_dataset
from flexmech.plots.common import save
from flexmech.plots.stability import plot_stability_chart
from flexmech.solve.floquet import STABILITY_TOL
from flexmech.studies.stability import chart

QUICK = os.environ.get("FLEXMECH_EXAMPLES_QUICK") == "1"
OUT = Path(os.environ.get("FLEXMECH_EXAMPLES_OUT", Path(__file__).resolve().parent / "output"))
OUT.mkdir(parents=True, exist_ok=True)

spec = {
    "speed_ratio": {"linspace": [0.05, 2.0, 4 if QUICK else 30]},
    "length_ratio": [0.3, 0.5],
    "mass_ratio": [0.25],
    "n_masses": 5,
}
# n_masses = 5: with 3 masses the chart stops at omega2/omega1 > 1.46, where the default
# Floquet step (4 x the RK4 step) falls below the 36 steps per revolution required.
ds = chart("example", spec, mechanism={})  # {}: the thesis mechanism
write_dataset(ds, OUT / "stability_chart.nc")
fig = plot_stability_chart(ds, "example")
# One panel is narrower than the chart's own one-line title: a wider figure, a shorter title.
fig.set_size_inches(6.4, 4.6)
fig.suptitle(
    f"Stability chart, thesis mechanism, n = {int(ds['n_masses'])}\ncoloured: unstable "
    f"(largest |Floquet multiplier| > 1 + {STABILITY_TOL:g}); white: stable",
    fontsize=9,
)
fig.axes[0].set_yticks(ds["length_ratio"].values)  # the computed length ratios
fig.tight_layout()
save(fig, [OUT / "stability_chart.png"])

omega1 = ds.attrs["first_natural_frequency"]
print(f"n_masses = {int(ds['n_masses'])}, omega1 = {omega1:.4g} rad/s, M4/M3 = 0.25")
print(
    f"{ds.sizes['speed_ratio']} speed ratios from 0.05 to 2;"
    f" unstable: largest modulus > 1 + {STABILITY_TOL:g}"
)
ratio = ds["speed_ratio"].values
for lam in ds["length_ratio"].values:
    modulus = ds["largest_floquet_modulus"].sel(length_ratio=lam, mass_ratio=0.25).values
    unstable = modulus > 1 + STABILITY_TOL
    # Runs of consecutive unstable grid points, as [first, last] speed ratio.
    edges = np.flatnonzero(np.diff(np.concatenate([[0], unstable.astype(int), [0]])))
    ranges = [(ratio[a], ratio[b - 1]) for a, b in zip(edges[::2], edges[1::2])]
    text = ", ".join(f"{a:.3f}-{b:.3f}" if a != b else f"{a:.3f}" for a, b in ranges)
    print(
        f"L2/L3 = {lam:g}: {int(unstable.sum())} of {ratio.size} unstable"
        f" (largest modulus {modulus.max():.4g}); omega2/omega1 in {text or 'none'}"
    )
print(f"wrote {OUT / 'stability_chart.nc'} and {OUT / 'stability_chart.png'}")
