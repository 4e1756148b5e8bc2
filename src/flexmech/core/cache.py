"""Keep numba's on-disk cache of the kernels consistent with their sources.

numba's ``cache=True`` checks only the source file of the function it loads, not the
files of the functions it calls: after an edit of ``slider_crank/coupler.py`` a cached
``rk4`` would still run the old equation of motion. So the kernels are cached in a
folder named by a digest of every source file of ``flexmech.core``: an edit moves them
to a fresh folder, and nothing stale is ever loaded (nor deleted under a process that
is loading it).

Where that folder cannot be used (NUMBA_CACHE_DIR not writable, a read-only source tree),
numba would silently fall back to other cache folders (``__pycache__`` next to each
source, ``~/.cache/numba``), which the digest does not reach and which may hold kernels
compiled from older sources. So then the kernels are compiled in this process, into an
empty folder of its own, removed at exit; a one-line note on stderr says so.
"""

from __future__ import annotations

import atexit
import contextlib
import hashlib
import os
import shutil
import sys
import tempfile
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


def _unusable(folder: str) -> str | None:
    """Why numba could not keep its cache in ``folder``, or None if it can."""
    try:
        os.makedirs(folder, exist_ok=True)
        with tempfile.TemporaryFile(dir=folder):
            pass
    except OSError as exc:
        return exc.strerror or exc.__class__.__name__
    return None


def cache_folder() -> str:
    """The folder the kernels are cached in: <cache root>/flexmech-kernels-<digest>.

    The cache root is NUMBA_CACHE_DIR if set, else the package's ``__pycache__``. If that
    folder cannot be written, a fresh empty folder of this process (compiling in process).
    """
    root = os.environ.get("NUMBA_CACHE_DIR") or str(HERE.parent / "__pycache__")
    folder = os.path.join(root, f"flexmech-kernels-{digest()}")
    why = _unusable(folder)
    if why is None:
        return folder
    fresh = tempfile.mkdtemp(prefix="flexmech-kernels-in-process-")
    atexit.register(shutil.rmtree, fresh, ignore_errors=True)
    print(
        f"flexmech: note: kernel cache folder {folder} is not usable ({why}); "
        "compiling the kernels in this process",
        file=sys.stderr,
    )
    return fresh


@contextlib.contextmanager
def kernel_cache_dir():
    """While kernels are defined, point numba's cache at ``cache_folder()``."""
    before = numba.config.CACHE_DIR
    numba.config.CACHE_DIR = cache_folder()
    try:
        yield
    finally:
        numba.config.CACHE_DIR = before
