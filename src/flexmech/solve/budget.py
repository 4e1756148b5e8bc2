"""What a computation will cost, estimated before it allocates or runs: memory and work.

Memory is the arrays a computation holds at once, 8 bytes a number: the stored
histories of a run and their labelled dataset (samples x n x arrays), the crank-angle
table of RK4 (2 rows a step), the dense n x n operators of the step limit and of the
generalized-alpha iteration matrix, a sweep's summary. A computation is refused, in one
line naming the estimate and the limit, above ``MEMORY_FRACTION`` of this machine's
memory. Work is counted in mass-steps (steps x masses x runs): a run is refused above
``MAX_WORK``, and one above ``PROGRESS_WORK`` shows a progress line on stderr.
"""

from __future__ import annotations

import math
import os
import sys
import time

from ..errors import ParameterError

#: Bytes of one stored number (float64, int64).
BYTES = 8
#: Largest share of this machine's memory one computation may ask for.
MEMORY_FRACTION = 0.5
#: Mass-steps above which a run shows its progress: a few seconds of RK4 on one core
#: (2e6 to 1e8 mass-steps per second, by machine and n).
PROGRESS_WORK = 2e7
#: Mass-steps per segment of a run that shows its progress (about a second of RK4).
SEGMENT_WORK = 5e6
#: Mass-steps above which a run is refused: hours to days on one core.
MAX_WORK = 1e11
#: Arrays of n numbers a stored sample holds at its peak: the states v and dv, the bending
#: moments and stresses, and the copies the labelled dataset and its file make.
HISTORY_ARRAYS = 6
#: Numbers a stored sample holds besides: crank angle, time, midpoint, four joint forces
#: and their copies.
SAMPLE_NUMBERS = 16
#: Dense n x n matrices alive at once while the lumped spectrum is found (T, T/W, S, EI/m
#: S and the eigensolver's workspace).
SPECTRUM_MATRICES = 6
#: Dense n x n matrices alive at once while the generalized-alpha iteration matrix is
#: built and factorised.
ITERATION_MATRICES = 9


