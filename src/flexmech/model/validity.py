"""Where the model's assumptions stop holding: warnings, recorded with the data.

The input may be computable yet physically doubtful. Each check returns a one-line
message, or nothing; the messages are stored in the dataset's ``warnings`` attribute
and issued as ``FlexmechWarning``.
"""

from __future__ import annotations

import warnings

import numpy as np

from ..errors import FlexmechWarning
from .mechanism import Mechanism

#: Euler-Bernoulli theory neglects shear and rotary inertia: fine for slender beams.
MAX_SLENDERNESS = 0.1
#: The model linearises the beam's curvature: deflections small against the length.
MAX_DEFLECTION_RATIO = 0.02
#: Crank speeds within this fraction of omega1 approach the first resonance.
NEAR_OMEGA1 = 0.5


def input_warnings(mech: Mechanism) -> list[str]:
    """Doubts about the input alone: a thick coupler, a crank speed near resonance.

    Parameters
    ----------
    mech : Mechanism
        The case.

    Returns
    -------
    list of str
        One-line messages: h/L3 > ``MAX_SLENDERNESS``, omega2 > ``NEAR_OMEGA1`` omega1;
        empty if neither.
    """
    out = []
    if mech.h / mech.L3 > MAX_SLENDERNESS:
        out.append(
            f"coupler too thick for Euler-Bernoulli theory: h/L3 = {mech.h / mech.L3:.3g} > "
            f"{MAX_SLENDERNESS}"
        )
    if mech.omega2 > NEAR_OMEGA1 * mech.omega1:
        out.append(
            f"crank speed near or above the first natural frequency: omega2/omega1 = "
            f"{mech.omega2 / mech.omega1:.3g} > {NEAR_OMEGA1}"
        )
    return out


def response_warnings(mech: Mechanism, peak_deflection: float) -> list[str]:
    """Doubts about a computed response: a deflection too large for the linear beam.

    Parameters
    ----------
    mech : Mechanism
        The case.
    peak_deflection : float
        Largest |v_i| of the run, over stations and samples [m].

    Returns
    -------
    list of str
        One message if max|v|/L3 > ``MAX_DEFLECTION_RATIO``, else empty.
    """
    ratio = peak_deflection / mech.L3
    if ratio > MAX_DEFLECTION_RATIO:
        return [
            f"peak deflection breaks the small-deflection assumption: max|v|/L3 = {ratio:.3g} > "
            f"{MAX_DEFLECTION_RATIO}"
        ]
    return []


def issue(messages: list[str]) -> None:
    """Issue each message as a ``FlexmechWarning``, attributed to the caller's caller.

    Parameters
    ----------
    messages : list of str
        The messages of the ``*_warnings`` checks.
    """
    for message in messages:
        warnings.warn(message, FlexmechWarning, stacklevel=3)


def step_warnings(mech: Mechanism, dt: float, integrator: str = "generalized-alpha") -> list[str]:
    """Doubts about the time step: one that does not resolve the first mode.

    Parameters
    ----------
    mech : Mechanism
        The case.
    dt : float
        The integration step [s].
    integrator : str
        The integrator that took it (``"generalized-alpha"`` or ``"rk4"``): what a coarse
        step does to the first mode depends on it.

    Returns
    -------
    list of str
        One message if omega1 dt > 1 (generalized-alpha then damps the first mode
        numerically; RK4, near its stability limit, damps and detunes it), else empty.
    """
    if mech.omega1 * dt > 1.0:
        effect = (
            "RK4 damps and detunes its vibration"
            if integrator == "rk4"
            else "generalized-alpha damps its vibration numerically"
        )
        return [
            f"time step does not resolve the first mode (omega1 dt = {mech.omega1 * dt:.3g} > 1): "
            + effect
        ]
    return []


#: The rules of the checks above, as a sweep counts them: (name, what breaks, the ratio).
RULES = {
    "slenderness": (
        "coupler too thick for Euler-Bernoulli theory",
        f"h/L3 > {MAX_SLENDERNESS}",
    ),
    "speed": (
        "crank speed near or above the first natural frequency",
        f"omega2/omega1 > {NEAR_OMEGA1}",
    ),
    "deflection": (
        "peak midpoint deflection breaks the small-deflection assumption",
        f"max|v_mid|/L3 > {MAX_DEFLECTION_RATIO}",
    ),
}


def counted_warnings(slenderness, speed_ratio, deflection_ratio, unit: str = "cases") -> list[str]:
    """The checks over many cases at once (numpy, no loop per case): one message a rule
    that some case breaks, with how many and the worst value.

    Parameters
    ----------
    slenderness : array_like
        h/L3 of each case [1].
    speed_ratio : array_like
        omega2/omega1 of each case [1].
    deflection_ratio : array_like
        Peak |midpoint deflection| over L3 of each case [1] (NaN for a failed case, which
        breaks no rule).
    unit : str
        What a case is called in the message (``"cases"``, ``"points"``).

    Returns
    -------
    list of str
        E.g. ``"12 of 2583 cases: peak midpoint deflection breaks the small-deflection
        assumption (max|v_mid|/L3 > 0.02; up to 0.42)"``, in the order of ``RULES``;
        empty if no case breaks any.
    """
    values = {
        "slenderness": (slenderness, MAX_SLENDERNESS),
        "speed": (speed_ratio, NEAR_OMEGA1),
        "deflection": (deflection_ratio, MAX_DEFLECTION_RATIO),
    }
    arrays = {k: np.asarray(v, float).ravel() for k, (v, _) in values.items()}
    total = max(a.size for a in arrays.values())
    out = []
    for name, (what, rule) in RULES.items():
        a = np.broadcast_to(arrays[name], (total,))
        broken = a > values[name][1]
        count = int(np.count_nonzero(broken))
        if count:
            out.append(
                f"{count} of {total} {unit}: {what} ({rule}; up to {float(a[broken].max()):.3g})"
            )
    return out
