"""Design-space sweeps: summary measures of many cases, in numba-parallel lockstep blocks.

A sweep names ranges for any of ``SWEEP_PARAMETERS`` (each a list, a linspace or a
logspace, ``axes.axis``); its cases are the product of the ranges, in that order. A
chunk of cases is run in one kernel call (``flexmech.solve.batch.summaries``). Only
summary measures are kept per case; full histories only for the cases a ``histories``
filter selects. The dask runner is ``distributed``.

Datasets are NetCDF: a summary is a few numbers a case (1e6 cases are ~100 MB), so one
file is the archive format users already read; the parts of a sweep are combined lazily
with dask (``chunks.collect``) and streamed to disk.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import xarray as xr

from ..core import eom, layout
from ..errors import ParameterError, SolverError
from ..io.case import case_or_failure
from ..io.provenance import global_attributes
from ..io.storage import check_output, read_dataset, write_dataset
from ..io.variables import label
from ..model import LINKAGE_CLASSES, linkage_class
from ..model.checks import positive_int
from ..model.four_bar import FourBar, grashof_class
from ..model.mechanism import Mechanism
from ..model.validity import counted_warnings, issue
from ..solve import budget
from ..solve.batch import summaries
from ..solve.floquet import largest_modulus
from ..solve.linkages import check_model, linkage_of, rocker_columns
from ..solve.settings import Settings, model_code, rk4_step_limit
from . import chunks
from .axes import axis, check_selection

#: Parameters a sweep may range over: the case coordinates and the mechanism fields.
SWEEP_PARAMETERS = (
    "omega2",
    "mass_ratio",
    "length_ratio",
    "offset_ratio",
    "ground_ratio",
    "rocker_ratio",
    "rocker_inertia_ratio",
    "n_masses",
    "L3",
    "E",
    "rho",
    "b",
    "h",
)
#: Default sweep step as a fraction of the RK4 limit: keeps the peak midpoint deflection
#: within 1e-4 of its converged value (benchmarks/sweep.py measures it).
STEP_FRACTION = 0.5


@dataclass
class Sweep:
    """A named sweep: the ranges, the fixed mechanism fields and how to run it."""

    name: str
    axes: dict
    mechanism: dict = field(default_factory=dict)
    cycles: float = 2.0
    steps_per_cycle: int | None = None
    cases_per_job: int = 4096
    histories: dict = field(default_factory=dict)
    model: str = "nonlinear"
    stability: bool = False
    linkage: str = "slider-crank"

    @classmethod
    def from_config(cls, config: dict, name: str) -> Sweep:
        """A named sweep of a validated config (``config.validate_config``).

        Parameters
        ----------
        config : dict
            The config, its defaults filled in.
        name : str
            A key of ``config["sweeps"]``.

        Raises
        ------
        ParameterError
            If the config has no sweep of that name.
        """
        # The config has been validated, which filled in every default of the schema.
        sweeps = config["sweeps"]
        if name not in sweeps:
            raise ParameterError(
                f"sweep {name!r} is not in the config: its sweeps are {', '.join(sweeps) or 'none'}"
            )
        spec = sweeps[name]
        integration = spec["integration"]
        mechanism = dict(config["mechanism"])
        if spec["linkage"] == "four-bar":
            mechanism["branch"] = spec["branch"]
            if spec["rocker_n_masses"]:  # a rigid rocker's sweep keeps the attributes it had
                mechanism["rocker_n_masses"] = spec["rocker_n_masses"]
        return cls(
            name=name,
            axes={k: axis(k, v) for k, v in spec["parameters"].items()},
            mechanism=mechanism,
            cycles=integration["cycles"],
            steps_per_cycle=integration["steps_per_cycle"],
            cases_per_job=spec["cases_per_job"],
            histories=spec["histories"],
            model=integration["model"],
            stability=spec["stability"],
            linkage=spec["linkage"],
        )

    def __post_init__(self):
        if not isinstance(self.axes, dict) or not self.axes:
            raise ParameterError(
                f"sweep {self.name!r}: axes = {self.axes!r} is not allowed: give a mapping of at "
                f"least one of {', '.join(SWEEP_PARAMETERS)} to its values"
            )
        unknown = sorted(set(self.axes) - set(SWEEP_PARAMETERS), key=str)
        if unknown:
            raise ParameterError(
                f"sweep axis {unknown[0]!r} is not allowed: choose from "
                f"{', '.join(SWEEP_PARAMETERS)}"
            )
        try:
            kind = linkage_class(self.linkage)
        except ParameterError as exc:
            raise ParameterError(f"sweep {self.name!r}: {exc}") from None
        foreign = sorted(set(self.axes) - set(kind.field_names()), key=str)
        if foreign:
            raise ParameterError(
                f"sweep {self.name!r}: axis {foreign[0]!r} is not allowed for the "
                f"{self.linkage}: it is a field of another linkage"
            )
        if not isinstance(self.mechanism, dict):
            raise ParameterError(
                f"sweep {self.name!r}: mechanism = {self.mechanism!r} is not allowed: give a "
                "mapping of Mechanism fields to values"
            )
        fixed = kind().replace(**self.mechanism)  # unknown fields: one line, not a TypeError
        unused = [
            (what, k)
            for what, given in (("axis", self.axes), ("mechanism field", self.mechanism))
            for k in ("mass_ratio", "rocker_inertia_ratio")
            if k in given
        ]
        if getattr(fixed, "rocker_elastic", False) and unused:
            raise ParameterError(
                f"sweep {self.name!r}: {unused[0][0]} {unused[0][1]!r} is not allowed with an "
                f"elastic rocker (rocker_n_masses = {fixed.rocker_n_masses}): its mass and "
                "inertia are its section's (rho4 b4 h4 L4)"
            )
        # Every axis through ``axis`` (idempotent on its own output): checked, each value once.
        self.axes = {k: axis(k, v) for k, v in self.axes.items()}
        check_selection(self.axes, self.histories, f"sweep {self.name!r} histories")
        checked = Settings(
            cycles=self.cycles, model=self.model, steps_per_cycle=self.steps_per_cycle
        )
        check_model(fixed, checked.model)
        self.cycles, self.steps_per_cycle = checked.cycles, checked.steps_per_cycle
        self.cases_per_job = positive_int("cases_per_job", self.cases_per_job, "cases per job")
        check_budget(self)  # before the per-value checks below: a sweep too large stops here
        # Every value must make a valid mechanism, with a kernel of the model (an n_masses
        # axis may hold 0, a rigid coupler): checked before anything runs.
        for name, values in self.axes.items():
            for value in values:
                check_model(self.mechanism_of({name: value}), checked.model)
        self._check_geometry_product()

    def _check_geometry_product(self) -> None:
        """Every combination of the geometry's axes must make a linkage whose crank turns
        fully (each value alone is checked above, with the others fixed): the first
        combination that does not is refused with its mechanism's message."""
        base = self.mechanism_of({})
        names = [k for k in linkage_of(base).geometry_fields if k in self.axes]
        if len(names) < 2:
            return
        grids = np.meshgrid(*(np.asarray(self.axes[k], float) for k in names), indexing="ij")
        columns = {**base.as_dict(), **{k: g.ravel() for k, g in zip(names, grids)}}
        bad = np.flatnonzero(~type(base).turns_fully(**columns))
        if bad.size:
            self.mechanism_of({k: float(columns[k][bad[0]]) for k in names})

    @property
    def names(self) -> list[str]:
        """The swept parameters, in ``SWEEP_PARAMETERS`` order."""
        return [k for k in SWEEP_PARAMETERS if k in self.axes]

    @property
    def n_cases(self) -> int:
        """Number of cases: the product of the axis lengths."""
        return math.prod(len(self.axes[k]) for k in self.names)

    @property
    def n_chunks(self) -> int:
        """Number of chunks of ``cases_per_job`` cases."""
        return chunks.n_chunks(self.n_cases, self.cases_per_job)

    def mechanism_of(self, values: dict) -> Mechanism:
        """The mechanism of one case (its linkage's class): the fixed fields, ``values`` over.

        Parameters
        ----------
        values : dict
            Swept parameter values of the case, SI units.
        """
        return LINKAGE_CLASSES[self.linkage](**{**self.mechanism, **values})

    def case_values(self, lo: int, hi: int) -> dict:
        """Columns of parameter values for cases lo..hi-1 (product order, last axis fastest).

        Parameters
        ----------
        lo, hi : int
            The range of cases.

        Returns
        -------
        dict
            Swept parameter name -> ndarray of shape (hi - lo,).
        """
        shape = [len(self.axes[k]) for k in self.names]
        idx = np.unravel_index(np.arange(lo, hi), shape)
        return {k: self.axes[k][i] for k, i in zip(self.names, idx)}


