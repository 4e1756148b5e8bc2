"""What the layered redesign promised: one registry, one constants builder, one chunking."""

import numpy as np
import pytest
import xarray as xr

from flexmech import Mechanism, ParameterError
from flexmech.io.variables import VARIABLES, label
from flexmech.solve.drivers import case_constants
from flexmech.solve.linkages import kernel_constants
from flexmech.studies import chunks
from flexmech.studies.sweep import Sweep, columns


def test_labelling_a_name_the_registry_does_not_declare_is_an_error():
    ds = xr.Dataset({"deflection": ("station", [0.0]), "mystery": ((), 1.0)})
    with pytest.raises(KeyError, match="'mystery' is not declared"):
        label(ds)


def test_every_declared_variable_has_a_long_name_and_units_but_the_flag():
    for name, var in VARIABLES.items():
        assert var.long_name, name
        assert (var.units is None) == (name == "status"), name


def test_labels_come_from_the_registry():
    ds = label(xr.Dataset({"bending_stress": ("station", [1.0])}, coords={"station": [1]}))
    assert ds["bending_stress"].attrs == {
        "units": "Pa",
        "long_name": VARIABLES["bending_stress"].long_name,
        "coverage_content_type": "modelResult",  # ACDD-1.3, ISO 19115-1 code
    }
    assert ds["station"].attrs["units"] == "1"
    assert ds["station"].attrs["coverage_content_type"] == "coordinate"


def test_the_sweep_and_one_case_build_the_same_kernel_constants_bit_for_bit():
    sweep = Sweep(
        "t", axes={"omega2": [40.0, 55.5], "length_ratio": [0.3], "n_masses": [7], "h": [0.003]}
    )
    values = sweep.case_values(0, sweep.n_cases)
    rows = kernel_constants(columns(sweep, values, sweep.n_cases), sweep.n_cases)
    for i in range(sweep.n_cases):
        one = case_constants(sweep.mechanism_of({k: v[i] for k, v in values.items()}))
        assert np.array_equal(rows[i], one[0])


def test_kernel_constants_are_the_thesis_example_by_hand():
    # m = rho b h L3 / n, EI = E b h^3 / 12, l = L3 / (2n), sigma = (h/2)/I (docs/conventions.md).
    mech = Mechanism(n_masses=4)
    p = case_constants(mech)[0]
    b, h, L3 = 0.0254, 0.00206, 0.3048
    I = b * h**3 / 12
    assert p[3] == pytest.approx(2770.0 * b * h * L3 / 4, rel=1e-15)
    assert p[5] == pytest.approx(6.9e10 * I, rel=1e-15)
    assert p[6] == pytest.approx(L3 / 8, rel=1e-15)
    assert p[7] == pytest.approx(h / 2 / I, rel=1e-15)


def test_chunks_cover_every_case_once_and_refuse_others():
    ranges = [chunks.case_range(10, 4, k, "x") for k in range(chunks.n_chunks(10, 4))]
    assert ranges == [(0, 4), (4, 8), (8, 10)]
    with pytest.raises(ParameterError, match="chunk 3 is not allowed: x has chunks 0..2"):
        chunks.case_range(10, 4, 3, "x")


def test_collect_of_files_equals_collect_of_datasets(tmp_path):
    from flexmech.io.storage import write_dataset
    from flexmech.studies.sweep import chunk_summary

    sweep = Sweep(
        "t", axes={"omega2": [40.0, 50.0, 60.0], "n_masses": [3]}, cycles=0.2, cases_per_job=2
    )
    parts = [chunk_summary(sweep, k) for k in range(sweep.n_chunks)]
    paths = [write_dataset(p, tmp_path / f"part_{k}.nc") for k, p in enumerate(parts)]
    from_files = chunks.collect(paths)
    try:
        xr.testing.assert_identical(from_files.load(), chunks.collect(parts))
    finally:
        from_files.close()
