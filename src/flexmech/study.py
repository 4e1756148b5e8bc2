"""A grid study of cases: from a config mapping to chunked runs and one combined dataset.

The config (``config/config.yaml``, schema ``workflow/schemas/config.schema.yaml``) holds
the mechanism, the integration settings and the grid of (omega2, mass_ratio,
length_ratio, n_masses). Cases are enumerated in grid order and cut into chunks of
``cases_per_job``; each chunk is one job of the workflow and one NetCDF part, and
``collect`` merges the parts into a dataset on the grid's dimensions.
"""

from __future__ import annotations

import itertools
import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import xarray as xr

from .dataset import CASE_COORDS, CASE_SCALARS, STATUS_FLAGS, case_or_failure, global_attributes, label
from .parameters import Mechanism, ParameterError
from .solver import Settings, resolve_steps
from .storage import read_dataset, write_dataset, write_text

SCHEMA = Path(__file__).resolve().parent / "config.schema.json"


def validate_config(config: dict) -> dict:
    """Check ``config`` against the schema; a ParameterError names the first bad key."""
    import jsonschema

    schema = json.loads(SCHEMA.read_text())
    errors = sorted(jsonschema.Draft202012Validator(schema).iter_errors(config), key=lambda e: list(e.path))
    if errors:
        err = errors[0]
        where = ".".join(str(p) for p in err.absolute_path) or "(top level)"
        raise ParameterError(f"config key {where}: {err.message}")
    # The typed objects check what a schema cannot (finite values, the step limits), so
    # that every error is found before anything runs.
    def check(key, make):
        try:
            return make()
        except ParameterError as exc:
            raise ParameterError(f"config key {key}: {exc}") from None

    s = check("integration", lambda: Settings(**config["integration"]))
    grid = config["grid"]
    check("mechanism", lambda: Mechanism(**config["mechanism"]))
    for key, values in grid.items():
        for value in values:
            check(f"grid.{key}", lambda: Mechanism(**{**config["mechanism"], key: value}))
    # The finest step the grid needs: most masses at the lowest speed (in steps per turn).
    worst = Mechanism(**config["mechanism"], omega2=min(grid["omega2"]), n_masses=max(grid["n_masses"]))
    check("integration.steps_per_cycle", lambda: resolve_steps(worst, s))
    figure_n = config.get("figure_n_masses")
    if figure_n is not None and figure_n not in config["grid"]["n_masses"]:
        raise ParameterError(
            f"config key figure_n_masses: {figure_n} is not in grid.n_masses {config['grid']['n_masses']}"
        )
    return config


@dataclass(frozen=True)
class Case:
    omega2: float
    mass_ratio: float
    length_ratio: float
    n_masses: int


def cases(config: dict) -> list[Case]:
    """Every case of the grid, in the order omega2, mass_ratio, length_ratio, n_masses."""
    grid = config["grid"]
    return [Case(*values) for values in itertools.product(*(grid[k] for k in CASE_COORDS))]


def n_chunks(config: dict) -> int:
    return math.ceil(len(cases(config)) / config["cases_per_job"])


def chunk_cases(config: dict, index: int) -> list[Case]:
    size = config["cases_per_job"]
    if not 0 <= index < n_chunks(config):
        raise ParameterError(f"chunk {index} is not allowed: the grid has chunks 0..{n_chunks(config) - 1}")
    return cases(config)[index * size : (index + 1) * size]


def settings(config: dict) -> Settings:
    return Settings(**config["integration"])


def mechanism(config: dict, case: Case) -> Mechanism:
    return Mechanism(
        omega2=case.omega2,
        mass_ratio=case.mass_ratio,
        length_ratio=case.length_ratio,
        n_masses=case.n_masses,
        **config["mechanism"],
    )


def config_attribute(config: dict) -> str:
    """The config as canonical JSON, stored in every dataset it made."""
    return json.dumps(config, sort_keys=True, separators=(",", ":"))


def run_chunk(config: dict, index: int) -> xr.Dataset:
    """The cases of chunk ``index``, stacked along a ``case`` dimension."""
    s = settings(config)
    parts = []
    for case in chunk_cases(config, index):
        parts.append(case_or_failure(mechanism(config, case), s).drop_vars("x"))
    ds = _stack_cases(parts)
    ds.attrs.update(chunk=np.int32(index), flexmech_config=config_attribute(config))
    return ds


