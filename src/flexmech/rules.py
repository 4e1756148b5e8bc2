"""What every script of the Snakemake workflow shares (``workflow/scripts/<rule>.py``).

Each rule runs one short script named for it; the script opens ``job(snakemake)``,
which sends the step's output to the job's log and tells a failure on the terminal in
one line, so that the user need not open the log.
"""

from __future__ import annotations

import contextlib
import platform
import sys
from pathlib import Path

import yaml

from .errors import DatasetError, ParameterError, SolverError
from .io.storage import write_text


def blas_environment(cpuinfo="/proc/cpuinfo") -> dict[str, str]:
    """The environment that makes OpenBLAS pick the same kernels on every x86-64 CPU.

    OpenBLAS picks its kernels for the CPU it runs on, and LAPACK's results differ in the
    last bits between them (eigenvalues and solves on AVX-512 and on AVX2 machines: the
    stability, steady-state and validation datasets then differ in their last digit).
    The workflow sets this for its jobs, so that its datasets are the same bits on every
    x86-64 machine with AVX2; a variable the user set is kept.

    Parameters
    ----------
    cpuinfo : str or Path
        The kernel's CPU description, read for the ``avx2`` flag.

    Returns
    -------
    dict of str to str
        ``{"OPENBLAS_CORETYPE": "Haswell"}`` on x86-64 with AVX2, else empty.
    """
    if platform.machine() != "x86_64":
        return {}
    try:
        flags = Path(cpuinfo).read_text(encoding="utf-8", errors="replace")
    except OSError:
        return {}
    return {"OPENBLAS_CORETYPE": "Haswell"} if " avx2" in flags else {}


class FailedCases(RuntimeError):
    """Some cases of a study failed; they are listed in a CSV file."""


def check_failures(listing) -> None:
    """Raise FailedCases if the failure table ``listing`` has any row.

    Parameters
    ----------
    listing : str or Path
        A failure table of ``flexmech.studies.chunks.write_failures`` (CSV with a header).

    Raises
    ------
    FailedCases
        If the table lists any case; the message gives their number and the file.
    """
    rows = Path(listing).read_text(encoding="utf-8").splitlines()[1:]
    if rows:
        raise FailedCases(f"{len(rows)} case(s) failed, listed in {listing}")


def write_config(config: dict, path) -> None:
    """The config as YAML, for the report and for a reader of results/.

    Parameters
    ----------
    config : dict
        The validated workflow config.
    path : str or Path
        The YAML file, written atomically, keys sorted.

    Raises
    ------
    DatasetError
        If the folder of ``path`` is missing or not writable.
    """
    write_text(path, yaml.safe_dump(config, sort_keys=True))


@contextlib.contextmanager
def job(smk):
    """Run a rule's step with stdout and stderr in its log; one line on failure.

    Parameters
    ----------
    smk : snakemake.script.Snakemake
        The ``snakemake`` object of the job (it is yielded back); ``smk.log[0]`` is the
        log file, overwritten.

    Yields
    ------
    snakemake.script.Snakemake
        ``smk``.

    Raises
    ------
    SystemExit
        With status 1, in place of a FailedCases, ParameterError, SolverError or
        DatasetError of the step, whose message goes to the log and to the terminal.
    """
    with (
        open(smk.log[0], "w") as log,
        contextlib.redirect_stdout(log),
        contextlib.redirect_stderr(log),
    ):
        try:
            yield smk
        except (FailedCases, ParameterError, SolverError, DatasetError) as exc:
            print(f"flexmech: {exc}", file=log)
            print(f"flexmech: {exc}", file=sys.__stderr__)
            raise SystemExit(1) from None
