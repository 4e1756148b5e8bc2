"""Content digests of NetCDF datasets, independent of flexmech's own code.

A digest covers every variable (name, dimensions, dtype, raw stored values, attributes,
read undecoded; those added since must hold their neutral value, ``ADDED_VARIABLES``, or
are derived results checked elsewhere, ``ADDED_RESULTS``) and
the global attributes, except those that record provenance rather than results (the
commit, the versions, the config as given) and the discovery metadata of ACDD-1.3 added
since: a dataset that hashes the same holds the same numbers, bit for bit, under the same
names, units and labels.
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
    # ACDD-1.3 discovery metadata (flexmech.io.provenance.global_attributes), added after
    # the redesign: it describes the data and where they come from, never a result.
    "summary",
    "keywords",
    "license",
    "creator_name",
    "creator_type",
    "project",
    "processing_level",
    "comment",
    "date_created",  # the source commit's date
    "product_version",
    "id",  # a digest of the file's bytes (flexmech.io.storage.write_dataset)
}

#: Conventions named "CF-1.11" alone before ACDD-1.3 was added to it: hashed without it.
ACDD_CONVENTION = "ACDD-1.3"

#: Variable attributes left out likewise: ACDD's coverage_content_type
#: (flexmech.io.variables.label), metadata added after the redesign.
VARIABLE_METADATA = {"coverage_content_type"}

#: Variables added since, each with the value it must hold in a dataset written before it
#: existed: the slider's offset of the offset slider-crank (0 m: in-line). The digest
#: leaves them out and ``dataset_digest`` checks that value instead.
ADDED_VARIABLES = {"slider_offset": 0.0}
#: Results added since, derived from the digested ones and checked by tests of their own
#: (the crank's driving torque: tests/test_torque.py): left out of the digest.
ADDED_RESULTS = {"crank_torque"}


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
        for name, value in ADDED_VARIABLES.items():
            if name in ds.variables:
                assert np.all(ds.variables[name].values == value), (path, name)
        for name in sorted(set(ds.variables) - set(ADDED_VARIABLES) - ADDED_RESULTS):
            var = ds.variables[name]
            values = np.ascontiguousarray(var.values)
            h.update(
                json.dumps([name, list(var.dims), values.dtype.str, list(values.shape)]).encode()
            )
            h.update(values.tobytes())
            h.update(
                json.dumps(
                    {
                        k: _plain(v)
                        for k, v in sorted(var.attrs.items())
                        if k not in VARIABLE_METADATA
                    },
                    default=str,
                ).encode()
            )
        attrs = {k: _plain(v) for k, v in sorted(ds.attrs.items()) if k not in PROVENANCE}
        if "Conventions" in attrs:
            names = [c.strip() for c in attrs["Conventions"].split(",")]
            attrs["Conventions"] = ", ".join(c for c in names if c != ACDD_CONVENTION)
        h.update(json.dumps(attrs, default=str).encode())
    return h.hexdigest()[:16]
