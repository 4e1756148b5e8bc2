"""What made a dataset: package versions and the source revision."""

from __future__ import annotations

import functools
import subprocess
from pathlib import Path

import numba
import numpy
import xarray

from . import __version__


@functools.cache
def git_commit() -> str:
    """The flexmech source tree's commit, '+dirty' when it has changes; 'unknown' outside git."""
    here = Path(__file__).resolve().parent
    try:
        rev = subprocess.run(
            ["git", "-C", str(here), "rev-parse", "HEAD"], capture_output=True, text=True, timeout=10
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
    return {
        "flexmech_version": __version__,
        "flexmech_git_commit": git_commit(),
        "numpy_version": numpy.__version__,
        "numba_version": numba.__version__,
        "xarray_version": xarray.__version__,
    }