#: Numbers a case holds in a sweep's summary: its variables and coordinates, and the
#: copy the collect makes of the parts.
SUMMARY_NUMBERS = 2 * (18 + len(SWEEP_PARAMETERS) + 1)
#: Numbers a case holds while its chunk runs: constants, summary, columns and variables.
CHUNK_NUMBERS = 64


def check_budget(sweep: Sweep) -> None:
    """Refuse a sweep whose summary or chunk would not fit in memory, before it runs.

    Parameters
    ----------
    sweep : Sweep
        The sweep (its axes built, ``cases_per_job`` checked).

    Raises
    ------
    ParameterError
        If the summary (``SUMMARY_NUMBERS`` a case) or one chunk (``CHUNK_NUMBERS`` a
        case) needs more memory than ``flexmech.solve.budget.memory_limit``.
    """
    cases = sweep.n_cases
    budget.require_memory(
        f"sweep {sweep.name!r} of {cases} cases (its summary)",
        budget.BYTES * SUMMARY_NUMBERS * float(cases),
    )
    budget.require_memory(
        f"sweep {sweep.name!r}: a chunk of {min(cases, sweep.cases_per_job)} cases",
        budget.BYTES * CHUNK_NUMBERS * float(min(cases, sweep.cases_per_job)),
    )