def _stack_cases(parts: list[xr.Dataset]) -> xr.Dataset:
    """Concatenate along ``case``: histories are stacked, case-independent data must agree."""
    histories = [v for v in parts[0].data_vars if "crank_angle" in parts[0][v].dims or v in CASE_SCALARS]
    ds = xr.concat(
        [p.drop_vars("time", errors="ignore") for p in parts],
        dim="case",
        data_vars=histories,
        coords="different",
        compat="equals",
        join="outer",
        combine_attrs="override",
    )
    size = ds.sizes["case"]
    ds = ds.assign_coords({k: ("case", np.broadcast_to(ds[k].values, size).copy()) for k in CASE_COORDS})
    doubts = [w for p in parts for w in p.attrs.get("warnings", "").split("; ") if w]
    ds.attrs.pop("warnings", None)
    if doubts:
        ds.attrs["warnings"] = "; ".join(sorted(set(doubts)))
    return label(ds.assign_coords(time=ds["crank_angle"] * (np.pi / 180.0) / ds["omega2"]))


def collect(parts: list[xr.Dataset], config: dict) -> xr.Dataset:
    """Merge chunk datasets into one on (omega2, mass_ratio, length_ratio, n_masses, ...)."""
    ds = _stack_cases(parts)
    ds = ds.drop_vars("time").set_index(case=list(CASE_COORDS)).unstack("case")
    ds = ds.assign_coords(time=ds["crank_angle"] * (np.pi / 180.0) / ds["omega2"])
    per_case = [v for v in ds.data_vars if "crank_angle" in ds[v].dims or v in CASE_SCALARS]
    for name in per_case:
        ds[name] = ds[name].transpose(*CASE_COORDS, ...)
    # Stations of each n: x_i = (2i - 1) L3/(2n), NaN beyond n (CONVENTIONS: x per station).
    station = ds["station"].values
    n = ds["n_masses"].values
    x = (2.0 * station[None, :] - 1.0) * config["mechanism"]["L3"] / (2.0 * n[:, None])
    ds = ds.assign_coords(x=(("n_masses", "station"), np.where(station[None, :] <= n[:, None], x, np.nan)))
    ds["n_masses"] = ds["n_masses"].astype(np.int32)
    ds["station"] = ds["station"].astype(np.int32)
    doubts = ds.attrs.get("warnings")  # aggregated over the parts by _stack_cases
    ds.attrs = {
        **global_attributes("flexmech: elastic slider-crank coupler over the Chapter 3 grid of Çömen (2011)"),
        **{k: v for k, v in parts[0].attrs.items() if k not in ("chunk", "warnings")},
        "title": "flexmech: elastic slider-crank coupler over the Chapter 3 grid of Çömen (2011)",
        "flexmech_config": config_attribute(config),
        **({"warnings": doubts} if doubts else {}),
    }
    return label(ds)


def failed_cases(ds: xr.Dataset) -> list[dict]:
    """The failed cases of a grid or chunk dataset: case values, reason, crank angle."""
    flat = ds[["status", "failure_crank_angle"]]
    if "case" not in flat.dims:
        flat = flat.stack(case=list(CASE_COORDS))
    out = []
    for i in np.flatnonzero(flat["status"].values != 0):
        c = flat.isel(case=i)
        out.append(
            {
                **{k: c[k].item() for k in CASE_COORDS},
                "reason": STATUS_FLAGS[int(c["status"])],
                "failure_crank_angle": float(c["failure_crank_angle"]),
            }
        )
    return out


def write_failures(ds: xr.Dataset, path) -> int:
    """List the failed cases as CSV (a header alone when none); returns their number."""
    rows = failed_cases(ds)
    lines = [",".join([*CASE_COORDS, "reason", "failure_crank_angle_deg"])]
    lines += [",".join(str(r[k]) for k in [*CASE_COORDS, "reason", "failure_crank_angle"]) for r in rows]
    write_text(path, "\n".join(lines) + "\n")
    return len(rows)


def write_chunk(config: dict, index: int, path) -> Path:
    return write_dataset(run_chunk(config, index), path, case_dims=("case",))


def write_collected(config: dict, part_paths, path, failures_path=None) -> int:
    """Merge the parts into ``path``; list failed cases in ``failures_path``; their number."""
    ds = collect([read_dataset(p) for p in part_paths], config)
    write_dataset(ds, path, case_dims=CASE_COORDS)
    return write_failures(ds, failures_path) if failures_path else len(failed_cases(ds))
