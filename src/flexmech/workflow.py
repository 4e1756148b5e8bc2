"""The steps the Snakemake rules run (``workflow/scripts/step.py``), one function each.

Each takes the ``snakemake`` object of its job; the logic lives in ``study``,
``figures`` and ``storage``, so the rules carry none.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from pathlib import Path

import yaml

from . import figures, study
from .parameters import Mechanism
from .solver import warm_up
from .storage import read_dataset


def _warm(smk):
    warm_up()
    Path(smk.output[0]).touch()


def _chunk(smk):
    study.write_chunk(smk.config, int(smk.wildcards.chunk), smk.output[0])


def _collect(smk):
    study.write_collected(smk.config, list(smk.input), smk.output[0])


def write_config(config: dict, path) -> None:
    """The config as YAML, for the report and for a reader of results/."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent)
    with os.fdopen(fd, "w") as f:
        yaml.safe_dump(config, f, sort_keys=True)
    os.chmod(tmp, 0o644)
    os.replace(tmp, path)


def _config(smk):
    write_config(smk.config, smk.output[0])


def _figure(smk):
    name = Path(smk.output.png).stem
    ds = read_dataset(smk.input[0]) if len(smk.input) else None
    mech = Mechanism(**smk.config["mechanism"])
    figures.make(name, ds, mech, smk.config["figure_n_masses"], [smk.output.png, smk.output.pdf])


STEPS = {"warm": _warm, "chunk": _chunk, "collect": _collect, "config": _config, "figure": _figure}


def run(smk) -> None:
    """Run the step ``smk.params.step`` with its output sent to the job's log."""
    with open(smk.log[0], "w") as log, contextlib.redirect_stdout(log), contextlib.redirect_stderr(log):
        STEPS[smk.params.step](smk)
