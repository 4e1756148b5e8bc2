"""Keep numba's on-disk cache of the kernels consistent with their sources.

numba's ``cache=True`` checks only the source file of the function it loads, not the
files of the functions it calls: after an edit of ``lumped.py`` the cached ``rk4`` of
``integrators.py`` would still run the old equation of motion. So the package stamps
its cache folders with a digest of every kernel source and clears them when it changes.
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

HERE = Path(__file__).resolve().parent
KERNEL_SOURCES = ("kinematics.py", "lumped.py", "integrators.py")
STAMP = "flexmech-kernels.sha256"


def digest() -> str:
    h = hashlib.sha256()
    for name in KERNEL_SOURCES:
        h.update((HERE / name).read_bytes())
    return h.hexdigest()


def cache_folders() -> list[Path]:
    folders = [HERE / "__pycache__"]
    custom = os.environ.get("NUMBA_CACHE_DIR")
    if custom and Path(custom).is_dir():
        folders += [p for p in Path(custom).glob("*") if p.is_dir() and p.name.startswith("flexmech")]
    return folders


def ensure_consistent() -> None:
    """Delete stale kernel caches (any whose stamp differs from the sources' digest)."""
    current = digest()
    for folder in cache_folders():
        stamp = folder / STAMP
        try:
            if stamp.is_file() and stamp.read_text() == current:
                continue
            if folder.is_dir():
                for stem in KERNEL_SOURCES:
                    for f in folder.glob(f"{Path(stem).stem}.*.nb[ic]"):
                        f.unlink(missing_ok=True)
            folder.mkdir(parents=True, exist_ok=True)
            tmp = folder / f".{STAMP}.{os.getpid()}"
            tmp.write_text(current)
            tmp.replace(stamp)
        except OSError:  # a read-only install: numba then compiles in memory
            continue
