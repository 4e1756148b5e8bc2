"""The steps the Snakemake rules run (``workflow/scripts/step.py``), one function each.

Each takes the ``snakemake`` object of its job; the logic lives in ``study``,
``figures`` and ``storage``, so the rules carry none.
"""

from __future__ import annotations

import contextlib
import sys
from pathlib import Path

import yaml

from . import figures, stability, steady, study, sweep, validation
from .parameters import Mechanism
from .solver import warm_up
from .storage import read_dataset, write_dataset, write_text


def _warm(smk):
    warm_up()
    Path(smk.output[0]).touch()


def _chunk(smk):
    study.write_chunk(smk.config, int(smk.wildcards.chunk), smk.output[0])


def _collect(smk):
    study.write_collected(smk.config, list(smk.input), smk.output.dataset, smk.output.failures)


class FailedCases(RuntimeError):
    """Some cases of the grid failed; they are listed in a CSV file."""


def _check(smk):
    lines = Path(smk.input[0]).read_text().splitlines()[1:]
    if lines:
        raise FailedCases(f"{len(lines)} case(s) failed, listed in {smk.input[0]}")
    Path(smk.output[0]).touch()


def write_config(config: dict, path) -> None:
    """The config as YAML, for the report and for a reader of results/."""
    write_text(path, yaml.safe_dump(config, sort_keys=True))


def _config(smk):
    write_config(smk.config, smk.output[0])


def _figure(smk):
    name = Path(smk.output.png).stem
    ds = read_dataset(smk.input[0]) if len(smk.input) else None
    mech = Mechanism(**smk.config["mechanism"])
    figures.make(name, ds, mech, smk.config["figure_n_masses"], [smk.output.png, smk.output.pdf])


def _sweep_chunk(smk):
    import numba

    numba.set_num_threads(max(1, min(smk.threads, numba.config.NUMBA_NUM_THREADS)))
    sw = sweep.Sweep.from_config(smk.config, smk.wildcards.sweep)
    write_dataset(sweep.chunk_summary(sw, int(smk.wildcards.chunk)), smk.output[0])


def _sweep_collect(smk):
    sweep.collect(list(smk.input), smk.output[0])


def _sweep_histories(smk):
    sw = sweep.Sweep.from_config(smk.config, smk.wildcards.sweep)
    parts = [h for k in range(sw.n_chunks) if (h := sweep.chunk_histories(sw, k)) is not None]
    import xarray as xr

    ds = xr.concat(parts, dim="case", join="outer", combine_attrs="override")
    ds.attrs.update(sweep.sweep_attributes(sw))
    write_dataset(ds, smk.output[0])


def _design_map(smk):
    figures.save(figures.plot_design_map(read_dataset(smk.input[0]), smk.wildcards.sweep), [smk.output.png, smk.output.pdf])


def _stability_chart(smk):
    name = smk.wildcards.chart
    write_dataset(stability.chart(name, smk.config["stability_charts"][name], smk.config["mechanism"]), smk.output[0])


def _stability_figure(smk):
    ds = read_dataset(smk.input[0])
    figures.save(figures.plot_stability_chart(ds, smk.wildcards.chart), [smk.output.png, smk.output.pdf])


def _validation_convergence(smk):
    write_dataset(validation.convergence(smk.config), smk.output[0])


def _validation_galerkin(smk):
    i = int(smk.wildcards.index)
    base = {**smk.config["grid"], **smk.config.get("validation", {}).get("grid", {})}
    grid = {**base, "omega2": [base["omega2"][i]]}
    write_dataset(validation.galerkin_comparison(Mechanism(**smk.config["mechanism"]), grid), smk.output[0])


def _validation(smk):
    ds = validation.finish([read_dataset(p) for p in smk.input])
    write_dataset(ds, smk.output.dataset)
    write_text(smk.output.table, validation.table(ds))
    figures.save(figures.plot_validation(ds), [smk.output.png, smk.output.pdf])


def _steady_state(smk):
    ds = steady.chapter3(smk.config)
    write_dataset(ds, smk.output.dataset)
    figures.save(figures.plot_steady_state(ds), [smk.output.png, smk.output.pdf])


STEPS = {
    "steady_state": _steady_state,
    "validation_convergence": _validation_convergence,
    "validation_galerkin": _validation_galerkin,
    "validation": _validation,
    "stability_chart": _stability_chart,
    "stability_figure": _stability_figure,
    "sweep_chunk": _sweep_chunk,
    "sweep_collect": _sweep_collect,
    "sweep_histories": _sweep_histories,
    "design_map": _design_map,
    "warm": _warm,
    "chunk": _chunk,
    "collect": _collect,
    "check": _check,
    "config": _config,
    "figure": _figure,
}


def run(smk) -> None:
    """Run the step ``smk.params.step`` with its output sent to the job's log.

    A failure is also told on the terminal, in one line, so the user need not open the log.
    """
    with open(smk.log[0], "w") as log, contextlib.redirect_stdout(log), contextlib.redirect_stderr(log):
        try:
            STEPS[smk.params.step](smk)
        except FailedCases as exc:
            print(f"flexmech: {exc}", file=sys.__stderr__)
            raise SystemExit(1) from None
