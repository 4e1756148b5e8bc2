"""Design-space sweeps: summary measures of many cases, in numba-parallel lockstep blocks.

A sweep names ranges for any of ``SWEEP_PARAMETERS`` (each a list, a linspace or a
logspace); its cases are the product of the ranges, in that order. A chunk of cases is
run in one kernel call (``integrators.rk4_blocks``): cases sharing n and L2/L3 are
grouped into blocks of ``BLOCK`` stepped in lockstep (cases innermost), blocks run in
parallel (prange). Only summary measures are kept per case; full histories only for the
cases a ``histories`` filter selects.

Datasets are NetCDF: a summary is a few numbers a case (1e6 cases are ~100 MB), so one
file is the archive format users already read; the parts of a sweep are combined lazily
with dask (``open_mfdataset``) and streamed to disk.
"""

from __future__ import annotations

import math
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import xarray as xr

from . import integrators
from .dataset import STATUS_FLAGS, case_or_failure, global_attributes, label
from .lumped import (
    N_CONSTANTS,
    N_RIGID,
    P_ALPHA,
    P_BETA,
    P_BOUND,
    P_EI,
    P_L,
    P_L2,
    P_L3,
    P_M,
    P_M4,
    P_OMEGA2,
    P_SIGMA,
    rigid_table,
)
from .parameters import Mechanism, ParameterError, positive, positive_int
from .solver import Settings, rk4_step_limit
from .storage import write_dataset, write_text

#: Parameters a sweep may range over: the case coordinates and the mechanism fields.
SWEEP_PARAMETERS = ("omega2", "mass_ratio", "length_ratio", "n_masses", "L3", "E", "rho", "b", "h")
#: Cases stepped in lockstep by one kernel block.
BLOCK = 64
#: Default sweep step as a fraction of the RK4 limit: keeps the peak midpoint deflection
#: within 1e-4 of its converged value (benchmarks/sweep.py measures it).
STEP_FRACTION = 0.5

SUMMARY = {
    "peak_midpoint_deflection": ("m", "peak |midpoint deflection| over the run"),
    "rms_midpoint_deflection": ("m", "RMS of the midpoint deflection over the last revolution"),
    "peak_bending_stress": ("Pa", "peak |outer-fibre bending stress| over the run and the stations"),
    "peak_bending_stress_x": ("m", "position x along the coupler where the peak bending stress occurs"),
    "peak_joint_force_A": ("N", "peak magnitude of the joint force on the coupler at the crank pin A"),
    "peak_joint_force_B": ("N", "peak magnitude of the joint force on the coupler at the slider pin B"),
    "speed_ratio": ("1", "crank speed over the first natural frequency, omega2/omega1"),
    "first_natural_frequency": ("rad/s", "first natural frequency omega1 of the pinned-pinned coupler at rest"),
    "steps_per_cycle": ("1", "integration steps per crank revolution"),
    "failure_crank_angle": ("degree", "crank angle at which a failed case was stopped (NaN if ok)"),
    "largest_floquet_modulus": ("1", "largest modulus of the Floquet multipliers of the linearised equations"),
}


def axis(name: str, spec) -> np.ndarray:
    """Values of one sweep axis: a list, {linspace: [a, b, count]} or {logspace: [a, b, count]}.

    Values are rounded to 12 significant digits, so that they print as the decimals they
    are meant to be (file names, Paramspace-like labels, selections).
    """
    if isinstance(spec, dict):
        (kind, args), = spec.items()
        start, stop, count = args
        count = positive_int(f"{name}.{kind} count", count, "number of values")
        if kind == "linspace":
            values = np.linspace(float(start), float(stop), count)
        elif kind == "logspace":
            values = np.geomspace(positive(f"{name}.logspace start", start, "start"), positive(f"{name}.logspace stop", stop, "stop"), count)
        else:
            raise ParameterError(f"sweep axis {name}: {kind!r} is not allowed: use a list, linspace or logspace")
    else:
        values = np.atleast_1d(np.asarray(spec, dtype=float))
    values = np.array([float(f"{v:.12g}") for v in values])
    if name == "n_masses":
        return np.array([positive_int("n_masses", v, "number of lumped masses n [1]") for v in values])
    return values