def columns(sweep: Sweep, values: dict, count: int) -> dict:
    """Every Mechanism field for a range of cases: the swept column, else the fixed value.

    Parameters
    ----------
    sweep : Sweep
        The sweep.
    values : dict
        Swept columns of the cases (``Sweep.case_values``).
    count : int
        Number of cases.

    Returns
    -------
    dict
        Field name -> array of shape (count,) (broadcast views for fixed fields).
    """
    base = sweep.mechanism_of({})
    return {
        k: np.broadcast_to(np.asarray(values[k]) if k in values else getattr(base, k), count)
        for k in base.field_names()
    }


def _steps(sweep: Sweep, linkage, values: dict, count: int) -> np.ndarray:
    """Steps per revolution of each case: RK4 at STEP_FRACTION of its limit, or the sweep's own."""
    base = sweep.mechanism_of({})
    # The RK4 limit depends on the links' beams alone: one eigenproblem per distinct set.
    beam = linkage.beam_fields
    keys = list(zip(*(np.broadcast_to(values.get(k, getattr(base, k)), count) for k in beam)))
    limit = {key: rk4_step_limit(base.replace(**dict(zip(beam, key)))) for key in set(keys)}
    dt_max = np.array([limit[k] for k in keys])
    omega2 = np.broadcast_to(values.get("omega2", base.omega2), count)
    need = np.ceil(2 * np.pi / (omega2 * dt_max)).astype(np.int64)
    if sweep.steps_per_cycle is None:
        return ladder(np.ceil(2 * np.pi / (omega2 * STEP_FRACTION * dt_max)))
    steps = np.full(count, int(sweep.steps_per_cycle))
    if np.any(steps < need):
        k = int(np.argmax(need - steps))
        raise ParameterError(
            f"steps_per_cycle = {sweep.steps_per_cycle} is above the RK4 stability limit for "
            "some cases of "
            f"sweep {sweep.name!r}: use at least {int(need.max())} (case {k})"
        )
    return steps


