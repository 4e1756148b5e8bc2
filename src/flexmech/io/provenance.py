"""What made a dataset: package versions and the source revision."""

from __future__ import annotations

import functools
import subprocess
from pathlib import Path

import numba
import numpy
import xarray

from .._version import __version__


@functools.cache
def git_commit() -> str:
    """The flexmech source tree's commit, '+dirty' when it has changes; 'unknown' outside git.

    Asked once per process (cached): later edits of the tree are not seen by it.

    Returns
    -------
    str
        The 40-hex-digit commit, with ``+dirty`` if tracked files differ from it.
    """
    here = Path(__file__).resolve().parent
    try:
        rev = subprocess.run(
            ["git", "-C", str(here), "rev-parse", "HEAD"],
            capture_output=True,
            text=True,
            timeout=10,
        )
        if rev.returncode != 0:
            return "unknown"
        dirty = subprocess.run(
            ["git", "-C", str(here), "status", "--porcelain", "--untracked-files=no"],
            capture_output=True,
            text=True,
            timeout=10,
        )
        return rev.stdout.strip() + ("+dirty" if dirty.stdout.strip() else "")
    except (OSError, subprocess.SubprocessError):
        return "unknown"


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
        "numpy_version": numpy.__version__,
        "numba_version": numba.__version__,
        "xarray_version": xarray.__version__,
    }


#: The ``references`` global attribute: the thesis and the lumped-mass method.
REFERENCES = (
    "Çömen, D. (2011), Dynamic Analysis of Planar Flexible Mechanisms, MSc thesis, Izmir "
    "Institute of Technology; Sadler, J.P. and Sandor, G.N. (1973), A lumped parameter approach "
    "to vibration and stress analysis of elastic linkages, ASME J. Eng. Ind. 95(2):549-557"
)


def global_attributes(title: str) -> dict:
    """CF-1.11 global attributes with provenance (no timestamps: reruns are identical).

    Parameters
    ----------
    title : str
        What the dataset holds, in one line.

    Returns
    -------
    dict
        ``Conventions``, ``title``, ``institution``, ``source``, ``references``,
        ``history`` and the ``provenance_attributes`` (``docs/conventions.md``,
        Section 5).
    """
    return {
        "Conventions": "CF-1.11",
        "title": title,
        "institution": "flexmech project",
        "source": "flexmech lumped-mass model of Çömen (2011), eqs. 2.65-2.85 as corrected in "
        "docs/model.md",
        "references": REFERENCES,
        "history": "created by flexmech",
        **provenance_attributes(),
    }
