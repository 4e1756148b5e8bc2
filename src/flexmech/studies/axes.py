"""Ranges of values for sweeps and charts: a list, a linspace or a logspace."""

from __future__ import annotations

import numpy as np

from ..errors import ParameterError
from ..model.checks import positive, positive_int


def axis(name: str, spec) -> np.ndarray:
    """Values of one sweep axis: a list, {linspace: [a, b, count]} or {logspace: [a, b, count]}.

    Values are rounded to 12 significant digits, so that they print as the decimals they
    are meant to be (file names, Paramspace-like labels, selections).

    Parameters
    ----------
    name : str
        The axis (a mechanism field, ``speed_ratio``, ``axial_load``, ...), for messages;
        ``"n_masses"`` makes the values whole numbers >= 1.
    spec : list of float, float, or dict
        The values, one value, or ``{"linspace": [a, b, count]}`` /
        ``{"logspace": [a, b, count]}`` (a geometric range, a, b > 0), in the axis's unit.

    Returns
    -------
    ndarray, shape (count,)
        The values (float; int for ``n_masses``), in the axis's unit.

    Raises
    ------
    ParameterError
        For an unknown range kind, a count that is not a whole number >= 1, a logspace
        bound <= 0, or an ``n_masses`` value that is not a whole number >= 1.
    """
    if isinstance(spec, dict):
        ((kind, args),) = spec.items()
        start, stop, count = args
        count = positive_int(f"{name}.{kind} count", count, "number of values")
        if kind == "linspace":
            values = np.linspace(float(start), float(stop), count)
        elif kind == "logspace":
            values = np.geomspace(
                positive(f"{name}.logspace start", start, "start"),
                positive(f"{name}.logspace stop", stop, "stop"),
                count,
            )
        else:
            raise ParameterError(
                f"sweep axis {name}: {kind!r} is not allowed: use a list, linspace or logspace"
            )
    else:
        values = np.atleast_1d(np.asarray(spec, dtype=float))
    values = np.array([float(f"{v:.12g}") for v in values])
    if name == "n_masses":
        return np.array(
            [positive_int("n_masses", v, "number of lumped masses n [1]") for v in values]
        )
    return values
