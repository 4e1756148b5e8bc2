"""Reading flexmech's NetCDF files with plain xarray, as someone without flexmech would.

Simulates three crank speeds (40, 50, 60 rad/s, the thesis example otherwise), writes each
to its own NetCDF file (or reuses the files of an earlier run with the same settings),
then reopens them with xarray alone: the variables, their units and long_name, the
provenance attributes, a selection at crank angle 90 degrees, and the three combined
along omega2 with xr.concat. Writes, into the folder given by FLEXMECH_EXAMPLES_OUT
(default: examples/output/):

    archive_omega2_40.nc, archive_omega2_50.nc, archive_omega2_60.nc   one case each
    read_archive.png     the midpoint deflection of the three, against crank angle

Run it with ``.venv/bin/python examples/read_archive.py``; FLEXMECH_EXAMPLES_QUICK=1 uses
5 lumped masses and one revolution (for the test suite).
"""

import os
from pathlib import Path

import matplotlib.pyplot as plt
import xarray as xr

QUICK = os.environ.get("FLEXMECH_EXAMPLES_QUICK") == "1"
OUT = Path(os.environ.get("FLEXMECH_EXAMPLES_OUT", Path(__file__).resolve().parent / "output"))
OUT.mkdir(parents=True, exist_ok=True)
SPEEDS = [40.0, 50.0, 60.0]
N_MASSES, CYCLES = (5, 1.0) if QUICK else (9, 2.0)
paths = [OUT / f"archive_omega2_{w:g}.nc" for w in SPEEDS]


def up_to_date(path):  # an existing file made with the same settings is reused
    if not path.is_file():
        return False
    with xr.open_dataset(path) as ds:
        return int(ds["n_masses"]) == N_MASSES and float(ds.attrs["cycles"]) == CYCLES


# 1. Writing: the only part that needs flexmech.
if not all(up_to_date(p) for p in paths):
    import flexmech
    from flexmech.io.storage import write_dataset

    for w, path in zip(SPEEDS, paths):
        write_dataset(flexmech.simulate(omega2=w, n_masses=N_MASSES, cycles=CYCLES), path)

# 2. Reading: plain xarray from here on.
parts = []
for path in paths:
    with xr.open_dataset(path) as ds:
        parts.append(ds.load())
first = parts[0]
print(f"{paths[0].name}: dimensions {dict(first.sizes)}")
for name in ["midpoint_deflection", "bending_stress", "crank_angle", "omega2"]:
    var = first[name]
    print(f"  {name} {var.dims} [{var.attrs['units']}]: {var.attrs['long_name']}")
print(f"  data variables: {', '.join(first.data_vars)}")
for key in ["flexmech_version", "flexmech_git_commit", "Conventions", "integrator"]:
    print(f"  {key} = {first.attrs[key]}")

# The scalar coordinate omega2 becomes a dimension; time (theta2/omega2) gains it too.
combined = xr.concat(parts, dim="omega2", coords="different", compat="equals", join="exact")
at_90 = combined["midpoint_deflection"].sel(crank_angle=90.0)
peak = abs(combined["midpoint_deflection"]).max("crank_angle")
table = xr.Dataset({"mid_at_90deg_mm": 1e3 * at_90, "peak_abs_mid_mm": 1e3 * peak})
print(table.reset_coords(drop=True).to_pandas().to_string(float_format="%.6f"))

fig, ax = plt.subplots(figsize=(7, 4))
for w in combined["omega2"].values:
    mid = combined["midpoint_deflection"].sel(omega2=w)
    ax.plot(mid["crank_angle"], 1e3 * mid, label=rf"$\omega_2$ = {w:g} rad/s")
ax.axvline(90.0, color="0.6", lw=0.8, ls=":", label="90 degree (the selection)")
ax.set_xticks(range(0, int(combined["crank_angle"].max()) + 1, 90))
ax.set_xlabel(f"crank angle [{combined['crank_angle'].attrs['units']}]")
ax.set_ylabel("midpoint deflection [mm]")
ax.set_title(f"Read back with xarray: n = {int(first['n_masses'])}, thesis example", fontsize=10)
ax.legend()
fig.tight_layout()
fig.savefig(OUT / "read_archive.png", dpi=150)
print(f"wrote {', '.join(p.name for p in paths)} and read_archive.png in {OUT}")
