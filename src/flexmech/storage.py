"""NetCDF-4 files that appear complete or not at all, and that say what they are."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

import xarray as xr

#: Global attribute that marks a file as written by flexmech.
MARK = "flexmech_version"


class DatasetError(ValueError):
    """A file that is missing, unreadable or not a flexmech dataset."""


def encoding_for(ds: xr.Dataset, case_dims: tuple[str, ...] = ()) -> dict:
    """zlib on every data variable, chunked one case at a time; no _FillValue on coordinates."""
    enc = {}
    for name, var in ds.data_vars.items():
        e = {"zlib": True, "complevel": 4, "shuffle": True}
        if var.ndim:
            e["chunksizes"] = tuple(1 if d in case_dims else s for d, s in zip(var.dims, var.shape))
        enc[name] = e
    for name in ds.coords:
        enc[name] = {"_FillValue": None}
    return enc


def check_writable(path) -> Path:
    """``path`` as a Path, or a DatasetError if its folder is missing or read-only."""
    path = Path(path)
    folder = path.parent
    if not folder.is_dir():
        raise DatasetError(f"cannot write {path}: folder {folder} does not exist")
    if not os.access(folder, os.W_OK):
        raise DatasetError(f"cannot write {path}: folder {folder} is not writable")
    return path


def remove_stale_parts(path: Path) -> None:
    """Delete the temporary files an earlier, killed writer of ``path`` left behind.

    One writer per path is the rule in flexmech (one job per output), so a ``.part``
    sibling of ``path`` can only be a leftover.
    """
    for stale in path.parent.glob(f".{path.name}.*.part*"):
        stale.unlink(missing_ok=True)


def write_dataset(ds: xr.Dataset, path, case_dims: tuple[str, ...] = ()) -> Path:
    """Write ``ds`` to ``path`` via a temporary file in the same folder, then rename."""
    path = check_writable(path)
    remove_stale_parts(path)
    folder = path.parent
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".part", dir=folder)
    os.close(fd)
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes 0600; a dataset is for sharing
    try:
        ds.to_netcdf(tmp, format="NETCDF4", engine="netcdf4", encoding=encoding_for(ds, case_dims))
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def write_text(path, text: str) -> Path:
    """Write a small text file (a CSV, a YAML record) whole or not at all."""
    path = check_writable(path)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.part")
    tmp.write_text(text)
    os.replace(tmp, path)
    return path


def read_dataset(path) -> xr.Dataset:
    """Open a flexmech dataset, loaded into memory; a clear DatasetError otherwise."""
    path = Path(path)
    if not path.is_file():
        raise DatasetError(f"{path}: no such file")
    try:
        with xr.open_dataset(path, engine="netcdf4") as ds:
            ds = ds.load()
    except Exception as exc:  # netCDF4 raises OSError, ValueError, RuntimeError alike
        raise DatasetError(f"{path}: not a readable NetCDF file ({exc.__class__.__name__}: {exc})") from None
    if MARK not in ds.attrs:
        raise DatasetError(f"{path}: not a flexmech dataset (no '{MARK}' global attribute)")
    return ds
