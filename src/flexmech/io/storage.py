"""NetCDF-4 files that appear complete or not at all, and that say what they are."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

import xarray as xr

from ..errors import DatasetError

#: Global attribute that marks a file as written by flexmech.
MARK = "flexmech_version"


def encoding_for(ds: xr.Dataset, case_dims: tuple[str, ...] = ()) -> dict:
    """NetCDF encoding: zlib on every data variable, chunked one case at a time along
    ``case_dims``, no _FillValue on coordinates (CF).

    Parameters
    ----------
    ds : xarray.Dataset
        The dataset to write.
    case_dims : tuple of str
        Dimensions chunked one value at a time (the cases); the other dimensions are
        one chunk each.

    Returns
    -------
    dict
        The ``encoding`` argument of ``xarray.Dataset.to_netcdf``, by variable name.
    """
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
    """``path`` as a Path, or a DatasetError if its folder is missing or read-only.

    Called before a long computation, so that it does not end with nowhere to write.

    Parameters
    ----------
    path : str or Path
        The file to be written.

    Returns
    -------
    Path
        ``path``.

    Raises
    ------
    DatasetError
        If the folder of ``path`` does not exist or is not writable.
    """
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

    Parameters
    ----------
    path : Path
        The file whose leftovers (``.<name>.*.part``, in its folder) are deleted.
    """
    for stale in path.parent.glob(f".{path.name}.*.part*"):
        stale.unlink(missing_ok=True)


def atomic_write(path, write) -> Path:
    """Write a file whole or not at all: ``write(tmp)`` fills a temporary file in the same
    folder, which is then renamed to ``path``; nothing is left if ``write`` fails.

    Every file flexmech writes (datasets, tables, figures) goes through here.

    Parameters
    ----------
    path : str or Path
        The file to write.
    write : callable
        Called with the temporary path (a str); must write the complete file there.

    Returns
    -------
    Path
        ``path``.

    Raises
    ------
    DatasetError
        If the folder is missing or not writable.
    """
    path = check_writable(path)
    remove_stale_parts(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".part", dir=path.parent)
    os.close(fd)
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes 0600; results are for sharing
    try:
        write(tmp)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def write_dataset(ds: xr.Dataset, path, case_dims: tuple[str, ...] = ()) -> Path:
    """Write ``ds`` as NetCDF-4 (``encoding_for``), atomically.

    Parameters
    ----------
    ds : xarray.Dataset
        The dataset.
    path : str or Path
        The file.
    case_dims : tuple of str
        Dimensions chunked one value at a time (the cases).

    Returns
    -------
    Path
        ``path``.

    Raises
    ------
    DatasetError
        If the folder is missing or not writable.
    """
    encoding = encoding_for(ds, case_dims)
    return atomic_write(
        path, lambda tmp: ds.to_netcdf(tmp, format="NETCDF4", engine="netcdf4", encoding=encoding)
    )


def write_text(path, text: str) -> Path:
    """Write a small text file (a CSV, a YAML record), atomically.

    Parameters
    ----------
    path : str or Path
        The file.
    text : str
        Its whole content (written in the locale's default encoding).

    Returns
    -------
    Path
        ``path``.

    Raises
    ------
    DatasetError
        If the folder is missing or not writable.
    """
    return atomic_write(path, lambda tmp: Path(tmp).write_text(text))


def read_dataset(path) -> xr.Dataset:
    """Open a flexmech dataset, loaded into memory; a clear DatasetError otherwise.

    Parameters
    ----------
    path : str or Path
        A NetCDF file written by flexmech.

    Returns
    -------
    xarray.Dataset
        Its content, loaded (the file is closed).

    Raises
    ------
    DatasetError
        If the file is missing, not readable as NetCDF, or has no ``flexmech_version``
        global attribute (``MARK``).
    """
    path = Path(path)
    if not path.is_file():
        raise DatasetError(f"{path}: no such file")
    try:
        with xr.open_dataset(path, engine="netcdf4") as ds:
            ds = ds.load()
    except Exception as exc:  # netCDF4 raises OSError, ValueError, RuntimeError alike
        raise DatasetError(
            f"{path}: not a readable NetCDF file ({exc.__class__.__name__}: {exc})"
        ) from None
    if MARK not in ds.attrs:
        raise DatasetError(f"{path}: not a flexmech dataset (no '{MARK}' global attribute)")
    return ds
