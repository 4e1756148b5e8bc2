"""Banded Cholesky factorisation and solve for the pentadiagonal iteration matrices. O(n)."""

from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True)
def band_cholesky(A):
    """Cholesky factor of a symmetric positive definite pentadiagonal matrix, as bands.

    Parameters
    ----------
    A : ndarray, shape (n, n)
        Symmetric positive definite, zero beyond the second off-diagonals (in flexmech the
        dimensionless Newton matrix (1 + gamma' alpha) I + (beta' + gamma' beta) S of
        generalized-alpha); only its lower
        bands are read.

    Returns
    -------
    L : ndarray, shape (n, 3)
        Row i holds L[i, i], L[i, i-1], L[i, i-2] of A = L L^T (the entries that would
        fall before column 0 are zero), in the square root of the units of A.

    Notes
    -----
    Nothing is checked: a matrix that is not positive definite gives NaN in L (the
    square root of a negative pivot), which ``band_solve`` passes on.
    """
    n = A.shape[0]
    L = np.zeros((n, 3))
    for i in range(n):
        for k in (2, 1):  # L[i, i-k]
            j = i - k
            if j < 0:
                continue
            acc = A[i, j]
            if k == 1 and j - 1 >= 0:
                acc -= L[i, 2] * L[j, 1]  # L[i, i-2] L[i-1, i-2]
            L[i, k] = acc / L[j, 0]
        L[i, 0] = math.sqrt(A[i, i] - L[i, 1] ** 2 - L[i, 2] ** 2)
    return L


@njit(cache=True)
def band_solve(L, b, x):
    """Solve (L L^T) x = b for the bands L (n, 3) of ``band_cholesky``.

    Parameters
    ----------
    L : ndarray, shape (n, 3)
        Bands of the factor, as returned by ``band_cholesky``.
    b : ndarray, shape (n,)
        Right-hand side [any unit].
    x : ndarray, shape (n,)
        Output: the solution [units of b over those of L L^T]; may be ``b`` itself
        (solved in place).
    """
    n = b.shape[0]
    for i in range(n):  # L y = b
        acc = b[i]
        if i >= 1:
            acc -= L[i, 1] * x[i - 1]
        if i >= 2:
            acc -= L[i, 2] * x[i - 2]
        x[i] = acc / L[i, 0]
    for i in range(n - 1, -1, -1):  # L^T x = y
        acc = x[i]
        if i + 1 < n:
            acc -= L[i + 1, 1] * x[i + 1]
        if i + 2 < n:
            acc -= L[i + 2, 2] * x[i + 2]
        x[i] = acc / L[i, 0]
