"""Archive-grade datasets: ACDD-1.3 discovery attributes, a date from the source, an id
from the content, a SHA-256 manifest, and ``flexmech info`` printing the provenance.

The ACDD rules are those of the Attribute Conventions for Dataset Discovery 1.3
(https://wiki.esipfed.org/Attribute_Convention_for_Data_Discovery_1-3), as scored by the
IOOS compliance checker (``compliance-checker --test=acdd:1.3``).
"""

import hashlib
import json
import re
import subprocess
import sys
import tomllib
from datetime import UTC, datetime
from pathlib import Path

import pytest
import yaml

import flexmech
from flexmech.cli import main
from flexmech.errors import DatasetError
from flexmech.io import provenance
from flexmech.io.storage import manifest, read_dataset, write_dataset, write_manifest

REPO = Path(__file__).resolve().parents[1]
CHECKER = str(Path(sys.executable).with_name("compliance-checker"))

#: The recommended ACDD attributes flexmech does not write, and why: no place on Earth
#: and no calendar time (geospatial_*, time_coverage_*: a simulated mechanism, its time
#: counted from the start); no CF standard name for any of its quantities
#: (standard_name_vocabulary); no e-mail, web address, publisher, naming authority or
#: funder to name (creator_url, creator_email, publisher_*, naming_authority,
#: acknowledgment).
NOT_WRITTEN = {
    "acknowledgment/acknowledgement not present",
    "creator_url not present",
    "creator_email not present",
    "naming_authority not present",
    "publisher_name not present",
    "publisher_url not present",
    "publisher_email not present",
    "standard_name_vocabulary not present",
    *(
        f"{name} not present"
        for name in (
            "geospatial_bounds",
            "geospatial_bounds_crs",
            "geospatial_bounds_vertical_crs",
            "geospatial_lat_min",
            "geospatial_lat_max",
            "geospatial_lon_min",
            "geospatial_lon_max",
            "geospatial_vertical_min",
            "geospatial_vertical_max",
            "geospatial_vertical_positive",
            "time_coverage_start",
            "time_coverage_end",
            "time_coverage_duration",
            "time_coverage_resolution",
        )
    ),
    "geospatial_lat_min/max attribute not found, CF-1.6 spec chapter 4.1",
    "geospatial_lon_min/max attribute not found, CF-1.6 spec chapter 4.1",
}


def acdd_report(path) -> dict:
    """The compliance checker's ACDD-1.3 report of ``path`` (its JSON)."""
    proc = subprocess.run(
        [CHECKER, "--test=acdd:1.3", "--format=json", "--output=-", str(path)],
        capture_output=True,
        text=True,
    )
    return json.loads(proc.stdout[proc.stdout.index("{") :])["acdd:1.3"]


def check_acdd(path) -> tuple[int, int]:
    """Assert what ACDD asks of ``path`` is there but what cannot apply; (score, possible).

    Highly recommended: every global attribute (title, summary, keywords, Conventions
    with ACDD-1.3) and, on every data variable, long_name, units and
    coverage_content_type; only standard_name fails, which no quantity here has in the CF
    table. Recommended: all but ``NOT_WRITTEN``; date_created in ISO 8601.
    """
    report = acdd_report(path)
    names = {r["name"] for r in report["high_priorities"]}
    assert {"Global Attributes", "high"} <= names  # title/keywords/summary, Conventions
    for result in report["high_priorities"]:
        scored, possible = result["value"]
        if scored < possible:
            assert result["name"].startswith("variable "), (path, result)
            assert result["msgs"] == ["standard_name"], (path, result)
    assert any(r["name"] == "date_created_is_iso" for r in report["medium_priorities"])
    for result in report["medium_priorities"]:
        if result["name"] in ("date_created_is_iso", "no_blanks_in_id"):
            assert result["value"][0] == result["value"][1], (path, result)
    missing = {m for r in report["medium_priorities"] for m in r["msgs"]}
    assert missing == NOT_WRITTEN, (path, missing ^ NOT_WRITTEN)
    return report["scored_points"], report["possible_points"]


@pytest.fixture(scope="module")
def case_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("archive") / "case.nc"
    return write_dataset(flexmech.simulate(n_masses=3, samples_per_cycle=36), path)


def test_a_case_dataset_has_what_acdd_asks(case_file):
    # Before the ACDD attributes: 30 of 100 points (title alone of the highly recommended
    # globals; no coverage_content_type). Now 45 of 89: every point but the standard_name
    # of each of the 19 variables (3 points each; possible points count 1 of 3 for a
    # missing one) and the recommended attributes that do not apply (NOT_WRITTEN). (17
    # variables, 42 of 84, before the slider's offset, slider_offset; 18, 43 of 86, before
    # the crank's driving torque, crank_torque.)
    assert check_acdd(case_file) == (45, 89)
    attrs = read_dataset(case_file).attrs
    assert attrs["Conventions"] == "CF-1.11, ACDD-1.3"
    assert attrs["date_created"] == provenance.source_date()
    assert attrs["product_version"] == attrs["flexmech_version"] == flexmech.__version__


def test_the_license_is_the_projects():
    project = tomllib.loads((REPO / "pyproject.toml").read_text())["project"]
    assert provenance.LICENSE.split(" ")[0] == project["license"] == "MIT"
    assert f"/licenses/{project['license']}.html" in provenance.LICENSE