def ladder(needed) -> np.ndarray:
    """Steps per revolution on a ladder of rungs 2^(1/4) apart (multiples of 4), at or above
    ``needed``: a case's step depends on the case alone (not on the cases it shares a block
    with), and cases of nearby speeds share a rung, so blocks fill up."""
    rung = np.ceil(4 * np.log2(np.maximum(np.asarray(needed, float), 1.0) / 64.0) - 1e-9)
    return (4 * np.ceil(16 * 2.0 ** (np.maximum(rung, 0) / 4))).astype(np.int64)


def run_summary(sweep: Sweep, lo: int, hi: int) -> xr.Dataset:
    """Summary measures of cases lo..hi-1: one kernel call per (n, step), no Python per case.

    Parameters
    ----------
    sweep : Sweep
        The sweep.
    lo, hi : int
        The range of cases, in the sweep's product order.

    Returns
    -------
    xarray.Dataset
        One value of each summary measure per case, on a ``case`` dimension.
    """
    count = hi - lo
    values = sweep.case_values(lo, hi)
    col = columns(sweep, values, count)
    linkage = linkage_of(sweep.mechanism_of({}))
    p = linkage.constants(col, count)
    n = np.column_stack([col[k] for k in linkage.mass_fields]).astype(np.int64)
    steps = _steps(sweep, linkage, values, count)
    geometry = linkage.geometry_rows(col, count)
    what = f"sweep {sweep.name!r}: cases {lo}..{hi - 1} ({int(steps.max())} steps per revolution)"
    budget.require_work(what, float(np.sum(sweep.cycles * steps * n.sum(axis=1))))
    tables = len(np.unique(np.column_stack([geometry, steps]), axis=0))
    width = eom.table_width(linkage.code)
    budget.require_memory(what, budget.table_bytes(int(steps.max()), width, tables))
    status, stop_step, summary = summaries(
        p, n, geometry, steps, model_code(sweep.model), sweep.cycles, linkage
    )
    failed = status != layout.OK
    summary[failed] = np.nan
    data = {
        "peak_midpoint_deflection": summary[:, layout.S_PEAK_MID],
        "rms_midpoint_deflection": summary[:, layout.S_RMS_MID],
        "peak_bending_stress": summary[:, layout.S_PEAK_STRESS],
        "peak_bending_stress_x": _peak_x(summary, layout.S_PEAK_STRESS_STATION, p[:count]),
        "peak_joint_force_A": summary[:, layout.S_PEAK_FA],
        "peak_joint_force_B": summary[:, layout.S_PEAK_FB],
        "speed_ratio": p[:count, layout.P_OMEGA2] / _omega1(col),
        "first_natural_frequency": _omega1(col),
    }
    rigid = n[:, 0] == 0  # a rigid coupler (a four-bar's): no deflection, no stress
    deflection = ("peak_midpoint_deflection", "rms_midpoint_deflection", "peak_bending_stress")
    modal = ("peak_bending_stress_x", "speed_ratio", "first_natural_frequency")
    for name in (*deflection, *modal):
        if rigid.all():
            del data[name]
        else:
            data[name] = np.where(rigid, np.nan, data[name])
    if len(linkage.mass_fields) > 1:  # the elastic rocker's rows follow the coupler's
        rocker = p[count:]
        data |= {
            "peak_rocker_midpoint_deflection": summary[:, layout.S_ROCKER_PEAK_MID],
            "rms_rocker_midpoint_deflection": summary[:, layout.S_ROCKER_RMS_MID],
            "peak_rocker_bending_stress": summary[:, layout.S_ROCKER_PEAK_STRESS],
            "peak_rocker_bending_stress_x": _peak_x(
                summary, layout.S_ROCKER_PEAK_STRESS_STATION, rocker
            ),
            "peak_joint_force_O4": summary[:, layout.S_PEAK_FO4],
            "rocker_first_natural_frequency": _omega1(rocker_columns(col, count)),
        }
    data |= {
        "steps_per_cycle": steps.astype(np.int32),
        "failure_crank_angle": np.where(failed, 360.0 * stop_step / steps, np.nan),
        "status": status.astype(np.int8),
    }
    if sweep.stability:
        # One monodromy (2n + 1 linear runs) per case: a Python loop, unlike the summary.
        data["largest_floquet_modulus"] = np.array(
            [
                _modulus_or_nan(sweep.mechanism_of({k: v[i] for k, v in values.items()}))
                for i in range(count)
            ]
        )
    coords = {k: ("case", np.asarray(v)) for k, v in values.items()}
    coords["case"] = np.arange(lo, hi, dtype=np.int64)
    ds = xr.Dataset({k: ("case", v) for k, v in data.items()}, coords=coords)
    return label(ds)


