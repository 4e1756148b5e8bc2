"""Where the model's assumptions stop holding: warnings, recorded with the data.

The input may be computable yet physically doubtful. Each check returns a one-line
message, or nothing; the messages are stored in the dataset's ``warnings`` attribute
and issued as ``FlexmechWarning``.
"""

from __future__ import annotations

import warnings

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


def step_warnings(mech: Mechanism, dt: float) -> list[str]:
    """Doubts about the time step: one that does not resolve the first mode.

    Parameters
    ----------
    mech : Mechanism
        The case.
    dt : float
        The integration step [s].

    Returns
    -------
    list of str
        One message if omega1 dt > 1 (generalized-alpha then damps the first mode
        numerically), else empty.
    """
    if mech.omega1 * dt > 1.0:
        return [
            f"time step does not resolve the first mode (omega1 dt = {mech.omega1 * dt:.3g} > 1): "
            "generalized-alpha damps its vibration numerically"
        ]
    return []
