"""What every script of the Snakemake workflow shares (``workflow/scripts/<rule>.py``).

Each rule runs one short script named for it; the script opens ``job(snakemake)``,
which sends the step's output to the job's log and tells a failure on the terminal in
one line, so that the user need not open the log.
"""

from __future__ import annotations

import contextlib
import sys
from pathlib import Path

import yaml

from .errors import DatasetError, ParameterError, SolverError
from .io.storage import write_text


class FailedCases(RuntimeError):
    """Some cases of a study failed; they are listed in a CSV file."""


def check_failures(listing) -> None:
    """Raise FailedCases if the failure table ``listing`` has any row."""
    rows = Path(listing).read_text().splitlines()[1:]
    if rows:
        raise FailedCases(f"{len(rows)} case(s) failed, listed in {listing}")


def write_config(config: dict, path) -> None:
    """The config as YAML, for the report and for a reader of results/."""
    write_text(path, yaml.safe_dump(config, sort_keys=True))


@contextlib.contextmanager
def job(smk):
    """Run a rule's step with stdout and stderr in its log; one line on failure.

    Parameters
    ----------
    smk : snakemake.script.Snakemake
        The ``snakemake`` object of the job (it is yielded back).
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
