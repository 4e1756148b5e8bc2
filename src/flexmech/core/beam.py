"""The lumped pinned-pinned beam: the tridiagonal operator T = G^-1 on its stations.

n masses at x_i = (2i - 1) l, l = L3/(2n) (Çömen 2011, 2.66, 2.67): spacing l from the
pin A to x_1, 2l between masses, l from x_n to the pin B. T is the stiffness of linear
elements on the stations 0, x_1 .. x_n, L3, the inverse of the pinned beam's Green's
matrix G_ij = x_<(L3 - x_>)/L3; the difference operator of 2.82 is K = -W^-1 T, W_i the
half-sum of the spacings either side of station i. Any pinned elastic link of any
linkage uses these (``docs/model.md``, "The O(n) evaluation").
"""

from __future__ import annotations

import math

from numba import njit


# The rows of T, one station on scalars: ``apply_T`` and the kernels that form T x inside
# loops of their own call these, so that T is written once.
@njit(cache=True, inline="always")
def t_single(x, inv2l):
    """(T x)_1 of a single mass: 4 x/(2l).

    Parameters
    ----------
    x : float
        The value at the mass [any unit u].
    inv2l : float
        1/(2l) [1/m].

    Returns
    -------
    float
        (T x)_1 [u/m].
    """
    return 4.0 * inv2l * x


@njit(cache=True, inline="always")
def t_end(x, x_next, inv2l):
    """(T x)_i at an end mass: (3 x_i - x_neighbour)/(2l).

    Parameters
    ----------
    x, x_next : float
        The values at the end mass and at its one neighbour [any unit u].
    inv2l : float
        1/(2l) [1/m].

    Returns
    -------
    float
        (T x)_i [u/m].
    """
    return inv2l * (3.0 * x - x_next)


@njit(cache=True, inline="always")
def t_inner(x_left, x, x_right, inv2l):
    """(T x)_i inside: (2 x_i - x_{i-1} - x_{i+1})/(2l).

    Parameters
    ----------
    x_left, x, x_right : float
        The values at stations i - 1, i, i + 1 [any unit u].
    inv2l : float
        1/(2l) [1/m].

    Returns
    -------
    float
        (T x)_i [u/m].
    """
    return inv2l * (2.0 * x - x_left - x_right)


@njit(cache=True, inline="always")
def t_station(x_left, x, x_right, i, n, inv2l):
    """(T x)_i of station i of n: the rows of ``apply_T`` by station, for loops that form
    T x on the way.

    Parameters
    ----------
    x_left, x, x_right : float
        The values at stations i - 1, i, i + 1 [any unit u]; a neighbour beyond a pin is
        ignored (pass any finite value there, e.g. the station's own).
    i : int
        The station, 0-based.
    n : int
        Number of masses.
    inv2l : float
        1/(2l) [1/m].

    Returns
    -------
    float
        (T x)_i [u/m].
    """
    if n == 1:
        return t_single(x, inv2l)
    if i == 0:
        return t_end(x, x_right, inv2l)
    if i == n - 1:
        return t_end(x, x_left, inv2l)
    return t_inner(x_left, x, x_right, inv2l)


@njit(cache=True, _nrt=False)
def apply_T(work, src, dst, acc, inv2l_row, n):
    """Apply the tridiagonal T = G^-1 in place: work[dst] = T work[src], every case.

    T is 1/(2l) times (3, -1) in the first and last rows, (-1, 2, -1) inside, and 4 for a
    single mass (n = 1); the stations are those of the module docstring.

    Parameters
    ----------
    work : ndarray, shape (rows, >= n, B)
        Per-station scratch, cases innermost; row ``src`` is read [any unit u] and row
        ``dst`` is overwritten with the result [u/m].
    src, dst : int
        Rows of ``work``: the operand and the result (distinct).
    acc : ndarray, shape (rows, B)
        Per-case scratch whose row ``inv2l_row`` holds 1/(2l) of each case [1/m], l = L3/(2n)
        half the mass spacing.
    inv2l_row : int
        That row of ``acc``.
    n : int
        Masses of the link: the first n stations of ``work`` (which may hold more, for a
        link beside a longer one) [1].

    Notes
    -----
    Rows are indexed in place: at small n a view would cost more than the arithmetic.
    """
    B = work.shape[2]
    for c in range(B):
        inv2l = acc[inv2l_row, c]
        if n == 1:
            work[dst, 0, c] = t_single(work[src, 0, c], inv2l)
            continue
        work[dst, 0, c] = t_end(work[src, 0, c], work[src, 1, c], inv2l)
        work[dst, n - 1, c] = t_end(work[src, n - 1, c], work[src, n - 2, c], inv2l)
    for k in range(1, n - 1):
        for c in range(B):
            work[dst, k, c] = t_inner(
                work[src, k - 1, c], work[src, k, c], work[src, k + 1, c], acc[inv2l_row, c]
            )


