"""The grid study of Chapter 3: from a config mapping to chunked runs and one dataset.

The config (``config/config.yaml``, schema ``flexmech/config.schema.yaml``, keys in
``config/README.md``) holds the mechanism, the integration settings and the grid of
(omega2, mass_ratio, length_ratio, n_masses). Cases are enumerated in grid order and
cut into chunks of ``cases_per_job`` (``chunks``); each chunk is one job of the workflow
and one NetCDF part, and ``assemble`` puts the collected parts on the grid's dimensions.
"""

from __future__ import annotations

import itertools
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import xarray as xr

from ..io.case import CASE_COORDS, CASE_SCALARS, case_or_failure
from ..io.provenance import global_attributes
from ..io.storage import write_dataset
from ..io.variables import label
from ..model.mechanism import Mechanism
from ..solve.settings import Settings
from . import chunks

TITLE = "flexmech: elastic slider-crank coupler over the Chapter 3 grid of Çömen (2011)"
SUMMARY = (
    "The cases of Chapter 3 of Çömen (2011) on (omega2, mass_ratio, length_ratio, n_masses): "
    "the elastic coupler's transverse deflection, bending moment and bending stress at each "
    "lumped mass, its midpoint deflection and the joint forces at A and B over two crank "
    "revolutions from rest; the data of Figures 3.2-3.15."
)


@dataclass(frozen=True)
class Case:
    """One case of the grid: omega2 [rad/s], M4/M3 [1], L2/L3 [1], n [1].

    Parameters
    ----------
    omega2 : float
        Crank speed [rad/s].
    mass_ratio : float
        Slider to coupler mass ratio M4/M3 [1].
    length_ratio : float
        Crank to coupler length ratio L2/L3 [1].
    n_masses : int
        Number of lumped masses [1].
    """

    omega2: float
    mass_ratio: float
    length_ratio: float
    n_masses: int


def cases(config: dict) -> list[Case]:
    """Every case of the grid, in the order omega2, mass_ratio, length_ratio, n_masses.

    Parameters
    ----------
    config : dict
        A validated workflow config (``grid``: a list of values per case coordinate).

    Returns
    -------
    list of Case
        The product of the grid's values, n_masses varying fastest.
    """
    grid = config["grid"]
    return [Case(*values) for values in itertools.product(*(grid[k] for k in CASE_COORDS))]


def n_chunks(config: dict) -> int:
    """Number of chunks (workflow jobs) of the grid.

    Parameters
    ----------
    config : dict
        A validated workflow config (``grid``, ``cases_per_job``).

    Returns
    -------
    int
        ceil(cases / cases_per_job).
    """
    return chunks.n_chunks(len(cases(config)), config["cases_per_job"])


def chunk_cases(config: dict, index: int) -> list[Case]:
    """The cases of chunk ``index``.

    Parameters
    ----------
    config : dict
        A validated workflow config.
    index : int
        The chunk, 0 .. ``n_chunks(config)`` - 1.

    Returns
    -------
    list of Case
        Its cases, in grid order.

    Raises
    ------
    ParameterError
        If ``index`` is not a chunk of the grid.
    """
    lo, hi = chunks.case_range(len(cases(config)), config["cases_per_job"], index, "the grid")
    return cases(config)[lo:hi]


def settings(config: dict) -> Settings:
    """The integration settings of the config.

    Parameters
    ----------
    config : dict
        A validated workflow config (``integration``: the fields of ``Settings``).

    Returns
    -------
    Settings
        The same for every case of the grid.

    Raises
    ------
    ParameterError
        If a field is outside its range.
    """
    return Settings(**config["integration"])


def mechanism(config: dict, case: Case) -> Mechanism:
    """The mechanism of one case: the config's fixed fields and the case's values.

    Parameters
    ----------
    config : dict
        A validated workflow config (``mechanism``: the fixed fields, SI units).
    case : Case
        The case's omega2, mass_ratio, length_ratio and n_masses.

    Returns
    -------
    Mechanism
        The case's mechanism.

    Raises
    ------
    ParameterError
        If a value is outside its range.
    """
    return Mechanism(
        omega2=case.omega2,
        mass_ratio=case.mass_ratio,
        length_ratio=case.length_ratio,
        n_masses=case.n_masses,
        **config["mechanism"],
    )


def config_attribute(config: dict) -> str:
    """The config as canonical JSON, stored in every dataset it made.

    Parameters
    ----------
    config : dict
        The workflow config.

    Returns
    -------
    str
        JSON with sorted keys and no spaces (the ``flexmech_config`` attribute).
    """
    return json.dumps(config, sort_keys=True, separators=(",", ":"))


def run_chunk(config: dict, index: int) -> xr.Dataset:
    """The cases of chunk ``index``, stacked along a ``case`` dimension.

    A failed case keeps its place, marked by its status (``io.case.case_or_failure``).

    Parameters
    ----------
    config : dict
        A validated workflow config.
    index : int
        The chunk.

    Returns
    -------
    xarray.Dataset
        The histories and scalars of its cases on ``case`` (without ``x``), with the
        ``chunk`` and ``flexmech_config`` attributes.

    Raises
    ------
    ParameterError
        If ``index`` is not a chunk of the grid, or a case's input is refused.
    """
    s = settings(config)
    parts = [
        case_or_failure(mechanism(config, case), s).drop_vars("x")
        for case in chunk_cases(config, index)
    ]
    ds = _stack_cases(parts)
    ds.attrs.update(chunk=np.int32(index), flexmech_config=config_attribute(config))
    return ds


