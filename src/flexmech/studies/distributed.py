"""Running a sweep's chunks on a dask.distributed cluster, with a progress line.

The cluster is quiet: an address that cannot be reached is one ParameterError line
within ``SCHEDULER_TIMEOUT``; on Ctrl-C the cluster is closed and the KeyboardInterrupt
passes on without the workers' tracebacks; the messages dask logs while it shuts a
cluster down (a closed comm at the end of a good sweep) are not shown.
"""

from __future__ import annotations

import contextlib
import gc
import logging
import signal
import socket
import sys
import threading
import time
from pathlib import Path

import dask.utils
import numba
import xarray as xr
from dask.distributed import Client, KilledWorker, LocalCluster, as_completed
from distributed.comm.addressing import parse_address, parse_host_port

from ..errors import ParameterError, SolverError
from ..io.storage import write_dataset
from .chunks import collect
from .sweep import Sweep, chunk_summary, record_warnings

#: How long to try to reach a dask scheduler given by address (a dask time string).
SCHEDULER_TIMEOUT = "5s"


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


@contextlib.contextmanager
def _quiet_dask():
    """Hide dask's own log lines (comms closing as a cluster shuts down): errors that
    matter reach the caller as exceptions."""
    log = logging.getLogger("distributed")
    level = log.level
    log.setLevel(logging.CRITICAL)
    try:
        yield
    finally:
        log.setLevel(level)


def _unreachable(scheduler: str, reason) -> ParameterError:
    reason = str(reason).splitlines()[0] if str(reason) else reason.__class__.__name__
    return ParameterError(
        f"cannot reach the dask scheduler at {scheduler!r}: {reason} (give the address of a "
        "running scheduler, e.g. tcp://host:8786, or leave --scheduler out for a LocalCluster)"
    )


def _connect(scheduler: str) -> Client:
    # The address is parsed, and a TCP one tried, before a Client is made: a Client that
    # fails to start leaves a loop behind it, which a later Client can wait on.
    seconds = dask.utils.parse_timedelta(SCHEDULER_TIMEOUT)
    try:
        kind, where = parse_address(scheduler)
        if kind == "tcp":
            host, port = parse_host_port(where, default_port=8786)
            if not host:
                raise ValueError("no host")
            socket.create_connection((host, port), timeout=seconds).close()
    except (OSError, ValueError, TypeError) as exc:
        raise _unreachable(scheduler, exc) from None
    try:
        # Not the default scheduler of dask: a client that failed to connect would stay it,
        # and every dask computation of this process after it would wait for it.
        return Client(scheduler, timeout=SCHEDULER_TIMEOUT, set_as_default=False)
    except (OSError, ValueError, TypeError, TimeoutError) as exc:
        gc.collect()  # the failed Client's loop goes now, not while another one starts
        raise _unreachable(scheduler, exc) from None


def _local_cluster(workers: int | None) -> LocalCluster:
    # The workers are started with SIGINT ignored (they inherit it): Ctrl-C reaches this
    # process alone, which closes the cluster; no worker prints a traceback.
    main = threading.current_thread() is threading.main_thread()
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN) if main else None
    # (A Ctrl-C in the second or two the workers take to start is not seen: press it again.)
    try:
        return LocalCluster(
            n_workers=workers,
            threads_per_worker=1,
            processes=True,
            dashboard_address=None,
            silence_logs=logging.CRITICAL,
        )
    except (RuntimeError, OSError, TimeoutError) as exc:
        raise SolverError(f"cannot start a dask LocalCluster: {exc}".splitlines()[0]) from None
    finally:
        if main:
            signal.signal(signal.SIGINT, previous)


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
    with _quiet_dask():
        if scheduler:
            client, cluster = _connect(scheduler), None
        else:
            cluster = _local_cluster(workers)
            try:
                client = Client(cluster, set_as_default=False)
            except BaseException:
                cluster.close()
                raise
    futures, done = [], 0
    try:
        # Workers of an external cluster keep numba's default (all the cores they were given).
        threads = None if scheduler else 1
        futures = [
            client.submit(_chunk_job, sweep, k, threads, pure=False) for k in range(sweep.n_chunks)
        ]
        parts, done, started = {}, 0, time.perf_counter()
        for future in as_completed(futures, loop=client.loop):
            try:
                part = future.result()
            except KilledWorker as exc:
                raise SolverError(
                    f"sweep {sweep.name!r}: a dask worker died running a chunk ({exc}); "
                    "try fewer --cases-per-job or more memory per worker"
                ) from None
            parts[int(part["case"][0])] = part
            done += part.sizes["case"]
            if progress:
                progress_line(done, sweep.n_cases, started)
    finally:
        if progress and 0 < done < sweep.n_cases:
            sys.stderr.write("\n")  # end the progress line before a message after it
        with _quiet_dask():
            for future in futures:
                future.cancel()
            client.close()
            if cluster is not None:
                cluster.close()
    ds = collect([parts[k] for k in sorted(parts)])
    record_warnings(ds)
    write_dataset(ds, out)
    return ds
