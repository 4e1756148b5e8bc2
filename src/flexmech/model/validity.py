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
    ratio = peak_deflection / mech.L3
    if ratio > MAX_DEFLECTION_RATIO:
        return [
            f"peak deflection breaks the small-deflection assumption: max|v|/L3 = {ratio:.3g} > "
            f"{MAX_DEFLECTION_RATIO}"
        ]
    return []


def issue(messages: list[str]) -> None:
    for message in messages:
        warnings.warn(message, FlexmechWarning, stacklevel=3)


def step_warnings(mech: Mechanism, dt: float) -> list[str]:
    if mech.omega1 * dt > 1.0:
        return [
            f"time step does not resolve the first mode (omega1 dt = {mech.omega1 * dt:.3g} > 1): "
            "generalized-alpha damps its vibration numerically"
        ]
    return []