def _omega1(col: dict) -> np.ndarray:
    """First natural frequency of each case's pinned-pinned link at rest [rad/s], from
    its fields (``columns``; the rocker's: ``rocker_columns``)."""
    A = col["b"] * col["h"]
    I = col["b"] * col["h"] ** 3 / 12  # noqa: E741 - the symbol of beam theory
    return math.pi**2 * np.sqrt(col["E"] * I / (col["rho"] * A * col["L3"] ** 4))


def _peak_x(summary: np.ndarray, column: int, p: np.ndarray) -> np.ndarray:
    """Where along its link each case's peak stress occurs: x = (2 i - 1) l of its 1-based
    station i [m]; NaN for a failed case."""
    station = summary[:, column]
    return np.where(
        np.isnan(station), np.nan, (2 * np.nan_to_num(station, nan=1.0) - 1) * p[:, layout.P_L]
    )


def _modulus_or_nan(mech: Mechanism) -> float:
    """The largest Floquet modulus, or NaN where the monodromy failed: no verdict."""
    try:
        return largest_modulus(mech)
    except SolverError:
        return math.nan


def summary_warnings(ds: xr.Dataset) -> list[str]:
    """The validity checks over a sweep's summary, counted: one message a rule some case
    breaks (``flexmech.model.validity.counted_warnings``), from its columns at once.

    Parameters
    ----------
    ds : xarray.Dataset
        A sweep summary (``run_summary``, or the collected parts) with the sweep's
        attributes (``sweep_attributes``: the fixed mechanism fields).

    Returns
    -------
    list of str
        E.g. ``"3 of 2583 cases: crank speed near or above the first natural frequency
        (omega2/omega1 > 0.5; up to 0.634)"``; empty if no case breaks a rule. A case
        whose monodromy failed (``largest_floquet_modulus`` NaN) is counted too.
    """
    spec = json.loads(ds.attrs["sweep"]) if "sweep" in ds.attrs else {}
    kind = LINKAGE_CLASSES[spec.get("linkage", "slider-crank")]
    base = kind().replace(**spec.get("mechanism", {}))

    def _column(name):
        return np.asarray(ds[name].values if name in ds.coords else getattr(base, name), float)

    L3 = _column("L3")
    out = []
    if "peak_midpoint_deflection" in ds:  # an elastic coupler's checks
        out += counted_warnings(
            _column("h") / L3 * np.ones(ds.sizes["case"]),
            ds["speed_ratio"].values,
            ds["peak_midpoint_deflection"].values / L3,
        )
    if "peak_rocker_midpoint_deflection" in ds:  # the elastic rocker's own checks
        L4 = _column("rocker_ratio") * L3
        h4 = _column("h") if base.rocker_h is None else base.rocker_h
        out += counted_warnings(
            h4 / L4 * np.ones(ds.sizes["case"]),
            _column("omega2") / ds["rocker_first_natural_frequency"].values,
            ds["peak_rocker_midpoint_deflection"].values / L4,
            unit="cases (the elastic rocker)",
        )
    if "largest_floquet_modulus" in ds:
        failed = int(np.count_nonzero(np.isnan(ds["largest_floquet_modulus"].values)))
        if failed:
            out.append(
                f"{failed} of {ds.sizes['case']} cases: the monodromy failed "
                "(largest_floquet_modulus NaN: no verdict)"
            )
    return out


