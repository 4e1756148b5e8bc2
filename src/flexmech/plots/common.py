"""What every figure shares: axis symbols and the atomic, reproducible save.

Figures are written as PNG and PDF with no timestamps or version strings in their
metadata, through ``flexmech.io.storage.atomic_write``, so reruns are byte-identical.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from ..errors import DatasetError
from ..io.storage import atomic_write

#: Axis symbol (matplotlib mathtext) and unit of each case coordinate, for legends.
LABELS = {
    "omega2": (r"$\omega_2$", "rad/s"),
    "mass_ratio": (r"$M_4/M_3$", ""),
    "length_ratio": (r"$L_2/L_3$", ""),
    "offset_ratio": (r"$e/L_3$", ""),
    "ground_ratio": (r"$L_1/L_3$", ""),
    "rocker_ratio": (r"$L_4/L_3$", ""),
}


def draw_elastic_link(ax, start, end, name: str, color: str = "tab:red") -> None:
    """Draw an elastic link from ``start`` to ``end`` [m]: its chord dashed, and the link
    bowed in its first bending mode (exaggerated, 6 % of its length), as Figure 3.1 does.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        The drawing.
    start, end : ndarray, shape (2,)
        Its pins [m].
    name : str
        Its name in the legend ("coupler 3").
    color : str
        The bowed link's colour.
    """
    start, end = np.asarray(start, float), np.asarray(end, float)
    chord = end - start
    length = float(np.hypot(*chord))
    e_x = chord / length
    e_y = np.array([-e_x[1], e_x[0]])
    s = np.linspace(0, 1, 50)
    bow = 0.06 * length * np.sin(np.pi * s)
    pts = start[None, :] + (s * length)[:, None] * e_x + bow[:, None] * e_y
    ax.plot(*zip(start, end), color="0.7", lw=1, ls="--", label=f"{name}, undeformed")
    ax.plot(
        pts[:, 0],
        pts[:, 1],
        color="tab:red",
        lw=2.5,
        label=f"{name}, elastic (deflection exaggerated)",
    )


#: The figure formats, each with the metadata that would change from run to run removed.
FORMATS = {
    "png": {"Software": None},
    "pdf": {"Creator": None, "Producer": None, "CreationDate": None},
}


def save(fig, paths) -> None:
    """Write ``fig`` to each path (.png, .pdf) atomically, with reproducible metadata.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        Closed once written, or when writing failed.
    paths : iterable of str or Path
        The files; the suffix picks the format.

    Raises
    ------
    DatasetError
        If a path has another suffix, may not be written
        (``flexmech.io.storage.check_output``) or writing failed; figures already written
        stay.
    """
    try:
        for path in map(Path, paths):
            fmt = path.suffix.lstrip(".").lower()
            if fmt not in FORMATS:
                raise DatasetError(
                    f"cannot write {path}: a figure is written as {' or '.join(FORMATS)} "
                    "(the suffix picks the format)"
                )
            meta = FORMATS[fmt]
            atomic_write(path, lambda tmp: fig.savefig(tmp, format=fmt, dpi=150, metadata=meta))
    finally:
        plt.close(fig)
