"""What every figure shares: axis symbols and the atomic, reproducible save.

Figures are written as PNG and PDF with no timestamps or version strings in their
metadata, through ``flexmech.io.storage.atomic_write``, so reruns are byte-identical.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt

from ..io.storage import atomic_write

#: Axis symbol (matplotlib mathtext) and unit of each case coordinate, for legends.
LABELS = {
    "omega2": (r"$\omega_2$", "rad/s"),
    "mass_ratio": (r"$M_4/M_3$", ""),
    "length_ratio": (r"$L_2/L_3$", ""),
}


def save(fig, paths) -> None:
    """Write ``fig`` to each path (.png, .pdf) atomically, with reproducible metadata.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        Closed once written.
    paths : iterable of str or Path
        The files; the suffix picks the format.
    """
    for path in map(Path, paths):
        fmt = path.suffix.lstrip(".")
        meta = (
            {"Software": None}
            if fmt == "png"
            else {"Creator": None, "Producer": None, "CreationDate": None}
        )
        atomic_write(path, lambda tmp: fig.savefig(tmp, format=fmt, dpi=150, metadata=meta))
    plt.close(fig)
