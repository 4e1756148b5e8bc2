"""Ranges of values for sweeps and charts: a list, a linspace or a logspace.

Every value follows the number rule of ``flexmech.model.checks`` (finite; text in plain
decimal or scientific notation), an axis has at least one value and no value twice.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from ..errors import ParameterError
from ..model import linkage_class
from ..model.checks import non_negative_int, positive, positive_int, real
from ..model.mechanism import FIELD_DESCRIPTIONS, Mechanism

#: Most values of one axis (a linspace or logspace count, or a list).
MAX_VALUES = 1_000_000

_KINDS = ("linspace", "logspace")
_FORMS = "a list of values, {linspace: [start, stop, count]} or {logspace: [start, stop, count]}"


def _what(name: str) -> str:
    return FIELD_DESCRIPTIONS.get(name, f"a value of {name}")


def _count(name: str, kind: str, value) -> int:
    count = positive_int(f"{name}.{kind} count", value, "number of values")
    if count > MAX_VALUES:
        raise ParameterError(
            f"{name}.{kind} count = {count} is not allowed: number of values must be a "
            f"whole number from 1 to {MAX_VALUES}"
        )
    return count


def _range(name: str, spec: Mapping) -> np.ndarray:
    if len(spec) != 1 or next(iter(spec)) not in _KINDS:
        keys = ", ".join(repr(k) for k in spec) or "no key"
        raise ParameterError(
            f"axis {name}: a mapping with {keys} is not allowed: give one key, linspace or "
            f"logspace ({_FORMS})"
        )
    ((kind, args),) = spec.items()
    if isinstance(args, (str, bytes, Mapping)) or not hasattr(args, "__len__") or len(args) != 3:
        raise ParameterError(
            f"axis {name}: {kind} {args!r} is not allowed: give [start, stop, count]"
        )
    start, stop, count = args
    count = _count(name, kind, count)
    if kind == "linspace":
        return np.linspace(
            real(f"{name}.linspace start", start, _what(name)),
            real(f"{name}.linspace stop", stop, _what(name)),
            count,
        )
    return np.geomspace(
        positive(f"{name}.logspace start", start, "start"),
        positive(f"{name}.logspace stop", stop, "stop"),
        count,
    )


def _listed(name: str, spec) -> np.ndarray:
    if isinstance(spec, (str, bytes)) or not hasattr(spec, "__iter__"):
        spec = [spec]  # one value
    elif isinstance(spec, np.ndarray) and spec.ndim > 1:
        raise ParameterError(
            f"axis {name}: an array of shape {spec.shape} is not allowed: give {_FORMS}"
        )
    values = list(spec)
    if not values:
        raise ParameterError(f"axis {name}: an empty list is not allowed: give at least one value")
    if len(values) > MAX_VALUES:
        raise ParameterError(
            f"axis {name}: {len(values)} values are not allowed: give at most {MAX_VALUES}"
        )
    return np.array([real(name, v, _what(name)) for v in values], dtype=float)


def axis(name: str, spec) -> np.ndarray:
    """Values of one sweep axis: a list, {linspace: [a, b, count]} or {logspace: [a, b, count]}.

    Values are rounded to 12 significant digits, so that they print as the decimals they
    are meant to be (file names, Paramspace-like labels, selections).

    Parameters
    ----------
    name : str
        The axis (a mechanism field, ``speed_ratio``, ``axial_load``, ...), for messages;
        ``"n_masses"`` makes the values whole numbers >= 0.
    spec : list of float, float, or dict
        The values, one value, or ``{"linspace": [a, b, count]}`` /
        ``{"logspace": [a, b, count]}`` (a geometric range, a, b > 0), in the axis's unit;
        each value a finite number (text: plain decimal or scientific notation), at most
        ``MAX_VALUES`` of them.

    Returns
    -------
    ndarray, shape (count,)
        The values (float; int for ``n_masses``), in the axis's unit, each once.

    Raises
    ------
    ParameterError
        For an unknown range kind, a range that is not [start, stop, count], a count that
        is not a whole number from 1 to ``MAX_VALUES``, a logspace bound <= 0, an empty
        list, a value that is not a finite number, a value given twice (after the
        rounding), or an ``n_masses`` value that is not a whole number >= 0.
    """
    if isinstance(spec, Mapping):
        values = _range(name, spec)
    elif isinstance(spec, bool) or spec is None:
        raise ParameterError(f"axis {name}: {spec!r} is not allowed: give {_FORMS}")
    else:
        values = _listed(name, spec)
    values = np.array([float(f"{v:.12g}") for v in values])
    if name == "n_masses":
        # 0 is a four-bar's rigid coupler beside an elastic rocker; where the linkage has no
        # other elastic link, its mechanism refuses it (each value is checked there).
        values = np.array([non_negative_int("n_masses", v, _what("n_masses")) for v in values])
    unique, counts = np.unique(values, return_counts=True)
    if np.any(counts > 1):
        twice = unique[counts > 1][0]
        raise ParameterError(
            f"axis {name}: the value {twice:g} is given {int(counts.max())} times: give each "
            "value once"
        )
    return values


def check_selection(axes: dict, selection: dict, where: str) -> None:
    """Check a selection of cases (a sweep's ``histories``) against the axes it selects on.

    Parameters
    ----------
    axes : dict
        Axis name -> its values (``axis``).
    selection : dict
        Axis name -> the values to keep (a list of numbers); empty: nothing is selected.
    where : str
        What holds the selection, for the message (e.g. ``"sweep 'design' histories"``).

    Raises
    ------
    ParameterError
        If ``selection`` is not a mapping, names a parameter that is not an axis, gives a
        value that is not a number or not a value of its axis, or gives a value twice.
    """
    if not isinstance(selection, Mapping):
        raise ParameterError(
            f"{where}: {selection!r} is not allowed: give a mapping of axis names to lists of "
            "values"
        )
    for key, wanted in selection.items():
        if key not in axes:
            raise ParameterError(
                f"{where}.{key} is not allowed: {key!r} is not an axis of the sweep (its axes: "
                f"{', '.join(axes)})"
            )
        values = np.asarray(axes[key], dtype=float)
        for value in _listed(f"{where}.{key}", wanted):
            if not np.any(values == value):
                raise ParameterError(
                    f"{where}.{key}: {value:g} is not allowed: it is not a value of the axis "
                    f"{key} ({values.size} values from {values.min():g} to {values.max():g}), "
                    "so it selects no case"
                )
        picked = np.asarray(_listed(f"{where}.{key}", wanted))
        if np.unique(picked).size < picked.size:
            raise ParameterError(
                f"{where}.{key}: a value is given twice: give each value once ({list(wanted)})"
            )


#: The keys of a stability chart that fix the four-bar's geometry (``FourBar`` fields).
CHART_FOUR_BAR_KEYS = (
    "ground_ratio",
    "rocker_ratio",
    "branch",
    "rocker_inertia_ratio",
    "rocker_n_masses",
)


def chart_base(spec: dict, mechanism: dict) -> Mechanism:
    """The mechanism a stability chart's points vary: its linkage's class, the fixed fields.

    Parameters
    ----------
    spec : dict
        The chart's config section (``linkage``, ``n_masses``; for the four-bar its
        ``CHART_FOUR_BAR_KEYS`` that are given).
    mechanism : dict
        The fixed mechanism fields (SI units).

    Returns
    -------
    Mechanism
        A ``Mechanism`` or a ``FourBar``.

    Raises
    ------
    ParameterError
        If a four-bar key is given for the slider-crank, or the axial-load parameter (the
        slider's inertia force over the Euler load) for the four-bar.
    """
    linkage = spec.get("linkage", "slider-crank")
    fixed = {k: spec[k] for k in CHART_FOUR_BAR_KEYS if k in spec}
    if fixed and linkage != "four-bar":
        raise ParameterError(
            f"{next(iter(fixed))} is not allowed for the {linkage}: it fixes the four-bar's "
            "geometry (give linkage: four-bar)"
        )
    if linkage == "four-bar" and "axial_load" in spec:
        raise ParameterError(
            "axial_load is not allowed for the four-bar: it is the slider's inertia force over "
            "the Euler load; give mass_ratio (the rocker's)"
        )
    base = linkage_class(linkage)(**mechanism, **fixed, n_masses=spec["n_masses"])
    if getattr(base, "rocker_elastic", False) and "rocker_inertia_ratio" in spec:
        raise ParameterError(
            "rocker_inertia_ratio is not allowed with an elastic rocker "
            f"(rocker_n_masses = {base.rocker_n_masses}): its inertia is its section's"
        )
    return base


def chart_points(spec: dict, mechanism: dict) -> tuple[tuple, list]:
    """The axes of a stability chart of the config and the Mechanism of each of its points.

    The speed ratio sets omega2 = ratio omega1; an axial load q sets the mass ratio that
    gives M4 L2 omega2^2 / P_Euler = q at that speed (``flexmech.studies.stability``).

    Parameters
    ----------
    spec : dict
        The chart's config section, defaults filled in (``config.validate_config``):
        speed_ratio, length_ratio, n_masses, and mass_ratio or axial_load (axes); the
        linkage and the four-bar's fixed geometry (``chart_base``).
    mechanism : dict
        The fixed mechanism fields (SI units).

    Returns
    -------
    axes : tuple
        (speed_ratio, length_ratio, second name, second values): the ratios [1], the
        length ratios [1], ``"mass_ratio"`` or ``"axial_load"`` and its values [1].
    points : list of (tuple of int, Mechanism)
        The index (i, j, k) of each point on the axes and its Mechanism.

    Raises
    ------
    ParameterError
        If an axis is malformed, or a point is not a valid mechanism (the message names
        the field and the value, e.g. a length ratio >= 1).
    """
    base = chart_base(spec, mechanism)
    ratio = axis("speed_ratio", spec["speed_ratio"])
    lams = axis("length_ratio", spec["length_ratio"])
    if "axial_load" in spec:
        second_name, second = "axial_load", axis("axial_load", spec["axial_load"])
    else:
        # No schema default for mass_ratio (it excludes axial_load): the base value if absent.
        second_name, second = (
            "mass_ratio",
            axis("mass_ratio", spec.get("mass_ratio", [base.mass_ratio])),
        )
        if getattr(base, "rocker_elastic", False):
            if "mass_ratio" in spec:
                raise ParameterError(
                    f"mass_ratio = {spec['mass_ratio']} is not allowed with an elastic rocker: "
                    "its mass is its section's (rho4 b4 h4 L4); leave mass_ratio out"
                )
            second = np.array([base.M4 / base.M3])  # the chart's one column: the rocker's
    points = []
    for i, r in enumerate(ratio):
        for j, lam in enumerate(lams):
            for k, q in enumerate(second):
                mech = base.replace(omega2=float(r) * base.link_omega1, length_ratio=float(lam))
                if second_name == "axial_load":
                    # M4 = q P_euler / (L2 omega2^2)
                    m4 = q * math.pi**2 * mech.EI / mech.L3**2 / (mech.L2 * mech.omega2**2)
                    mech = mech.replace(mass_ratio=m4 / mech.M3)
                else:
                    mech = mech.replace(mass_ratio=float(q))
                points.append(((i, j, k), mech))
    return (ratio, lams, second_name, second), points