@dataclass
class Sweep:
    """A named sweep: the ranges, the fixed mechanism fields and how to run it."""

    name: str
    axes: dict
    mechanism: dict = field(default_factory=dict)
    cycles: float = 2.0
    steps_per_cycle: int | None = None
    cases_per_job: int = 4096
    histories: dict = field(default_factory=dict)
    model: str = "nonlinear"
    stability: bool = False

    @classmethod
    def from_config(cls, config: dict, name: str) -> "Sweep":
        sweeps = config.get("sweeps", {})
        if name not in sweeps:
            raise ParameterError(f"sweep {name!r} is not in the config: its sweeps are {', '.join(sweeps) or 'none'}")
        spec = sweeps[name]
        integration = spec.get("integration", {})
        return cls(
            name=name,
            axes={k: axis(k, v) for k, v in spec["parameters"].items()},
            mechanism=dict(config.get("mechanism", {})),
            cycles=integration.get("cycles", 2.0),
            steps_per_cycle=integration.get("steps_per_cycle"),
            cases_per_job=spec.get("cases_per_job", 4096),
            histories=spec.get("histories", {}),
            model=integration.get("model", "nonlinear"),
            stability=bool(spec.get("stability", False)),
        )

    def __post_init__(self):
        unknown = sorted(set(self.axes) - set(SWEEP_PARAMETERS))
        if unknown:
            raise ParameterError(f"sweep axis {unknown[0]!r} is not allowed: choose from {', '.join(SWEEP_PARAMETERS)}")
        self.axes = {k: axis(k, v) if not isinstance(v, np.ndarray) else v for k, v in self.axes.items()}
        checked = Settings(cycles=self.cycles, model=self.model, steps_per_cycle=self.steps_per_cycle)
        self.cycles, self.steps_per_cycle = checked.cycles, checked.steps_per_cycle
        self.cases_per_job = positive_int("cases_per_job", self.cases_per_job, "cases per job")
        # Every value must make a valid mechanism: checked before anything runs.
        for name, values in self.axes.items():
            for value in values:
                self.mechanism_of({name: value})

    @property
    def names(self) -> list[str]:
        return [k for k in SWEEP_PARAMETERS if k in self.axes]

    @property
    def n_cases(self) -> int:
        return math.prod(len(self.axes[k]) for k in self.names)

    @property
    def n_chunks(self) -> int:
        return math.ceil(self.n_cases / self.cases_per_job)

    def mechanism_of(self, values: dict) -> Mechanism:
        return Mechanism(**{**self.mechanism, **values})

    def case_values(self, lo: int, hi: int) -> dict:
        """Columns of parameter values for cases lo..hi-1 (product order, last axis fastest)."""
        shape = [len(self.axes[k]) for k in self.names]
        idx = np.unravel_index(np.arange(lo, hi), shape)
        return {k: self.axes[k][i] for k, i in zip(self.names, idx)}


