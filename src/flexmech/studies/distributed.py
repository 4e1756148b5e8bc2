"""Running a sweep's chunks on a dask.distributed cluster, with a progress line."""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numba
import xarray as xr
from dask.distributed import Client, LocalCluster, as_completed

from ..io.storage import write_dataset
from .chunks import collect
from .sweep import Sweep, chunk_summary


def progress_line(done: int, total: int, started: float, stream=sys.stderr) -> None:
    """Rewrite one line: a bar, cases done, cases per second, time left.

    Parameters
    ----------
    done, total : int
        Cases done so far and in all (total >= 1); a newline follows when they match.
    started : float
        ``time.perf_counter()`` at the start [s].
    stream : file-like
        Where to write (default: ``sys.stderr`` as it was at import).
    """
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
        numba.set_num_threads(threads)
    return chunk_summary(sweep, index)


def run(
    sweep: Sweep,
    output,
    scheduler: str | None = None,
    workers: int | None = None,
    progress: bool = True,
) -> xr.Dataset:
    """Run every chunk of ``sweep`` on dask and write the combined summary to ``output``.

    Parameters
    ----------
    sweep : Sweep
        The sweep.
    output : str or Path
        NetCDF file for the summary.
    scheduler : str, optional
        Address of a running dask scheduler; default: a LocalCluster of one worker
        process per core, each kernel on one thread (no oversubscription).
    workers : int, optional
        LocalCluster worker processes.
    progress : bool
        Show a progress line on stderr.

    Returns
    -------
    xarray.Dataset
        The summary, on a ``case`` dimension.
    """
    out = Path(output)
    if scheduler:
        client = Client(scheduler)
        cluster = None
    else:
        cluster = LocalCluster(
            n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None
        )
        client = Client(cluster)
    try:
        # Workers of an external cluster keep numba's default (all the cores they were given).
        threads = None if scheduler else 1
        futures = [
            client.submit(_chunk_job, sweep, k, threads, pure=False) for k in range(sweep.n_chunks)
        ]
        parts, done, started = {}, 0, time.perf_counter()
        for future in as_completed(futures):
            part = future.result()
            parts[int(part["case"][0])] = part
            done += part.sizes["case"]
            if progress:
                progress_line(done, sweep.n_cases, started)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    ds = collect([parts[k] for k in sorted(parts)])
    write_dataset(ds, out)
    return ds
