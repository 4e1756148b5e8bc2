"""Natural frequencies of the coupler at rest: the lumped model and the analytic beam."""

from __future__ import annotations

import numpy as np

from .lumped import stiffness_operator
from .parameters import Mechanism


def pinned_beam_frequencies(mech: Mechanism, count: int) -> np.ndarray:
    """omega_k = (k pi)^2 sqrt(EI / (rho A L3^4)), k = 1..count [rad/s].

    The Euler-Bernoulli beam pinned at both ends (e.g. Rao, Vibration of Continuous
    Systems, 2007, Table 11.1).
    """
    k = np.arange(1, count + 1, dtype=float)
    return (k * np.pi) ** 2 * np.sqrt(mech.EI / (mech.rho * mech.A * mech.L3**4))


def lumped_frequencies(mech: Mechanism) -> np.ndarray:
    """All n natural frequencies of the lumped model at rest, ascending [rad/s]."""
    n = mech.n_masses
    m = mech.M3 / n
    S = stiffness_operator(n, mech.L3 / (2 * n))
    return np.sqrt(np.linalg.eigvalsh(mech.EI / m * S))


def highest_frequency(mech: Mechanism) -> float:
    """The lumped model's highest natural frequency at rest [rad/s]; it grows like n^2."""
    return float(lumped_frequencies(mech)[-1])
