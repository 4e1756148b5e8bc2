"""What made a dataset: package versions and the source revision."""

from __future__ import annotations

import functools
import subprocess
from datetime import UTC, datetime
from pathlib import Path

import numba
import numpy
import xarray

from .._version import __version__, __version_date__


def _git(*args: str) -> str | None:
    """The output of ``git args`` in the flexmech source tree; None outside a git checkout."""
    here = Path(__file__).resolve().parent
    try:
        proc = subprocess.run(
            ["git", "-C", str(here), *args], capture_output=True, text=True, timeout=10
        )
    except (OSError, subprocess.SubprocessError):
        return None
    return proc.stdout.strip() if proc.returncode == 0 else None


@functools.cache
def git_commit() -> str:
    """The flexmech source tree's commit, '+dirty' when it has changes; 'unknown' outside git.

    Asked once per process (cached): later edits of the tree are not seen by it.

    Returns
    -------
    str
        The 40-hex-digit commit, with ``+dirty`` if tracked files differ from it.
    """
    rev = _git("rev-parse", "HEAD")
    if not rev:
        return "unknown"
    dirty = _git("status", "--porcelain", "--untracked-files=no")
    return rev + ("+dirty" if dirty else "")


@functools.cache
def source_date() -> str:
    """When the source that makes a dataset was committed: its ``date_created``.

    The committer date of the checked-out commit, in UTC, ISO 8601 (``2026-12-12T19:55:09Z``),
    rather than the time of the run, so that a rerun writes the same bytes. Outside a git
    checkout (flexmech installed from a wheel) it is the date recorded with the version,
    ``flexmech._version.__version_date__``. Asked once per process (cached).

    Returns
    -------
    str
        The date and time, to the second, in UTC, with a ``Z``.
    """
    stamp = _git("show", "-s", "--format=%ct", "HEAD")
    if not stamp or not stamp.isdigit():
        return __version_date__
    return datetime.fromtimestamp(int(stamp), UTC).strftime("%Y-%m-%dT%H:%M:%SZ")


#: The libraries whose versions a dataset records, as ``<name>_version``.
LIBRARIES = {"numpy": numpy, "numba": numba, "xarray": xarray}


def provenance_attributes() -> dict:
    """The flexmech version and commit, and the numpy, numba and xarray versions.

    Returns
    -------
    dict
        ``flexmech_version``, ``flexmech_git_commit``, ``numpy_version``,
        ``numba_version``, ``xarray_version``, each a str.
    """
    return {
        "flexmech_version": __version__,
        "flexmech_git_commit": git_commit(),
        **{f"{name}_version": lib.__version__ for name, lib in LIBRARIES.items()},
    }


#: The ``references`` global attribute: the thesis and the lumped-mass method.
REFERENCES = (
    "Çömen, D. (2011), Dynamic Analysis of Planar Flexible Mechanisms, MSc thesis, Izmir "
    "Institute of Technology; Sadler, J.P. and Sandor, G.N. (1973), A lumped parameter approach "
    "to vibration and stress analysis of elastic linkages, ASME J. Eng. Ind. 95(2):549-557"
)


#: The ``keywords`` global attribute (ACDD: comma-separated).
KEYWORDS = (
    "slider-crank, four-bar linkage, planar linkage, elastic coupler, elastic rocker, flexible "
    "mechanism, kinetoelastodynamics, lumped mass model, Euler-Bernoulli beam, elastic "
    "deflection, bending stress, joint forces"
)

#: The ``license`` global attribute: flexmech's own (``pyproject.toml``, ``project.license``).
LICENSE = "MIT (SPDX identifier MIT, https://spdx.org/licenses/MIT.html)"

#: The ``Conventions`` global attribute: CF for the variables, ACDD for the discovery
#: attributes.
CONVENTIONS = "CF-1.11, ACDD-1.3"


def global_attributes(title: str, summary: str) -> dict:
    """CF-1.11 and ACDD-1.3 global attributes with provenance; no run time, so that a
    rerun is identical.

    ``date_created`` is the date of the source (``source_date``), not of the run. The
    ACDD ``id`` is added when the file is written (``flexmech.io.storage.write_dataset``),
    from its content. The geospatial and time-coverage attributes of ACDD do not apply
    (no place on Earth, no calendar time), nor does ``standard_name_vocabulary``: no
    quantity here has a CF standard name.

    Parameters
    ----------
    title : str
        What the dataset holds, in one line.
    summary : str
        What it holds, in a few sentences (ACDD ``summary``).

    Returns
    -------
    dict
        ``Conventions``, ``title``, ``summary``, ``keywords``, ``license``,
        ``institution``, ``creator_name``, ``creator_type``, ``project``, ``source``,
        ``processing_level``, ``references``, ``comment``, ``history``,
        ``date_created``, ``product_version`` and the ``provenance_attributes``
        (``docs/conventions.md``, Section 5), each a str.
    """
    return {
        "Conventions": CONVENTIONS,
        "title": title,
        "summary": summary,
        "keywords": KEYWORDS,
        "license": LICENSE,
        "institution": "flexmech project",
        "creator_name": "flexmech project",
        "creator_type": "group",
        "project": "flexmech",
        "source": "flexmech lumped-mass model of Çömen (2011), eqs. 2.65-2.85 as corrected in "
        "docs/model.md",
        "processing_level": "model output: numerical simulation, no measured data",
        "references": REFERENCES,
        "comment": "Names, units, frames and signs of every variable: docs/conventions.md of "
        "the flexmech source at flexmech_git_commit",
        "history": "created by flexmech",
        "date_created": source_date(),
        "product_version": __version__,
        **provenance_attributes(),
    }