def _constants(sweep: Sweep, values: dict, count: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Kernel constants (count, N_CONSTANTS), n, L2/L3, omega1 of every case (vectorised)."""
    base = Mechanism(**sweep.mechanism)
    col = {k: np.broadcast_to(np.asarray(values[k]) if k in values else getattr(base, k), count) for k in SWEEP_PARAMETERS}
    n = col["n_masses"].astype(np.int64)
    A = col["b"] * col["h"]
    I = col["b"] * col["h"] ** 3 / 12
    M3 = col["rho"] * A * col["L3"]
    # The columns of lumped.model_constants, for every case at once.
    p = np.empty((count, N_CONSTANTS))
    p[:, P_L2] = col["length_ratio"] * col["L3"]
    p[:, P_L3] = col["L3"]
    p[:, P_OMEGA2] = col["omega2"]
    p[:, P_M] = M3 / n
    p[:, P_M4] = col["mass_ratio"] * M3
    p[:, P_EI] = col["E"] * I
    p[:, P_L] = col["L3"] / (2 * n)
    p[:, P_SIGMA] = 0.5 * col["h"] / I
    p[:, P_BOUND] = col["L3"]
    p[:, P_ALPHA] = base.rayleigh_alpha
    p[:, P_BETA] = base.rayleigh_beta
    omega1 = math.pi**2 * np.sqrt(col["E"] * I / (col["rho"] * A * col["L3"] ** 4))
    return p, n, np.asarray(col["length_ratio"], float), omega1


def _steps(sweep: Sweep, values: dict, count: int) -> np.ndarray:
    """Steps per revolution of each case: RK4 at STEP_FRACTION of its limit, or the sweep's own."""
    base = Mechanism(**sweep.mechanism)
    # The RK4 limit depends on the beam alone: one eigenvalue problem per distinct beam.
    beam = ("n_masses", "L3", "E", "rho", "b", "h")
    keys = list(zip(*(np.broadcast_to(values.get(k, getattr(base, k)), count) for k in beam)))
    limit = {key: rk4_step_limit(base.replace(**dict(zip(beam, key)))) for key in set(keys)}
    dt_max = np.array([limit[k] for k in keys])
    omega2 = np.broadcast_to(values.get("omega2", base.omega2), count)
    need = np.ceil(2 * np.pi / (omega2 * dt_max)).astype(np.int64)
    if sweep.steps_per_cycle is None:
        return ladder(np.ceil(2 * np.pi / (omega2 * STEP_FRACTION * dt_max)))
    steps = np.full(count, int(sweep.steps_per_cycle))
    if np.any(steps < need):
        k = int(np.argmax(need - steps))
        raise ParameterError(
            f"steps_per_cycle = {sweep.steps_per_cycle} is above the RK4 stability limit for some cases of "
            f"sweep {sweep.name!r}: use at least {int(need.max())} (case {k})"
        )
    return steps


def ladder(needed) -> np.ndarray:
    """Steps per revolution on a ladder of rungs 2^(1/4) apart (multiples of 4), at or above
    ``needed``: a case's step depends on the case alone (not on the cases it shares a block
    with), and cases of nearby speeds share a rung, so blocks fill up."""
    rung = np.ceil(4 * np.log2(np.maximum(np.asarray(needed, float), 1.0) / 64.0) - 1e-9)
    return (4 * np.ceil(16 * 2.0 ** (np.maximum(rung, 0) / 4))).astype(np.int64)


def run_summary(sweep: Sweep, lo: int, hi: int) -> xr.Dataset:
    """Summary measures of cases lo..hi-1: one kernel call per n, no Python per case."""
    count = hi - lo
    values = sweep.case_values(lo, hi)
    p, n, lam, omega1 = _constants(sweep, values, count)
    steps = _steps(sweep, values, count)
    status = np.zeros(count, np.int64)
    at = np.zeros(count, np.int64)
    summary = np.zeros((count, integrators.N_SUMMARY))
    # One table of crank-angle terms per (L2/L3, steps) present, shared by its cases.
    keys, tab = np.unique(np.stack([lam, steps.astype(float)], axis=1), axis=0, return_inverse=True)
    tab = tab.ravel().astype(np.int64)
    bank = np.zeros((len(keys), 2 * int(steps.max()), N_RIGID))
    for t, (lam_t, steps_t) in enumerate(keys):
        rigid_table(0.0, math.pi / steps_t, lam_t, bank[t, : 2 * int(steps_t)])
    for key in np.unique(np.stack([n, steps], axis=1), axis=0):
        # Blocks of one n and one step in lockstep, BLOCK cases at most.
        idx = np.flatnonzero((n == key[0]) & (steps == key[1]))
        starts = np.r_[np.arange(0, idx.size, BLOCK), idx.size].astype(np.int64)
        block_steps = np.full(starts.size - 1, key[1], np.int64)
        s_status = np.zeros(idx.size, np.int64)
        s_at = np.zeros(idx.size, np.int64)
        s_summary = np.zeros((idx.size, integrators.N_SUMMARY))
        integrators.rk4_blocks(
            np.ascontiguousarray(p[idx]), bank, tab[idx], starts, block_steps,
            sweep.model == "nonlinear", int(key[0]), float(sweep.cycles), s_status, s_at, s_summary,
        )
        status[idx] = s_status
        summary[idx] = s_summary
        at[idx] = s_at
    failed = status != integrators.OK
    summary[failed] = np.nan
    angle = np.where(failed, 360.0 * at / steps, np.nan)
    station = np.nan_to_num(summary[:, integrators.S_PEAK_STRESS_STATION], nan=1.0)
    x_peak = np.where(failed, np.nan, (2 * station - 1) * p[:, P_L])
    data = {
        "peak_midpoint_deflection": summary[:, integrators.S_PEAK_MID],
        "rms_midpoint_deflection": summary[:, integrators.S_RMS_MID],
        "peak_bending_stress": summary[:, integrators.S_PEAK_STRESS],
        "peak_bending_stress_x": x_peak,
        "peak_joint_force_A": summary[:, integrators.S_PEAK_FA],
        "peak_joint_force_B": summary[:, integrators.S_PEAK_FB],
        "speed_ratio": p[:, P_OMEGA2] / omega1,
        "first_natural_frequency": omega1,
        "steps_per_cycle": steps.astype(np.int32),
        "failure_crank_angle": angle,
        "status": status.astype(np.int8),
    }
    if sweep.stability:
        # One monodromy (2n + 1 linear runs) per case: a Python loop, unlike the summary.
        from .stability import largest_modulus

        data["largest_floquet_modulus"] = np.array(
            [largest_modulus(sweep.mechanism_of({k: v[i] for k, v in values.items()})) for i in range(count)]
        )
    coords = {k: ("case", np.asarray(v)) for k, v in values.items()}
    coords["case"] = np.arange(lo, hi, dtype=np.int64)
    ds = xr.Dataset({k: ("case", v) for k, v in data.items()}, coords=coords)
    return label(ds, {**SUMMARY, "case": ("1", "case index in the sweep's product order")})


def chunk_summary(sweep: Sweep, index: int) -> xr.Dataset:
    lo = index * sweep.cases_per_job
    hi = min(sweep.n_cases, lo + sweep.cases_per_job)
    if not 0 <= index < sweep.n_chunks:
        raise ParameterError(f"chunk {index} is not allowed: sweep {sweep.name!r} has chunks 0..{sweep.n_chunks - 1}")
    ds = run_summary(sweep, lo, hi)
    ds.attrs.update(sweep_attributes(sweep))
    return ds


def sweep_attributes(sweep: Sweep) -> dict:
    import json

    spec = {
        "parameters": {k: [float(x) for x in v] for k, v in sweep.axes.items()},
        "mechanism": sweep.mechanism,
        "cycles": sweep.cycles,
        "steps_per_cycle": sweep.steps_per_cycle,
        "model": sweep.model,
    }
    return {
        **global_attributes(f"flexmech sweep {sweep.name!r}: summary measures of the elastic slider-crank coupler"),
        "sweep_name": sweep.name,
        "sweep": json.dumps(spec, sort_keys=True),
        "integrator": "rk4",
    }


def chunk_histories(sweep: Sweep, index: int) -> xr.Dataset | None:
    """Full histories of the chunk's cases selected by ``sweep.histories``, or None."""
    if not sweep.histories:
        return None
    lo = index * sweep.cases_per_job
    hi = min(sweep.n_cases, lo + sweep.cases_per_job)
    values = sweep.case_values(lo, hi)
    keep = np.ones(hi - lo, bool)
    for k, wanted in sweep.histories.items():
        keep &= np.isin(values[k], np.asarray(wanted, dtype=float))
    settings = Settings(cycles=sweep.cycles, model=sweep.model, steps_per_cycle=sweep.steps_per_cycle)
    parts = []
    for i in np.flatnonzero(keep):
        part = case_or_failure(sweep.mechanism_of({k: v[i] for k, v in values.items()}), settings)
        parts.append(part.drop_vars(["x", "time"]).expand_dims(case=[lo + i]))
    if not parts:
        return None
    return xr.concat(parts, dim="case", join="outer", combine_attrs="override")


def collect(parts, path) -> Path:
    """Combine summary parts lazily with dask and stream them to ``path``."""
    ds = xr.open_mfdataset(sorted(map(str, parts)), combine="nested", concat_dim="case", data_vars="minimal",
                           coords="minimal", compat="override", engine="netcdf4", parallel=False)
    try:
        return write_dataset(ds, path, case_dims=())
    finally:
        ds.close()


def grid(ds: xr.Dataset) -> xr.Dataset:
    """A summary on the sweep's own axes (unstacked), for maps and selections."""
    names = [k for k in SWEEP_PARAMETERS if k in ds.coords and ds[k].dims == ("case",)]
    return ds.set_index(case=names).unstack("case")


def failed(ds: xr.Dataset) -> int:
    return int((ds["status"] != 0).sum())


def write_failures(ds: xr.Dataset, path) -> int:
    """List the failed cases of a summary as CSV; returns their number."""
    names = [k for k in SWEEP_PARAMETERS if k in ds.coords]
    bad = ds.isel(case=np.flatnonzero(ds["status"].values != 0))
    lines = [",".join(["case", *names, "reason", "failure_crank_angle_deg"])]
    for i in range(bad.sizes["case"]):
        c = bad.isel(case=i)
        row = [str(int(c["case"]))] + [f"{float(c[k]):.12g}" for k in names]
        lines.append(",".join(row + [STATUS_FLAGS[int(c["status"])], f"{float(c['failure_crank_angle']):g}"]))
    write_text(path, "\n".join(lines) + "\n")
    return len(lines) - 1


def _progress(done: int, total: int, started: float, stream=sys.stderr) -> None:
    elapsed = time.perf_counter() - started
    rate = done / elapsed if elapsed > 0 else 0.0
    left = (total - done) / rate if rate > 0 else float("nan")
    width = 30
    bar = "#" * int(width * done / total) + "-" * (width - int(width * done / total))
    stream.write(f"\r[{bar}] {done}/{total} cases  {rate:,.0f} cases/s  {left:,.1f} s left ")
    if done == total:
        stream.write("\n")
    stream.flush()


def _chunk_job(sweep: Sweep, index: int, threads: int | None) -> xr.Dataset:
    if threads:
        import numba

        numba.set_num_threads(threads)
    return chunk_summary(sweep, index)


def run(sweep: Sweep, output, scheduler: str | None = None, workers: int | None = None, progress: bool = True) -> xr.Dataset:
    """Run every chunk on a dask.distributed cluster (a LocalCluster unless ``scheduler``
    gives an address), with a progress line, and write the combined summary."""
    from dask.distributed import Client, LocalCluster, as_completed

    out = Path(output)
    if scheduler:
        client = Client(scheduler)
        cluster = None
    else:
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None)
        client = Client(cluster)
    try:
        # One worker process a core, each kernel on one thread: no oversubscription. Workers
        # of an external cluster keep numba's default (all the cores they were given).
        threads = None if scheduler else 1
        futures = [client.submit(_chunk_job, sweep, k, threads, pure=False) for k in range(sweep.n_chunks)]
        parts, done, started = {}, 0, time.perf_counter()
        for future in as_completed(futures):
            part = future.result()
            parts[int(part["case"][0])] = part
            done += part.sizes["case"]
            if progress:
                _progress(done, sweep.n_cases, started)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    ds = xr.concat([parts[k] for k in sorted(parts)], dim="case", data_vars="minimal", coords="minimal",
                   compat="override", combine_attrs="override")
    write_dataset(ds, out)
    return ds

