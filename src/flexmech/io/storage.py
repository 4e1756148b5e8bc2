"""NetCDF-4 files that appear complete or not at all, that say what they are, and that
are checked when they are read.

Every file flexmech writes goes through ``atomic_write``, under these rules
(``check_output``): an output is a regular file or absent (never a folder, a device, a
pipe or a link), never an input of the same run, never a read-only file. The file is
written under a temporary name unique to its writer (``.<name>.<host>.<pid>.<random>.part``,
in the output's folder) and renamed into place: two writers of one path each finish with
a complete file, the last one's. A writer removes only temporary files of its own path
whose writers, on this host, no longer run (``remove_stale_parts``).

Datasets carry HDF5 Fletcher32 checksums on every variable and coordinate that has a
dimension (HDF5 cannot filter a scalar); ``read_dataset`` turns a checksum mismatch into
a DatasetError, and checks the units of every variable against
``flexmech.io.variables.VARIABLES`` and the coordinates against what is physically
possible (``check_dataset``).
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import re
import secrets
import socket
import stat
from pathlib import Path

import netCDF4
import numpy as np
import xarray as xr
from xarray.conventions import encode_dataset_coordinates

from ..errors import DatasetError
from .variables import STATUS_FLAGS, VARIABLES

#: Global attribute that marks a file as written by flexmech.
MARK = "flexmech_version"


def _host_tag() -> str:
    """This host and process-id namespace, in 8 hex digits: where a process id is valid."""
    try:
        namespace = str(os.stat("/proc/self/ns/pid").st_ino)  # containers sharing a folder
    except OSError:
        namespace = ""
    return hashlib.sha256(f"{socket.gethostname()}/{namespace}".encode()).hexdigest()[:8]


#: This host, in the temporary names: a process id means something on its own host only.
_HOST = _host_tag()
#: What follows ``.<name>.`` in a temporary name of ``atomic_write``, exactly.
_PART = re.compile(r"([0-9a-f]{8})\.([0-9]+)\.([0-9a-f]{16})\.part")

_KINDS = (
    (stat.S_ISDIR, "a folder"),
    (stat.S_ISLNK, "a symbolic link"),
    (stat.S_ISCHR, "a character device"),
    (stat.S_ISBLK, "a block device"),
    (stat.S_ISFIFO, "a named pipe"),
    (stat.S_ISSOCK, "a socket"),
)


def _kind(mode: int) -> str:
    return next((what for test, what in _KINDS if test(mode)), "not a regular file")


def encoding_for(ds: xr.Dataset, case_dims: tuple[str, ...] = ()) -> dict:
    """NetCDF encoding: Fletcher32 checksums on every variable and coordinate with a
    dimension, zlib on every data variable, chunked one case at a time along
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
        Scalars get no checksum: HDF5 filters apply to chunked variables only.
    """
    enc = {}
    for name, var in ds.data_vars.items():
        e = {"zlib": True, "complevel": 4, "shuffle": True}
        if var.ndim:
            e["chunksizes"] = tuple(
                1 if d in case_dims else max(1, s) for d, s in zip(var.dims, var.shape)
            )
        enc[name] = e
    for name in ds.coords:
        enc[name] = {"_FillValue": None}
    for name, var in ds.variables.items():
        if var.ndim and var.dtype.kind in "biuf":
            enc[name]["fletcher32"] = True
    return enc


def _same_file(a: Path, b) -> bool:
    try:
        return os.path.samefile(a, b)
    except OSError:  # one is missing: the same only if they name the same place
        return os.path.realpath(a) == os.path.realpath(b)


def check_output(path, inputs=()) -> Path:
    """``path`` as a Path if flexmech may write it; a DatasetError saying why not.

    An output is a regular file or absent, in an existing, writable folder; it is never
    a folder, a device, a named pipe, a socket or a symbolic link, never a read-only file
    (by its mode bits, so that root, whom permissions do not stop, is refused too), and
    never one of ``inputs``. Called before a long computation, and by ``atomic_write``.

    Parameters
    ----------
    path : str or Path
        The file to be written.
    inputs : iterable of str or Path
        The files the same run reads (a config, the parts of a collect).

    Returns
    -------
    Path
        ``path``.

    Raises
    ------
    DatasetError
        If ``path`` breaks one of the rules above.
    """
    text = os.fspath(path)
    if not text.strip():
        raise DatasetError(f"output {text!r} is not allowed: give a file name, e.g. case.nc")
    path = Path(text)
    if text.endswith((os.sep, "/")) or os.path.basename(text) in (".", ".."):
        raise DatasetError(
            f"cannot write {text}: it names a folder; give a file, e.g. {path / 'case.nc'}"
        )
    folder = path.parent
    if not folder.is_dir():
        if folder.exists() or folder.is_symlink():
            raise DatasetError(f"cannot write {path}: {folder} is not a folder")
        raise DatasetError(f"cannot write {path}: folder {folder} does not exist")
    if not os.access(folder, os.W_OK):
        raise DatasetError(f"cannot write {path}: folder {folder} is not writable")
    try:
        st = os.lstat(path)
    except FileNotFoundError:
        st = None
    except OSError as exc:
        raise DatasetError(f"cannot write {path}: {exc.strerror}") from None
    if st is not None:
        if stat.S_ISDIR(st.st_mode):
            raise DatasetError(
                f"cannot write {path}: it is a folder; give a file in it, e.g. {path / 'case.nc'}"
            )
        if not stat.S_ISREG(st.st_mode):
            raise DatasetError(
                f"cannot write {path}: it is {_kind(st.st_mode)}; an output is a regular "
                "file or absent"
            )
        if not st.st_mode & 0o222 or not os.access(path, os.W_OK):
            raise DatasetError(
                f"cannot write {path}: it is read-only (mode {stat.S_IMODE(st.st_mode):04o}); "
                "flexmech replaces only writable files: make it writable or remove it"
            )
    for given in inputs:
        if given is not None and _same_file(path, given):
            raise DatasetError(
                f"cannot write {path}: it is an input of this run ({given}); "
                "give another output file"
            )
    return path


def _alive(pid: int) -> bool:
    if pid <= 0:
        return True  # not a process of ours to judge
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OverflowError):
        return True
    return True


def remove_stale_parts(path: Path) -> list[Path]:
    """Delete the temporary files that killed writers of ``path`` left behind.

    Only names that ``atomic_write`` gives the temporaries of ``path`` are considered,
    matched exactly (no pattern: ``path`` may hold ``*`` or ``[``), and of those only the
    ones whose writer ran on this host and no longer runs: a writer of the same path at
    the same time keeps its temporary file.

    Parameters
    ----------
    path : Path
        The file whose leftovers (``.<name>.<host>.<pid>.<random>.part``, in its
        folder) are deleted.

    Returns
    -------
    list of Path
        The files deleted.
    """
    path = Path(path)
    prefix = f".{path.name}."
    try:
        names = os.listdir(path.parent)
    except OSError:
        return []
    removed = []
    for name in names:
        match = _PART.fullmatch(name[len(prefix) :]) if name.startswith(prefix) else None
        if match is None or match[1] != _HOST:
            continue
        pid = int(match[2])
        if pid == os.getpid() or _alive(pid):
            continue
        stale = path.parent / name
        try:
            if stat.S_ISREG(os.lstat(stale).st_mode):
                stale.unlink()
                removed.append(stale)
        except FileNotFoundError:
            pass
    return removed


def _create_part(path: Path) -> Path:
    """A new, empty temporary file for ``path``, with the mode ``path`` has or would get."""
    try:
        mode = stat.S_IMODE(os.stat(path).st_mode)
    except FileNotFoundError:
        mode = None
    while True:
        tmp = path.with_name(f".{path.name}.{_HOST}.{os.getpid()}.{secrets.token_hex(8)}.part")
        try:
            fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)  # less the umask
        except FileExistsError:
            continue
        except OSError as exc:
            raise DatasetError(f"cannot write {path}: {exc.strerror}") from None
        try:
            if mode is not None:
                os.chmod(fd, mode)  # a file that is replaced keeps its mode
        finally:
            os.close(fd)
        return tmp


def _reason(exc: BaseException, folder: Path) -> str:
    if isinstance(exc, OSError):
        return exc.strerror or str(exc)
    # The NetCDF library says only "HDF error" when a write fails (a full disk, a size
    # limit): give the folder's free space, the likeliest cause.
    try:
        free = os.statvfs(folder)
        space = f"{free.f_bavail * free.f_frsize / 2**20:.0f} MiB free in {folder}"
    except OSError:
        space = f"check the free space in {folder}"
    return f"the NetCDF library failed ({exc}; {space})"


def atomic_write(path, write, inputs=()) -> Path:
    """Write a file whole or not at all: ``write(tmp)`` fills a temporary file in the same
    folder, which is then renamed to ``path``; nothing is left if ``write`` fails.

    Every file flexmech writes (datasets, tables, figures) goes through here, under the
    rules of ``check_output``. The temporary name is unique to the writer, so that
    writers of the same path at once each end with a complete file (the last one stays).

    Parameters
    ----------
    path : str or Path
        The file to write.
    write : callable
        Called with the temporary path (a str); must write the complete file there.
    inputs : iterable of str or Path
        Files the same run reads, which ``path`` must not be.

    Returns
    -------
    Path
        ``path``.

    Raises
    ------
    DatasetError
        If ``path`` may not be written (``check_output``), or writing failed (a full
        disk, say); no temporary file is left.
    """
    inputs = [os.fspath(p) for p in inputs if p is not None]
    path = check_output(path, inputs)
    remove_stale_parts(path)
    tmp = _create_part(path)
    try:
        try:
            write(str(tmp))
        except (OSError, RuntimeError) as exc:  # netCDF4 raises RuntimeError on a failed write
            raise DatasetError(f"cannot write {path}: {_reason(exc, path.parent)}") from None
        check_output(path, inputs)  # it may have changed while it was written
        try:
            os.replace(tmp, path)
        except OSError as exc:
            raise DatasetError(f"cannot write {path}: {exc.strerror}") from None
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    return path


def _with_units(ds: xr.Dataset, path) -> xr.Dataset:
    """``ds`` with the registry's units on every declared variable that has none yet."""
    missing = [
        name
        for name, var in ds.variables.items()
        if name in VARIABLES
        and VARIABLES[name].units is not None
        and "units" not in var.attrs
        and "units" not in var.encoding
    ]
    for name, var in ds.variables.items():
        if name in VARIABLES and "units" in var.attrs:
            want = VARIABLES[name].units
            if var.attrs["units"] != want:
                raise DatasetError(
                    f"cannot write {path}: variable {name!r} is in {var.attrs['units']!r}: "
                    f"flexmech writes it in {want!r} only (flexmech.io.variables.VARIABLES)"
                )
    if not missing:
        return ds
    ds = ds.copy(deep=False)
    for name in missing:
        var = ds.variables[name]
        var.attrs = {**var.attrs, "units": VARIABLES[name].units}
    return ds


def _to_netcdf(ds: xr.Dataset, tmp: str, encoding: dict) -> None:
    options = dict(format="NETCDF4", engine="netcdf4")
    if all(var.chunks is None for var in ds.variables.values()):
        ds.to_netcdf(tmp, encoding=encoding, **options)
        return
    # Dask stores the chunks of a lazy dataset in an order that changes from run to run
    # (its task names hold random tokens), and HDF5 places each variable where it is first
    # written: the same data made other bytes each time. Write the coordinates and the
    # variables in memory first, then each lazy variable alone, loaded, in dataset order:
    # the same bytes every time, and never more than one variable in memory.
    lazy = [name for name, var in ds.data_vars.items() if var.chunks is not None]
    head = ds.drop_vars(lazy).load()
    head.to_netcdf(tmp, encoding={k: encoding[k] for k in head.variables}, **options)
    for name in lazy:
        piece = ds[[name]].load()
        piece.attrs = {}
        piece.to_netcdf(
            tmp, mode="a", encoding={k: encoding[k] for k in piece.variables}, **options
        )
    # Written without its variables, the head listed every non-index coordinate in a
    # global "coordinates" attribute: keep only what a one-shot write gives.
    want = encode_dataset_coordinates(ds)[1].get("coordinates")
    with netCDF4.Dataset(tmp, "a") as nc:
        if want is not None:
            nc.setncattr("coordinates", want)
        elif "coordinates" in nc.ncattrs():
            nc.delncattr("coordinates")


def _stamp_id(tmp: str) -> None:
    """Give the file just written at ``tmp`` its ACDD ``id``: ``flexmech-`` and the first
    32 hex digits of the SHA-256 of its bytes, as written without an id.

    An id from the content is unique without a naming authority to issue one, and the
    same for the same dataset, so that a rerun writes the same bytes.
    """
    with open(tmp, "rb") as f:
        digest = hashlib.file_digest(f, "sha256").hexdigest()
    with netCDF4.Dataset(tmp, "a") as nc:
        nc.setncattr("id", f"flexmech-{digest[:32]}")


def _write_netcdf(ds: xr.Dataset, tmp: str, encoding: dict) -> None:
    _to_netcdf(ds, tmp, encoding)
    _stamp_id(tmp)


def write_dataset(ds: xr.Dataset, path, case_dims: tuple[str, ...] = (), inputs=()) -> Path:
    """Write ``ds`` as NetCDF-4 (``encoding_for``), atomically, byte for byte the same
    for the same dataset (lazy, dask-backed datasets too), with its ACDD ``id``: a
    digest of the file's content (``_stamp_id``), which replaces any ``id`` of ``ds``.

    Parameters
    ----------
    ds : xarray.Dataset
        The dataset; a declared variable without units gets those of
        ``flexmech.io.variables.VARIABLES`` (``ds`` itself is not changed).
    path : str or Path
        The file.
    case_dims : tuple of str
        Dimensions chunked one value at a time (the cases).
    inputs : iterable of str or Path
        Files the same run reads (e.g. the parts ``ds`` is streamed from), which
        ``path`` must not be.

    Returns
    -------
    Path
        ``path``.

    Raises
    ------
    DatasetError
        If ``path`` may not be written (``check_output``), writing failed, or a declared
        variable has units other than the registry's.
    """
    ds = _with_units(ds, path)
    if "id" in ds.attrs:  # that of the dataset it was made from (a part, a file read)
        ds = ds.copy(deep=False)
        ds.attrs = {k: v for k, v in ds.attrs.items() if k != "id"}
    encoding = encoding_for(ds, case_dims)
    return atomic_write(path, lambda tmp: _write_netcdf(ds, tmp, encoding), inputs)


def write_text(path, text: str, inputs=()) -> Path:
    """Write a small text file (a CSV, a YAML record), atomically, in UTF-8.

    Parameters
    ----------
    path : str or Path
        The file.
    text : str
        Its whole content.
    inputs : iterable of str or Path
        The files the same run reads, which ``path`` may not be (``check_output``).

    Returns
    -------
    Path
        ``path``.

    Raises
    ------
    DatasetError
        If ``path`` may not be written (``check_output``) or writing failed.
    """
    return atomic_write(path, lambda tmp: Path(tmp).write_text(text, encoding="utf-8"), inputs)


def manifest(paths, root) -> str:
    """The SHA-256 of each file, in the format of ``sha256sum`` (``sha256sum -c`` checks
    it, run from ``root``).

    Parameters
    ----------
    paths : iterable of str or Path
        The files, each inside ``root``.
    root : str or Path
        The folder the names are relative to.

    Returns
    -------
    str
        One line a file, ``<64 hex digits>  <path relative to root>``, sorted by path
        (so that the same files give the same text), each ending in a newline.

    Raises
    ------
    DatasetError
        If a file is missing, not a regular file, unreadable or outside ``root``, or its
        name holds a newline or a backslash (``sha256sum`` would escape it).
    """
    root = Path(os.path.abspath(root))
    lines = {}
    for path in map(Path, paths):
        try:
            name = Path(os.path.abspath(path)).relative_to(root).as_posix()
        except ValueError:
            raise DatasetError(
                f"cannot list {path} in a manifest of {root}: not inside it"
            ) from None
        if "\n" in name or "\\" in name:
            raise DatasetError(
                f"cannot list {path!r} in a manifest: sha256sum escapes a name with a newline "
                "or a backslash"
            )
        try:
            if not stat.S_ISREG(os.stat(path).st_mode):
                raise DatasetError(f"cannot list {path} in a manifest: not a regular file")
            with open(path, "rb") as f:
                lines[name] = hashlib.file_digest(f, "sha256").hexdigest()
        except OSError as exc:
            raise DatasetError(f"cannot list {path} in a manifest: {exc.strerror}") from None
    return "".join(f"{digest}  {name}\n" for name, digest in sorted(lines.items()))


def write_manifest(path, files) -> Path:
    """Write the manifest (``manifest``) of ``files``, relative to the folder of ``path``.

    Parameters
    ----------
    path : str or Path
        The manifest, e.g. ``results/MANIFEST.sha256``, written atomically; never one of
        ``files``.
    files : iterable of str or Path
        The files it lists, inside the folder of ``path``.

    Returns
    -------
    Path
        ``path``.

    Raises
    ------
    DatasetError
        As ``manifest``, or if ``path`` may not be written (``check_output``).
    """
    files = list(files)
    path = check_output(path, inputs=files)  # before the files are read
    return write_text(path, manifest(files, path.parent), inputs=files)


#: Coordinates that can only lie in a range: (lowest, highest, lowest allowed itself,
#: whole numbers only).
_RANGES = {
    "omega2": (0.0, math.inf, False, False),
    "peak_speed": (0.0, math.inf, False, False),
    "L3": (0.0, math.inf, False, False),
    "E": (0.0, math.inf, False, False),
    "rho": (0.0, math.inf, False, False),
    "b": (0.0, math.inf, False, False),
    "h": (0.0, math.inf, False, False),
    "mass_ratio": (0.0, math.inf, True, False),
    "length_ratio": (0.0, 1.0, False, False),
    "offset_ratio": (-1.0, 1.0, False, False),
    "ground_ratio": (0.0, math.inf, False, False),
    "rocker_ratio": (0.0, math.inf, False, False),
    "rocker_inertia_ratio": (0.0, math.inf, False, False),
    "speed_ratio": (0.0, math.inf, True, False),
    "axial_load": (0.0, math.inf, True, False),
    "case": (0, math.inf, True, True),
    "station": (1, math.inf, True, True),
    "n_masses": (0, math.inf, True, True),  # 0: a four-bar's rigid coupler
    "multiplier": (1, math.inf, True, True),
    "mode": (1, math.inf, True, True),
    "n_ladder": (1, math.inf, True, True),
    "n_pair": (1, math.inf, True, True),
    "steps": (1, math.inf, True, True),
    "galerkin_modes": (1, math.inf, True, True),
}


def _check_units(ds: xr.Dataset, where) -> None:
    for name, var in ds.variables.items():
        name = str(name)
        if name not in VARIABLES:
            raise DatasetError(
                f"{where}: variable {name!r} is not allowed: a flexmech dataset holds only "
                "the variables of flexmech.io.variables.VARIABLES"
            )
        want = VARIABLES[name].units
        got = var.attrs.get("units", var.encoding.get("units"))
        if got == want:
            continue
        if want is None:
            raise DatasetError(f"{where}: variable {name!r} has units {got!r}: it is a flag")
        found = "no units" if got is None else f"units {got!r}"
        raise DatasetError(
            f"{where}: variable {name!r} has {found}: flexmech writes it in {want!r} only "
            "(flexmech.io.variables.VARIABLES)"
        )


def _check_coordinates(ds: xr.Dataset, where) -> None:
    def refuse(name, what, allowed):
        """Raise the DatasetError: ``name`` ``what`` is not allowed, ``allowed`` is."""
        raise DatasetError(f"{where}: {name} {what} is not allowed: {allowed}")

    for name, (lo, hi, closed, whole) in _RANGES.items():
        if name not in ds.variables:
            continue
        v = np.asarray(ds[name].values, dtype=float).ravel()
        bad = ~np.isfinite(v) | (v < lo) | (v <= lo if not closed else False) | (v > hi)
        if whole:
            bad |= v != np.round(v)
        if bad.any():
            kind = "whole numbers" if whole else "values"
            bounds = f"{'[' if closed else '('}{lo:g}, {hi:g}{']' if hi < math.inf else ')'}"
            refuse(name, f"= {v[bad][0]:g}", f"{kind} in {bounds}")
    cycles = ds.attrs.get("cycles")
    if cycles is None and isinstance(ds.attrs.get("sweep"), str):  # a sweep's, in its JSON
        try:
            cycles = json.loads(ds.attrs["sweep"]).get("cycles")
        except (ValueError, AttributeError):
            cycles = None
    top = 360.0 * float(cycles) if isinstance(cycles, (int, float, np.number)) else math.inf
    if not top > 0:
        refuse("the cycles attribute", f"= {cycles}", "a number of revolutions > 0")
    span = f"[0, {top:g}] degree" if top < math.inf else "[0, 360 cycles] degree"
    if "crank_angle" in ds.variables:
        angle = np.asarray(ds["crank_angle"].values, dtype=float).ravel()
        outside = ~np.isfinite(angle) | (angle < 0) | (angle > top * (1 + 1e-12))
        if outside.any():
            refuse("crank_angle", f"= {angle[outside][0]:g} degree", f"crank angles in {span}")
        step = np.diff(angle)
        if (step <= 0).any() or (step.size > 1 and np.ptp(step) > 1e-9 * step.max()):
            refuse("crank_angle", "out of even, increasing steps", "samples one step apart")
    if "failure_crank_angle" in ds.variables:
        angle = np.asarray(ds["failure_crank_angle"].values, dtype=float).ravel()
        angle = angle[~np.isnan(angle)]
        outside = ~np.isfinite(angle) | (angle < 0) | (angle > top * (1 + 1e-12))
        if outside.any():
            refuse("failure_crank_angle", f"= {angle[outside][0]:g} degree", f"NaN or in {span}")
    if "status" in ds.variables:
        flags = np.asarray(ds["status"].values).ravel()
        unknown = ~np.isin(flags, list(STATUS_FLAGS))
        if unknown.any():
            refuse("status", f"= {flags[unknown][0]}", f"the flags {sorted(STATUS_FLAGS)}")
        # A case that ran has a value in every variable: a variable with none for every
        # such case lost its data (HDF5 reads a chunk whose index entry is damaged as
        # missing, that is as fill values, and the chunk index has no checksum).
        ok = ds["status"] == 0
        for name, var in ds.data_vars.items():
            if name == "failure_crank_angle" or var.dtype.kind != "f" or not ok.any():
                continue
            if set(ok.dims) <= set(var.dims) and not np.isfinite(var.where(ok)).any():
                refuse(
                    f"variable {name!r}",
                    "with no value for any case that ran ok",
                    "a value where status is ok (a chunk of the file is missing or damaged)",
                )
    if "time" in ds.variables:
        time = ds["time"]
        if not np.isfinite(time.values).all() or (time.values < 0).any():
            refuse("time", "< 0 or not finite", "times >= 0 s since the start from rest")
        if {"crank_angle", "omega2"} <= set(ds.variables) and "crank_angle" in time.dims:
            # time = theta2 / omega2, written so: a cheap check of both and of omega2.
            expected = (ds["crank_angle"] * (np.pi / 180.0) / ds["omega2"]).broadcast_like(time)
            if not np.allclose(time, expected.transpose(*time.dims), rtol=1e-9, atol=0):
                refuse("time", "differs from crank_angle / omega2", "time = theta2 / omega2")


def check_dataset(ds: xr.Dataset, where="dataset") -> None:
    """A DatasetError if ``ds`` holds what no flexmech dataset can.

    Cheap checks of what a reader can tell without the computation: every variable is
    declared in ``flexmech.io.variables.VARIABLES`` and has its units there; case
    coordinates lie in their ranges (speeds and sizes > 0, 0 < L2/L3 < 1, counts whole
    and >= 1); ``crank_angle`` rises in even steps within [0, 360 cycles] degree, as
    does a ``failure_crank_angle``; ``status`` is a known flag; ``time`` is
    theta2/omega2.

    Parameters
    ----------
    ds : xarray.Dataset
        A dataset as read (loaded).
    where : str or Path
        Where it came from, for the message.

    Raises
    ------
    DatasetError
        Naming the variable, the value found and what is allowed.
    """
    _check_units(ds, where)
    _check_coordinates(ds, where)


def read_dataset(path) -> xr.Dataset:
    """Open a flexmech dataset, loaded into memory and checked; a clear DatasetError
    otherwise.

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
        If the file is missing, not a regular file, not readable as NetCDF, damaged (a
        checksum does not match), has no ``flexmech_version`` global attribute
        (``MARK``), or holds what no flexmech dataset can (``check_dataset``).
    """
    path = Path(path)
    try:
        st = os.stat(path)
    except FileNotFoundError:
        raise DatasetError(f"{path}: no such file") from None
    except OSError as exc:
        raise DatasetError(f"{path}: cannot be read ({exc.strerror})") from None
    if not stat.S_ISREG(st.st_mode):
        raise DatasetError(
            f"{path}: is {_kind(st.st_mode)}, not a dataset: give a NetCDF file written by flexmech"
        )
    try:
        ds = xr.open_dataset(path, engine="netcdf4")
    except Exception as exc:  # netCDF4 raises OSError, ValueError, RuntimeError alike
        raise DatasetError(
            f"{path}: not a readable NetCDF file, or a damaged one ({exc.__class__.__name__}: "
            f"{exc})"
        ) from None
    try:
        with ds:
            ds = ds.load()
    except Exception as exc:
        raise DatasetError(
            f"{path}: damaged: its data do not match their checksums or cannot be decoded "
            f"({exc.__class__.__name__}: {exc})"
        ) from None
    if MARK not in ds.attrs:
        raise DatasetError(f"{path}: not a flexmech dataset (no '{MARK}' global attribute)")
    check_dataset(ds, path)
    return ds
