"""One case: the thesis example of Çömen (2011), simulated from rest for two revolutions.

Shows ``flexmech.simulate``, the labelled dataset it returns, and two figures drawn from
it: the midpoint deflection of the coupler against crank angle, and the bending stress
along the coupler at the instant of the peak deflection. Writes, into the folder given
by FLEXMECH_EXAMPLES_OUT (default: examples/output/):

    one_case.nc          the whole dataset (NetCDF-4, CF-1.11, with provenance)
    one_case.png         the two figures

The peaks are over the stored samples (one per degree of crank angle).

Run it with::

    .venv/bin/python examples/one_case.py

FLEXMECH_EXAMPLES_QUICK=1 uses 9 lumped masses instead of 31 (for the test suite).
"""

import os
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

import flexmech
from flexmech.io.storage import write_dataset
from flexmech.plots.common import save

QUICK = os.environ.get("FLEXMECH_EXAMPLES_QUICK") == "1"
OUT = Path(os.environ.get("FLEXMECH_EXAMPLES_OUT", Path(__file__).resolve().parent / "output"))
OUT.mkdir(parents=True, exist_ok=True)

# The thesis example: omega2 = 50 rad/s, M4/M3 = 0.25, L2/L3 = 0.5 (the other mechanism
# fields keep their thesis defaults: L3 = 0.3048 m, aluminium, 25.4 x 2.06 mm section).
ds = flexmech.simulate(
    omega2=50.0, mass_ratio=0.25, length_ratio=0.5, n_masses=9 if QUICK else 31, cycles=2.0
)
write_dataset(ds, OUT / "one_case.nc")

mid = ds["midpoint_deflection"]
i_peak = int(abs(mid).argmax("crank_angle"))
at_peak = ds.isel(crank_angle=i_peak)
stress = abs(ds["bending_stress"])
where = stress.argmax(...)  # indices of the overall peak stress: crank angle and station
peak_stress = float(stress.isel(where))

fig, (top, bottom) = plt.subplots(2, 1, figsize=(7, 7))
top.plot(ds["crank_angle"], 1e3 * mid, label=f"n = {int(ds['n_masses'])} masses")
top.plot(at_peak["crank_angle"], 1e3 * at_peak["midpoint_deflection"], "o", label="peak")
top.set_xlabel(r"crank angle $\theta_2$ [degree]")
top.set_ylabel("midpoint deflection [mm]")
top.set_xticks(np.arange(0, 721, 90))
top.legend()
xi = ds["x"] / ds["coupler_length"]
bottom.plot(
    xi,
    1e-6 * at_peak["bending_stress"],
    "o-",
    label=f"at {float(at_peak.crank_angle):g}° (peak deflection)",
)
bottom.set_xlabel(r"position along the coupler $x/L_3$ [1]")
bottom.set_ylabel("bending stress [MPa]")
bottom.set_xlim(0, 1)
bottom.axhline(0, color="0.6", lw=0.8)
bottom.legend()
fig.suptitle(r"Thesis example: $\omega_2$ = 50 rad/s, $M_4/M_3$ = 0.25, $L_2/L_3$ = 0.5")
fig.tight_layout()
save(fig, [OUT / "one_case.png"])

print(f"n_masses = {int(ds['n_masses'])}, {ds.attrs['cycles']:g} revolutions, RK4")
print(f"peak |midpoint deflection| = {1e3 * abs(float(mid[i_peak])):.6f} mm", end=" ")
print(f"at crank angle {float(at_peak.crank_angle):g} degree")
print(f"peak |bending stress| = {1e-6 * peak_stress:.6f} MPa", end=" ")
print(f"at x/L3 = {float(xi.isel(station=where['station'])):.4f}", end=" ")
print(f"and crank angle {float(ds.crank_angle[where['crank_angle']]):g} degree")
print(f"wrote {OUT / 'one_case.nc'} and {OUT / 'one_case.png'}")
