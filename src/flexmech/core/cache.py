"""Keep numba's on-disk cache of the kernels consistent with their sources.

numba's ``cache=True`` checks only the source file of the function it loads, not the
files of the functions it calls: after an edit of ``slider_crank/coupler.py`` a cached
``rk4`` would still run the old equation of motion. So the kernels are cached in a
folder named by a digest of every source file of ``flexmech.core``: an edit moves them
to a fresh folder, and nothing stale is ever loaded (nor deleted under a process that
is loading it).
"""

from __future__ import annotations

import contextlib
import hashlib
import os
from pathlib import Path

import numba

HERE = Path(__file__).resolve().parent


def kernel_sources() -> list[Path]:
    """Every Python source of ``flexmech.core``, in a fixed order."""
    return sorted(HERE.rglob("*.py"))


def digest() -> str:
    """First 16 hex digits of the SHA-256 of the kernel sources (names and contents)."""
    h = hashlib.sha256()
    for path in kernel_sources():
        h.update(path.relative_to(HERE).as_posix().encode())
        h.update(path.read_bytes())
    return h.hexdigest()[:16]


@contextlib.contextmanager
def kernel_cache_dir():
    """While kernels are defined, point numba at <cache root>/flexmech-kernels-<digest>.

    The cache root is NUMBA_CACHE_DIR if set, else the package's ``__pycache__``.
    """
    root = os.environ.get("NUMBA_CACHE_DIR") or str(HERE.parent / "__pycache__")
    before = numba.config.CACHE_DIR
    numba.config.CACHE_DIR = os.path.join(root, f"flexmech-kernels-{digest()}")
    try:
        yield
    finally:
        numba.config.CACHE_DIR = before