def record_warnings(ds: xr.Dataset) -> list[str]:
    """Store a summary's counted warnings in its ``warnings`` attribute and issue them.

    Parameters
    ----------
    ds : xarray.Dataset
        A sweep summary with the sweep's attributes, changed in place (the attribute is
        set only if some case breaks a rule).

    Returns
    -------
    list of str
        The messages (``summary_warnings``), each issued as a ``FlexmechWarning``.
    """
    found = summary_warnings(ds)
    if found:
        ds.attrs["warnings"] = "; ".join(found)
    issue(found)
    return found


def chunk_range(sweep: Sweep, index: int) -> tuple[int, int]:
    """Cases lo..hi-1 of chunk ``index`` of the sweep.

    Parameters
    ----------
    sweep : Sweep
        The sweep.
    index : int
        The chunk.

    Raises
    ------
    ParameterError
        If the sweep has no such chunk.
    """
    return chunks.case_range(sweep.n_cases, sweep.cases_per_job, index, f"sweep {sweep.name!r}")


def chunk_summary(sweep: Sweep, index: int) -> xr.Dataset:
    """The summary part of chunk ``index``, with the sweep's attributes.

    Parameters
    ----------
    sweep : Sweep
        The sweep.
    index : int
        The chunk.
    """
    ds = run_summary(sweep, *chunk_range(sweep, index))
    ds.attrs.update(sweep_attributes(sweep))
    return ds


def sweep_attributes(sweep: Sweep, content: str = "summary measures") -> dict:
    """Global attributes of a sweep's datasets: provenance, and the sweep as JSON.

    Parameters
    ----------
    sweep : Sweep
        The sweep.
    content : str
        What the dataset holds, for its title: "summary measures" or "histories".

    Returns
    -------
    dict
        The attributes, ACDD ones included (``flexmech.io.provenance``).
    """
    spec = {
        "parameters": {k: [float(x) for x in v] for k, v in sweep.axes.items()},
        "mechanism": sweep.mechanism,
        "cycles": sweep.cycles,
        "steps_per_cycle": sweep.steps_per_cycle,
        "model": sweep.model,
        "linkage": sweep.linkage,
    }
    # The slider-crank's wording is that of the datasets before the four-bar (their
    # digests, tests/test_workflow.py); a four-bar sweep names its linkage.
    what = "slider-crank" if sweep.linkage == "slider-crank" else "four-bar's"
    base = sweep.mechanism_of({})
    links = "coupler"
    if getattr(base, "rocker_elastic", False):
        links = "coupler and rocker" if base.coupler_elastic else "rocker"
    subject = f"elastic {what} {links}"
    measures = (
        "per case (of each elastic link) the peak and RMS midpoint deflection, the peak "
        "bending stress and where it occurs, the peak joint forces, omega2/omega1 and the "
        "status"
    )
    coupler_masses = sweep.axes.get("n_masses", [base.n_masses])
    if not getattr(base, "rocker_elastic", False) and not any(coupler_masses):
        subject = f"rigid {sweep.linkage}"
        measures = "per case the peak joint forces and the status"
    attrs = {
        **global_attributes(
            f"flexmech sweep {sweep.name!r}: {content} of the {subject}",
            f"The design-space sweep {sweep.name!r} of the {subject} over "
            f"{', '.join(sweep.axes)}, one case per point of their product: {measures} (the "
            "summary); the full histories of the cases the sweep selects (the histories).",
        ),
        "sweep_name": sweep.name,
        "sweep": json.dumps(spec, sort_keys=True),
        "integrator": "rk4",
    }
    if sweep.linkage != "slider-crank":
        attrs["linkage"] = sweep.linkage
    return attrs


