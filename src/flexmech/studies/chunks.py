"""What every chunked study shares: chunk -> case range, the collect, the failure table.

A study enumerates its cases in a fixed order and cuts them into chunks of
``cases_per_job``; each chunk is one workflow job (or one dask task) and one NetCDF part
with a ``case`` dimension. ``collect`` concatenates the parts, ``write_failures`` lists
the cases that failed.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import xarray as xr

from ..errors import ParameterError
from ..io.storage import write_text
from ..io.variables import STATUS_FLAGS


def n_chunks(n_cases: int, cases_per_job: int) -> int:
    """Number of chunks of at most ``cases_per_job`` cases.

    Parameters
    ----------
    n_cases : int
        Size of the study.
    cases_per_job : int
        Largest chunk, >= 1.

    Returns
    -------
    int
        ceil(n_cases / cases_per_job).
    """
    return math.ceil(n_cases / cases_per_job)


def case_range(n_cases: int, cases_per_job: int, index: int, what: str) -> tuple[int, int]:
    """Cases lo..hi-1 of chunk ``index``; a ParameterError names the allowed chunks.

    Parameters
    ----------
    n_cases, cases_per_job : int
        Size of the study and of its chunks.
    index : int
        The chunk.
    what : str
        The study, for the message (e.g. "sweep 'design'").

    Returns
    -------
    lo, hi : int
        The chunk's first case and one past its last.

    Raises
    ------
    ParameterError
        If ``index`` is not in 0 .. n_chunks - 1.
    """
    last = n_chunks(n_cases, cases_per_job) - 1
    if not 0 <= index <= last:
        raise ParameterError(f"chunk {index} is not allowed: {what} has chunks 0..{last}")
    lo = index * cases_per_job
    return lo, min(n_cases, lo + cases_per_job)


def collect(parts) -> xr.Dataset:
    """Concatenate chunk parts along ``case``, in chunk order.

    Parameters
    ----------
    parts : list of paths, or list of xarray.Dataset
        Files are opened lazily with dask (``open_mfdataset``) and streamed when written,
        so a sweep larger than memory is collected; datasets are concatenated as they are.
        Variables without a ``case`` dimension are taken from the first part.

    Returns
    -------
    xarray.Dataset
        The global attributes are those of the first part but its ACDD ``id``, which names
        that part's file (close the dataset when done if it was opened from files).
    """
    options = dict(
        data_vars="minimal",
        coords="minimal",
        compat="override",
        combine_attrs="override",
        join="outer",
    )
    if all(isinstance(p, xr.Dataset) for p in parts):
        ds = xr.concat(parts, dim="case", **options)
    else:
        ds = xr.open_mfdataset(
            sorted(map(str, parts)),
            combine="nested",
            concat_dim="case",
            engine="netcdf4",
            parallel=False,
            **options,
        )
    ds.attrs.pop("id", None)
    return ds


def part_warnings(parts) -> list[str]:
    """The distinct physical warnings recorded in the parts (files or datasets), sorted.

    Parameters
    ----------
    parts : list of paths, or list of xarray.Dataset
        The chunk parts; files are opened only for their attributes.

    Returns
    -------
    list of str
        The messages of their ``warnings`` attributes ("; "-separated), each once.
    """
    found = set()
    for part in parts:
        if isinstance(part, xr.Dataset):
            text = part.attrs.get("warnings", "")
        else:
            with xr.open_dataset(part, engine="netcdf4") as ds:
                text = ds.attrs.get("warnings", "")
        found.update(w for w in text.split("; ") if w)
    return sorted(found)


def failed_rows(ds: xr.Dataset, names: list[str]) -> list[list[str]]:
    """Rows (values of ``names``, reason, crank angle) of the failed cases of ``ds``.

    Parameters
    ----------
    ds : xarray.Dataset
        A study's dataset with ``status`` and ``failure_crank_angle``, on a ``case``
        dimension or on the grid dimensions ``names``.
    names : list of str
        The case coordinates to list.

    Returns
    -------
    list of list of str
        Per failed case: the values of ``names`` (12 significant digits), the status
        flag meaning (``io.variables.STATUS_FLAGS``), the crank angle [degree].
    """
    flat = ds if "case" in ds.dims else ds.stack(case=[k for k in names if k in ds.dims])
    rows = []
    for i in np.flatnonzero(flat["status"].values != 0):
        c = flat.isel(case=i)
        values = [f"{c[k].item():.12g}" for k in names]
        rows.append(
            values + [STATUS_FLAGS[int(c["status"])], f"{float(c['failure_crank_angle']):g}"]
        )
    return rows


def write_failures(ds: xr.Dataset, names: list[str], path) -> int:
    """List the failed cases of ``ds`` as CSV (a header alone when none); their number.

    Parameters
    ----------
    ds : xarray.Dataset
        A study's dataset with ``status`` and ``failure_crank_angle``, on a ``case``
        dimension or on the grid dimensions ``names``.
    names : list of str
        The case coordinates, the columns before the reason.
    path : str or Path
        The CSV file, written atomically, always: a rerun with no failures leaves a header
        alone, never an earlier list.

    Returns
    -------
    int
        The number of failed cases.

    Raises
    ------
    DatasetError
        If ``path`` may not be written (``flexmech.io.storage.check_output``) or writing
        failed (a full disk); no temporary file is left.
    """
    rows = failed_rows(ds, names)
    lines = [",".join([*names, "reason", "failure_crank_angle_deg"])] + [",".join(r) for r in rows]
    write_text(Path(path), "\n".join(lines) + "\n")
    return len(rows)