def machine_memory() -> int:
    """Physical memory of this machine [bytes].

    Returns
    -------
    int
        ``SC_PHYS_PAGES`` x ``SC_PAGE_SIZE``; 8 GiB where the system does not say.
    """
    try:
        return int(os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE"))
    except (ValueError, OSError, AttributeError):
        return 8 * 2**30


def memory_limit() -> float:
    """The most memory one computation may ask for [bytes]: ``MEMORY_FRACTION`` of this
    machine's.

    Returns
    -------
    float
        The limit [bytes].
    """
    return MEMORY_FRACTION * machine_memory()


def format_bytes(nbytes: float) -> str:
    """A size in binary units, three significant digits: ``'12.8 PiB'``.

    Parameters
    ----------
    nbytes : float
        The size [bytes].

    Returns
    -------
    str
        The size in B, KiB, MiB, GiB, TiB, PiB or EiB.
    """
    units = ("B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB")
    k = 0
    while nbytes >= 1024 and k < len(units) - 1:
        nbytes /= 1024
        k += 1
    return f"{nbytes:.3g} {units[k]}"


def require_memory(what: str, nbytes: float) -> None:
    """Refuse, in one line, a computation whose arrays would not fit in memory.

    Parameters
    ----------
    what : str
        The computation, for the message (e.g. ``"a run of 721 samples of 9 masses"``).
    nbytes : float
        Its estimated memory [bytes].

    Raises
    ------
    ParameterError
        If ``nbytes`` is above ``memory_limit()``; the message names both.
    """
    limit = memory_limit()
    if not nbytes <= limit:
        raise ParameterError(
            f"{what} needs an estimated {format_bytes(nbytes)} of memory, above the limit of "
            f"{format_bytes(limit)} ({MEMORY_FRACTION:.0%} of this machine's "
            f"{format_bytes(machine_memory())}): ask for less"
        )


def require_work(what: str, work: float) -> None:
    """Refuse, in one line, a computation of more than ``MAX_WORK`` mass-steps.

    Parameters
    ----------
    what : str
        The computation, for the message.
    work : float
        Its estimated work [mass-steps: steps x masses x runs].

    Raises
    ------
    ParameterError
        If ``work`` is above ``MAX_WORK``; the message names both.
    """
    if not work <= MAX_WORK:
        raise ParameterError(
            f"{what} needs an estimated {work:.3g} mass-steps (steps x masses), above the "
            f"limit of {MAX_WORK:.3g} (hours to days on one core): ask for fewer steps, masses "
            "or revolutions"
        )


def history_bytes(samples: float, n: int) -> float:
    """Memory of a run's stored histories and their labelled dataset [bytes].

    Parameters
    ----------
    samples : float
        Stored samples [1].
    n : int
        Masses [1].

    Returns
    -------
    float
        samples x (``HISTORY_ARRAYS`` n + ``SAMPLE_NUMBERS``) x 8 [bytes].
    """
    return float(samples) * (HISTORY_ARRAYS * n + SAMPLE_NUMBERS) * BYTES


def table_bytes(steps: float, width: int, tables: int = 1) -> float:
    """Memory of crank-angle tables on the half-step grid of RK4 [bytes].

    Parameters
    ----------
    steps : float
        Steps per revolution [1] (two rows a step).
    width : int
        Numbers a row.
    tables : int
        Tables held at once.

    Returns
    -------
    float
        tables x 2 steps x width x 8 [bytes].
    """
    return float(tables) * 2.0 * float(steps) * width * BYTES


def dense_bytes(n: int, matrices: int) -> float:
    """Memory of ``matrices`` dense n x n matrices [bytes].

    Parameters
    ----------
    n : int
        Their order [1].
    matrices : int
        How many are alive at once.

    Returns
    -------
    float
        matrices x n^2 x 8 [bytes].
    """
    return float(matrices) * float(n) * float(n) * BYTES


class Progress:
    """A progress line on stderr, rewritten in place: share done, time spent, time left.

    Parameters
    ----------
    what : str
        The computation (e.g. ``"RK4 run of 9 masses, 2 revolutions"``).
    total : float
        Its work in any unit (> 0), of which ``update`` reports the share done.
    stream : file-like, optional
        Where to write; default ``sys.stderr`` at the time of each write.
    """

    def __init__(self, what: str, total: float, stream=None):
        self.what = what
        self.total = float(total)
        self.stream = stream
        self.started = time.perf_counter()
        self.update(0.0)

    def _write(self, text: str) -> None:
        stream = self.stream if self.stream is not None else sys.stderr
        stream.write(text)
        stream.flush()

    def update(self, done: float) -> None:
        """Rewrite the line for ``done`` of the total.

        Parameters
        ----------
        done : float
            Work done so far, in the unit of ``total``.
        """
        share = min(1.0, max(0.0, done / self.total))
        elapsed = time.perf_counter() - self.started
        left = elapsed * (1.0 - share) / share if share > 0 else math.nan
        tail = f", about {left:,.0f} s left" if math.isfinite(left) else ""
        self._write(f"\rflexmech: {self.what}: {share:.0%} done, {elapsed:,.0f} s{tail} ")

    def close(self) -> None:
        """End the line (a newline after the last rewrite)."""
        self._write("\n")


def notice(what: str, work: float, stream=None) -> None:
    """One line on stderr for a long computation that cannot show its progress.

    Parameters
    ----------
    what : str
        The computation.
    work : float
        Its estimated work [mass-steps].
    stream : file-like, optional
        Where to write; default ``sys.stderr``.
    """
    stream = stream if stream is not None else sys.stderr
    stream.write(
        f"flexmech: {what}: an estimated {work:.3g} mass-steps in one kernel call, "
        "no progress is shown until it ends\n"
    )
    stream.flush()