def _with_time(ds: xr.Dataset) -> xr.Dataset:
    return ds.assign_coords(time=ds["crank_angle"] * (np.pi / 180.0) / ds["omega2"])


def _stack_cases(parts: list[xr.Dataset]) -> xr.Dataset:
    """Stack single cases along ``case``; case-independent data must agree."""
    histories = [
        v for v in parts[0].data_vars if "crank_angle" in parts[0][v].dims or v in CASE_SCALARS
    ]
    ds = xr.concat(
        [p.drop_vars("time", errors="ignore") for p in parts],
        dim="case",
        data_vars=histories,
        coords="different",
        compat="equals",
        join="outer",
        combine_attrs="override",
    )
    # A case coordinate shared by every case of the chunk stays scalar in the concat.
    size = ds.sizes["case"]
    ds = ds.assign_coords(
        {k: ("case", np.broadcast_to(ds[k].values, size).copy()) for k in CASE_COORDS}
    )
    ds.attrs.pop("warnings", None)
    doubts = chunks.part_warnings(parts)
    if doubts:
        ds.attrs["warnings"] = "; ".join(doubts)
    return label(_with_time(ds))


def assemble(collected: xr.Dataset, config: dict, doubts: list[str]) -> xr.Dataset:
    """Put the collected chunks on (omega2, mass_ratio, length_ratio, n_masses, ...).

    Parameters
    ----------
    collected : xarray.Dataset
        The chunk parts concatenated along ``case`` (``chunks.collect``).
    config : dict
        The config that made them.
    doubts : list of str
        The physical warnings of the parts (``chunks.part_warnings``).

    Returns
    -------
    xarray.Dataset
        The grid on (omega2, mass_ratio, length_ratio, n_masses, crank_angle, station),
        with ``time`` and ``x`` [m] (NaN beyond n) as coordinates, labelled
        (``docs/conventions.md``, Section 5).
    """
    first_attrs = dict(collected.attrs)
    ds = collected.load().drop_vars("time").set_index(case=list(CASE_COORDS)).unstack("case")
    ds = _with_time(ds)
    per_case = [v for v in ds.data_vars if "crank_angle" in ds[v].dims or v in CASE_SCALARS]
    for name in per_case:
        ds[name] = ds[name].transpose(*CASE_COORDS, ...)
    # Stations of each n: x_i = (2i - 1) L3/(2n), NaN beyond n (docs/conventions.md).
    station = ds["station"].values
    n = ds["n_masses"].values
    x = (2.0 * station[None, :] - 1.0) * config["mechanism"]["L3"] / (2.0 * n[:, None])
    ds = ds.assign_coords(
        x=(("n_masses", "station"), np.where(station[None, :] <= n[:, None], x, np.nan))
    )
    ds["n_masses"] = ds["n_masses"].astype(np.int32)
    ds["station"] = ds["station"].astype(np.int32)
    ds.attrs = {
        **global_attributes(TITLE, SUMMARY),
        **{k: v for k, v in first_attrs.items() if k not in ("chunk", "warnings")},
        "title": TITLE,
        "summary": SUMMARY,
        "flexmech_config": config_attribute(config),
        **({"warnings": "; ".join(doubts)} if doubts else {}),
    }
    return label(ds)


def run(config: dict) -> xr.Dataset:
    """The whole grid in this process: every chunk, then ``assemble``.

    Parameters
    ----------
    config : dict
        A validated workflow config.

    Returns
    -------
    xarray.Dataset
        As ``assemble``.
    """
    parts = [run_chunk(config, k) for k in range(n_chunks(config))]
    return assemble(chunks.collect(parts), config, chunks.part_warnings(parts))


def write_chunk(config: dict, index: int, path) -> Path:
    """Run chunk ``index`` and write it to ``path``.

    Parameters
    ----------
    config : dict
        A validated workflow config.
    index : int
        The chunk.
    path : str or Path
        The NetCDF part to write, chunked one case at a time.

    Returns
    -------
    Path
        ``path``.
    """
    return write_dataset(run_chunk(config, index), path, case_dims=("case",))


def write_collected(config: dict, part_paths, path, failures_path) -> int:
    """Collect the parts into ``path``; list failed cases in ``failures_path``; their number.

    Parameters
    ----------
    config : dict
        The validated workflow config that made the parts.
    part_paths : list of str or Path
        The NetCDF parts of ``write_chunk``, every chunk once.
    path : str or Path
        The grid's NetCDF file (``assemble``).
    failures_path : str or Path
        The CSV of failed cases (``chunks.write_failures``).

    Returns
    -------
    int
        The number of failed cases.
    """
    collected = chunks.collect(part_paths)
    try:
        ds = assemble(collected, config, chunks.part_warnings(part_paths))
    finally:
        collected.close()
    write_dataset(ds, path, case_dims=CASE_COORDS)
    return chunks.write_failures(ds, list(CASE_COORDS), failures_path)