def test_date_created_is_the_source_commits_date_in_utc(monkeypatch):
    head = subprocess.run(
        ["git", "-C", str(REPO), "show", "-s", "--format=%cI", "HEAD"],
        capture_output=True,
        text=True,
    )
    # The suite runs from a checkout (make test, CI on a clone; the rest of this test reads
    # the history too): without one this would check nothing, so it fails instead.
    assert head.returncode == 0, f"tests/ must run from a git checkout: {head.stderr.strip()}"
    committed = datetime.fromisoformat(head.stdout.strip()).astimezone(UTC)
    assert provenance.source_date() == committed.strftime("%Y-%m-%dT%H:%M:%SZ")
    # Outside a checkout (an installed wheel): the date recorded with the version, which
    # is the date of the commit that first set this version string.
    monkeypatch.setattr(provenance, "_git", lambda *args: None)
    provenance.source_date.cache_clear()
    try:
        assert provenance.source_date() == flexmech._version.__version_date__
    finally:
        provenance.source_date.cache_clear()
    first = subprocess.run(
        [
            "git",
            "-C",
            str(REPO),
            "log",
            "--reverse",
            "--format=%ct",
            f"-S__version__ = {flexmech.__version__!r}".replace("'", '"'),
        ],
        capture_output=True,
        text=True,
    ).stdout.split()
    assert first, "commit the version before its date: __version_date__ is that commit's"
    set_at = datetime.fromtimestamp(int(first[0]), UTC).strftime("%Y-%m-%dT%H:%M:%SZ")
    assert flexmech._version.__version_date__ == set_at


def test_the_id_is_the_same_for_the_same_data_and_differs_for_other_data(tmp_path):
    a = write_dataset(flexmech.simulate(n_masses=3, cycles=0.25), tmp_path / "a.nc")
    b = write_dataset(flexmech.simulate(n_masses=3, cycles=0.25), tmp_path / "b.nc")
    c = write_dataset(flexmech.simulate(n_masses=3, cycles=0.25, omega2=40.0), tmp_path / "c.nc")
    assert a.read_bytes() == b.read_bytes()  # the id keeps a rerun byte-identical
    ids = [read_dataset(p).attrs["id"] for p in (a, b, c)]
    assert re.fullmatch(r"flexmech-[0-9a-f]{32}", ids[0])
    assert ids[0] == ids[1] != ids[2]
    # Rewritten from the file, the dataset gets an id of its own bytes, not the old one.
    again = write_dataset(read_dataset(a), tmp_path / "again.nc")
    assert list(read_dataset(again).attrs).count("id") == 1


def test_the_manifest_is_sha256sum_s_and_sha256sum_checks_it(tmp_path):
    results = tmp_path / "results"
    (results / "figures").mkdir(parents=True)
    files = {"figures/b.png": b"\x89PNG not really", "config.yaml": b"a: 1\n", "x.nc": b""}
    for name, data in files.items():
        (results / name).write_bytes(data)
    path = write_manifest(results / "MANIFEST.sha256", [results / n for n in files])
    # sorted by path; the SHA-256 of b"" is e3b0c442...b855 (FIPS 180-4 test vector).
    assert path.read_text().splitlines() == [
        f"{hashlib.sha256(files[n]).hexdigest()}  {n}" for n in sorted(files)
    ]
    assert "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855  x.nc" in (
        path.read_text()
    )
    ok = subprocess.run(["sha256sum", "-c", "MANIFEST.sha256"], cwd=results, capture_output=True)
    assert ok.returncode == 0, ok.stdout + ok.stderr
    (results / "config.yaml").write_bytes(b"a: 2\n")  # and it sees a change
    bad = subprocess.run(["sha256sum", "-c", "MANIFEST.sha256"], cwd=results, capture_output=True)
    assert bad.returncode == 1 and b"config.yaml: FAILED" in bad.stdout


def test_the_manifest_refuses_what_it_cannot_list(tmp_path):
    (tmp_path / "in").mkdir()
    (tmp_path / "out.nc").write_bytes(b"x")
    with pytest.raises(DatasetError, match="not inside it"):
        manifest([tmp_path / "out.nc"], tmp_path / "in")
    with pytest.raises(DatasetError, match="no such file|No such file"):
        manifest([tmp_path / "in" / "gone.nc"], tmp_path / "in")
    (tmp_path / "in" / "a\nb").write_bytes(b"x")
    with pytest.raises(DatasetError, match="newline"):
        manifest([tmp_path / "in" / "a\nb"], tmp_path / "in")


def test_info_prints_the_provenance_and_the_config(case_file, tmp_path, capsys):
    import numba
    import numpy
    import xarray

    capsys.readouterr()
    assert main(["info", str(case_file)]) == 0
    out = capsys.readouterr().out.splitlines()
    assert f"  made by flexmech {flexmech.__version__} ({provenance.git_commit()})" in out
    assert f"  date_created: {provenance.source_date()} (of the source, not the run)" in out
    assert (
        f"  with numpy {numpy.__version__}, numba {numba.__version__}, "
        f"xarray {xarray.__version__}" in out
    )
    assert out[-1] == (
        "  config: none recorded; settings: integrator = rk4, model = nonlinear, "
        "cycles = 2.0, samples_per_cycle = 36"
    )
    # A dataset that records its config (flexmech_config, canonical JSON) shows it as YAML.
    config = {"grid": {"omega2": [40.0, 50.0]}, "figure_n_masses": 5}
    ds = read_dataset(case_file)
    ds.attrs["flexmech_config"] = json.dumps(config, sort_keys=True)
    write_dataset(ds, tmp_path / "with_config.nc")
    assert main(["info", str(tmp_path / "with_config.nc")]) == 0
    out = capsys.readouterr().out
    block = out[out.index("  config (flexmech_config):\n") :].split("\n", 1)[1]
    assert all(line.startswith("    ") for line in block.splitlines())
    assert yaml.safe_load(block) == config