@njit(cache=True, inline="always")
def t_row(i, n):
    """Row i of T as the factors (a, b_left, b_right) of v_i, v_{i-1} and v_{i+1}.

    In units of 1/(2l); a factor 0 stands for a pin (no neighbour there): the rows that
    ``apply_T`` applies, for kernels that form T v inside loops of their own (the
    foreshortening model's first pass), the pins' factors set outside the loop over cases.

    Parameters
    ----------
    i : int
        The station, 0-based.
    n : int
        Number of masses.

    Returns
    -------
    tuple of float
        (4, 0, 0) for a single mass, (3, 0, 1) and (3, 1, 0) at the end masses, (2, 1, 1)
        inside.
    """
    if n == 1:
        return 4.0, 0.0, 0.0
    if i == 0:
        return 3.0, 0.0, 1.0
    if i == n - 1:
        return 3.0, 1.0, 0.0
    return 2.0, 1.0, 1.0


@njit(cache=True, _nrt=False, inline="always")
def midpoint(v, c):
    """Deflection of case ``c`` at x = L3/2, from the deflections at the stations.

    The middle mass for odd n; for even n the mean of the two middle masses (the linear
    interpolation to L3/2, ``docs/model.md``, "Outputs").

    Parameters
    ----------
    v : ndarray, shape (n, B)
        Deflections of a block [m], cases innermost.
    c : int
        The case (column).

    Returns
    -------
    float
        The midpoint deflection [m].
    """
    n = v.shape[0]
    if n % 2:
        return v[n // 2, c]
    return 0.5 * (v[n // 2 - 1, c] + v[n // 2, c])


@njit(cache=True, _nrt=False, inline="always")
def summarise_link(v, sigma, c, last, summary, moments, col):
    """Fold one link's midpoint deflection and bending stress into case c's summary.

    Parameters
    ----------
    v : ndarray, shape (n, B)
        The link's deflections [m].
    sigma : float
        Its stress per bending moment, (h/2)/I of case c [1/m^3].
    c : int
        The case.
    last : bool
        Whether the evaluation lies in the last revolution (the RMS window).
    summary : ndarray, shape (B, N_SUMMARY)
        Running summary, updated in place: columns ``col`` to ``col + 3`` are the link's
        peak |midpoint| [m], sum of midpoint squares [m^2] (``finish_link``), peak
        |stress| [Pa] and its 1-based station, in the order of ``layout.S_PEAK_MID`` on.
    moments : ndarray, shape (n, B)
        The link's bending moments of the same evaluation [N m].
    col : int
        The link's first column (``layout.S_PEAK_MID``, ``layout.S_ROCKER_PEAK_MID``).
    """
    mid = midpoint(v, c)
    summary[c, col] = max(summary[c, col], abs(mid))
    if last:
        summary[c, col + 1] += mid * mid
    for i in range(v.shape[0]):
        s = abs(moments[i, c]) * sigma
        if s > summary[c, col + 2]:
            summary[c, col + 2] = s
            summary[c, col + 3] = i + 1  # 1-based, as the dataset's station


@njit(cache=True, _nrt=False)
def finish_link(summary, c, rms_samples, col):
    """Turn the link's sum of midpoint squares (column ``col + 1``) into its RMS [m].

    Parameters
    ----------
    summary : ndarray, shape (B, N_SUMMARY)
        Running summary of ``summarise_link``, finished in place.
    c : int
        The case.
    rms_samples : int
        Number of samples summed (>= 1).
    col : int
        The link's first column, as in ``summarise_link``.
    """
    summary[c, col + 1] = math.sqrt(summary[c, col + 1] / rms_samples)