def chunk_histories(sweep: Sweep, index: int) -> xr.Dataset | None:
    """Full histories of the chunk's cases that ``sweep.histories`` selects, or None.

    Parameters
    ----------
    sweep : Sweep
        The sweep.
    index : int
        The chunk.

    Returns
    -------
    xarray.Dataset or None
        One case dataset per selected case, stacked on ``case``.
    """
    if not sweep.histories:
        return None
    lo, hi = chunk_range(sweep, index)
    values = sweep.case_values(lo, hi)
    keep = np.ones(hi - lo, bool)
    for k, wanted in sweep.histories.items():
        keep &= np.isin(values[k], np.asarray(wanted, dtype=float))
    settings = Settings(
        cycles=sweep.cycles, model=sweep.model, steps_per_cycle=sweep.steps_per_cycle
    )
    cases = {
        lo + i: sweep.mechanism_of({k: v[i] for k, v in values.items()})
        for i in np.flatnonzero(keep)
    }
    return stacked_cases(cases, settings) if cases else None


def stacked_cases(cases: dict, settings: Settings) -> xr.Dataset:
    """The case datasets (``io.case.case_or_failure``) of several cases, on ``case``.

    Parameters
    ----------
    cases : dict
        Case number -> mechanism.
    settings : Settings
        How each is integrated.

    Returns
    -------
    xarray.Dataset
        Their histories on (case, crank_angle[, station]), labelled; a failed case keeps
        its place with its status.
    """
    parts = [
        case_or_failure(mech, settings)
        .drop_vars(["x", "time"], errors="ignore")
        .expand_dims(case=[k])
        for k, mech in cases.items()
    ]
    return _on_case(parts)


def _on_case(parts) -> xr.Dataset:
    """Datasets of cases (each with its ``case``) as one, labelled: a variable one lacks
    is NaN there, and the first one's attributes stand (xarray's current defaults, given
    as its future ones differ)."""
    return label(
        xr.concat(
            parts,
            dim="case",
            coords="different",
            compat="equals",
            join="outer",
            combine_attrs="override",
        )
    )


def histories(sweep: Sweep) -> xr.Dataset | None:
    """The selected histories of every chunk in one dataset, or None if none is selected."""
    parts = [h for k in range(sweep.n_chunks) if (h := chunk_histories(sweep, k)) is not None]
    if not parts:
        return None
    ds = _on_case(parts)
    ds.attrs.update(sweep_attributes(sweep, "histories"))
    return ds


def write_collected(parts, path) -> Path:
    """Collect the summary parts (files) lazily and stream them to ``path``, with the
    sweep's counted validity warnings (``record_warnings``).

    Each part is read and checked first (``read_dataset``: checksums, units, coordinates),
    one at a time, so that a damaged part is named, not written; the summary is the same,
    byte for byte, every time it is collected from the same parts.

    Parameters
    ----------
    parts : list of str or Path
        The chunk files.
    path : str or Path
        The summary file, written atomically; never one of ``parts``.

    Returns
    -------
    Path
        ``path``.

    Raises
    ------
    DatasetError
        If a part is missing, damaged or not a flexmech dataset, or ``path`` may not be
        written (``flexmech.io.storage.check_output``).
    """
    path = check_output(path, inputs=parts)
    for part in parts:
        read_dataset(part)
    ds = chunks.collect(parts)
    try:
        record_warnings(ds)
        return write_dataset(ds, path, inputs=parts)
    finally:
        ds.close()


