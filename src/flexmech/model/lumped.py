"""The lumped coupler at rest: its stations, operators and natural frequencies (numpy).

Beside them the analytic pinned-pinned beam they converge to. The same operators, in
numba and on blocks of cases, are ``flexmech.core.beam``.
"""

from __future__ import annotations

import numpy as np

from .mechanism import Mechanism


def pinned_beam_frequencies(mech: Mechanism, count: int) -> np.ndarray:
    """Natural frequencies of the Euler-Bernoulli beam pinned at both ends.

    omega_k = (k pi)^2 sqrt(EI / (rho A L3^4)), k = 1..count (e.g. Rao, Vibration of
    Continuous Systems, 2007, Table 11.1).

    Parameters
    ----------
    mech : Mechanism
        The coupler's length, section and material.
    count : int
        Number of modes.

    Returns
    -------
    ndarray, shape (count,)
        omega_1 .. omega_count [rad/s].
    """
    k = np.arange(1, count + 1, dtype=float)
    return (k * np.pi) ** 2 * np.sqrt(mech.EI / (mech.rho * mech.A * mech.L3**4))


def stations(n: int, L3: float) -> np.ndarray:
    """Positions of the lumped masses: x_i = (2i - 1) l, i = 1..n, l = L3/(2n) (2.66, 2.67).

    Parameters
    ----------
    n : int
        Number of masses.
    L3 : float
        Coupler length [m].

    Returns
    -------
    ndarray, shape (n,)
        x_1 .. x_n from the crank pin A [m].
    """
    return (2.0 * np.arange(1, n + 1) - 1.0) * (L3 / (2.0 * n))


def tridiagonal_T(n: int, l: float) -> np.ndarray:
    """Dense T = G^-1 of the lumped pinned beam [1/m] (``flexmech.core.beam``).

    Linear elements on the stations 0, x_1 .. x_n, L3 (spacings l, 2l, ..., 2l, l):
    3/(2l) at both ends of the diagonal, 2/(2l) inside, -1/(2l) off the diagonal; 4/(2l)
    for a single mass.

    Parameters
    ----------
    n : int
        Number of masses.
    l : float
        Half the mass spacing, L3/(2n) [m].

    Returns
    -------
    ndarray, shape (n, n)
        T [1/m], symmetric, tridiagonal.
    """
    inv2l = 0.5 / l
    if n == 1:
        return np.array([[4.0 * inv2l]])
    T = np.zeros((n, n))
    idx = np.arange(n)
    T[idx, idx] = 2.0 * inv2l
    T[0, 0] = T[n - 1, n - 1] = 3.0 * inv2l
    T[idx[1:], idx[:-1]] = T[idx[:-1], idx[1:]] = -1.0 * inv2l
    return T


def station_weights(n: int, l: float) -> np.ndarray:
    """W_i, half the sum of the spacings either side of each station [m] (2.82).

    Parameters
    ----------
    n : int
        Number of masses.
    l : float
        Half the mass spacing, L3/(2n) [m].

    Returns
    -------
    ndarray, shape (n,)
        W_i [m]: 1.5 l at the end masses, 2 l inside, l for a single mass.
    """
    if n == 1:
        return np.array([l])
    W = np.full(n, 2.0 * l)
    W[0] = W[-1] = 1.5 * l
    return W


def stiffness_operator(n: int, l: float) -> np.ndarray:
    """Dense T W^-1 T [1/m^3]: at rest, m ddv = -EI (T W^-1 T) v (symmetric, positive).

    Parameters
    ----------
    n : int
        Number of masses.
    l : float
        Half the mass spacing, L3/(2n) [m].

    Returns
    -------
    ndarray, shape (n, n)
        T W^-1 T [1/m^3], pentadiagonal; times EI/m it is S, whose eigenvalues are the
        squared lumped natural frequencies [1/s^2].
    """
    T = tridiagonal_T(n, l)
    return T @ (T / station_weights(n, l)[:, None])


def stiffness_per_mass(mech: Mechanism) -> np.ndarray:
    """S = (EI/m) T W^-1 T of the lumped coupler at rest [1/s^2]: ddv = -S v.

    Parameters
    ----------
    mech : Mechanism
        The coupler's length, section, material and ``n_masses``.

    Returns
    -------
    ndarray, shape (n, n)
        The stiffness per lumped mass [1/s^2].
    """
    n = mech.n_masses
    return mech.EI / (mech.M3 / n) * stiffness_operator(n, mech.L3 / (2 * n))


def lumped_frequencies(mech: Mechanism) -> np.ndarray:
    """All n natural frequencies of the lumped model at rest, ascending [rad/s].

    The square roots of the eigenvalues of S = (EI/m) T W^-1 T, m = M3/n.

    Parameters
    ----------
    mech : Mechanism
        The coupler's length, section, material and ``n_masses``.

    Returns
    -------
    ndarray, shape (n,)
        omega_1 .. omega_n of the lumped model [rad/s].
    """
    return np.sqrt(np.linalg.eigvalsh(stiffness_per_mass(mech)))


def highest_frequency(mech: Mechanism) -> float:
    """The lumped model's highest natural frequency at rest [rad/s]; it grows like n^2.

    It sets the RK4 step limit (``flexmech.solve.settings.rk4_step_limit``).

    Parameters
    ----------
    mech : Mechanism
        The coupler's length, section, material and ``n_masses``.

    Returns
    -------
    float
        omega_n of the lumped model [rad/s].
    """
    return float(lumped_frequencies(mech)[-1])
