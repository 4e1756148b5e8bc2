"""Content digests of NetCDF datasets, independent of flexmech's own code.

A digest covers every variable (name, dimensions, dtype, raw stored values, attributes,
read undecoded) and the global attributes, except those that record provenance rather
than results (the commit, the versions, the config as given): a dataset that hashes the
same holds the same numbers, bit for bit, under the same names, units and labels.
"""

from __future__ import annotations

import hashlib
import json

import numpy as np
import xarray as xr

PROVENANCE = {
    "flexmech_git_commit",
    "flexmech_version",
    "numpy_version",
    "numba_version",
    "xarray_version",
    "flexmech_config",  # the config as given: since the redesign it records the filled defaults
    "sweep",  # the sweep as given, likewise
}


def _plain(value):
    if isinstance(value, np.ndarray):
        return [value.dtype.str, value.tolist()]
    if isinstance(value, np.generic):
        return [value.dtype.str, value.item()]
    return value


def dataset_digest(path) -> str:
    """SHA-256 (first 16 hex digits) of the dataset's content, provenance excluded."""
    h = hashlib.sha256()
    with xr.open_dataset(path, decode_cf=False, mask_and_scale=False, decode_times=False) as ds:
        for name in sorted(ds.variables):
            var = ds.variables[name]
            values = np.ascontiguousarray(var.values)
            h.update(
                json.dumps([name, list(var.dims), values.dtype.str, list(values.shape)]).encode()
            )
            h.update(values.tobytes())
            h.update(
                json.dumps(
                    {k: _plain(v) for k, v in sorted(var.attrs.items())}, default=str
                ).encode()
            )
        attrs = {k: _plain(v) for k, v in sorted(ds.attrs.items()) if k not in PROVENANCE}
        h.update(json.dumps(attrs, default=str).encode())
    return h.hexdigest()[:16]