#: The geometry axes a design map may take as its vertical axis, the first swept one.
MAP_AXES = ("length_ratio", "rocker_ratio", "ground_ratio", "offset_ratio")


def map_axis(sizes) -> str | None:
    """The vertical axis of a design map: the first of ``MAP_AXES`` with more than one
    value, else the first swept one, or None.

    Parameters
    ----------
    sizes : mapping
        The number of values of each swept axis (a sweep's axes' lengths, a grid's sizes).
    """
    swept = [k for k in MAP_AXES if sizes.get(k, 0) >= 1]
    return next((k for k in swept if sizes[k] > 1), swept[0] if swept else None)


def _band_label(kind, columns: dict) -> str:
    if not kind.turns_fully(**columns):
        return "no full turn"
    if kind is FourBar:
        return grashof_class(
            columns["ground_ratio"], columns["length_ratio"], 1.0, columns["rocker_ratio"]
        )
    return kind.LINKAGE


def geometry_bands(summary: xr.Dataset, name: str, lo: float, hi: float, count: int = 400):
    """Where, along the geometry axis ``name`` of a design map, the linkage changes: its
    crank stops turning fully (a toggle is reached, or it cannot be assembled) or, for
    the four-bar, its Grashof class changes; the other fields at the sweep's first values.

    Parameters
    ----------
    summary : xarray.Dataset
        A sweep's summary (its ``sweep`` attribute names the linkage and the fixed fields).
    name : str
        A geometry axis (``MAP_AXES``).
    lo, hi : float
        The range searched [1]; the boundaries are found on ``count`` points, then to
        rounding by bisection.
    count : int
        Points of the search.

    Returns
    -------
    list of tuple
        The bands in order, each (start, stop, label): label is the Grashof class (four-bar),
        the linkage's name, or ``"no full turn"`` where the crank cannot turn fully.
    """
    spec = json.loads(summary.attrs["sweep"])
    kind = linkage_class(spec["linkage"])
    first = {k: v[0] for k, v in spec["parameters"].items() if k in kind.field_names()}
    base = kind().replace(**{**spec["mechanism"], **first}).as_dict()

    ys = np.linspace(lo, hi, count)
    labels = [_band_label(kind, {**base, name: float(y)}) for y in ys]
    bands, start = [], lo
    for k in range(1, count):
        if labels[k] != labels[k - 1]:
            a, b = ys[k - 1], ys[k]
            for _ in range(60):  # to rounding: the interval halves 60 times from span/count
                mid = 0.5 * (a + b)
                same = _band_label(kind, {**base, name: mid}) == labels[k - 1]
                a, b = (mid, b) if same else (a, mid)
            bands.append((start, 0.5 * (a + b), labels[k - 1]))
            start = 0.5 * (a + b)
    bands.append((start, hi, labels[-1]))
    return bands


def grid(ds: xr.Dataset) -> xr.Dataset:
    """A summary on the sweep's own axes (unstacked), for maps and selections."""
    names = [k for k in SWEEP_PARAMETERS if k in ds.coords and ds[k].dims == ("case",)]
    return ds.set_index(case=names).unstack("case")


def failed(ds: xr.Dataset) -> int:
    """Number of failed cases of a summary."""
    return int((ds["status"] != 0).sum())


def write_failures(ds: xr.Dataset, path) -> int:
    """List the failed cases of a summary as CSV; returns their number.

    Parameters
    ----------
    ds : xarray.Dataset
        A sweep summary (``case`` dimension).
    path : str or Path
        The CSV file.
    """
    names = ["case", *(k for k in SWEEP_PARAMETERS if k in ds.coords)]
    return chunks.write_failures(ds, names, path)
