"""How far the lumped models are from the true beam: both against finite elements.

For each case of the validation grid the midpoint deflection of the Exudyn beam
(``flexmech.verification.fe``: ANCF cables, geometrically exact, converged) is set beside
the n -> infinity limits (Richardson on two n, order 2) of the thesis model
(``model="nonlinear"``) and of the foreshortening model, with the RMS and the largest
difference over the last revolution, relative to the FE peak there. One workflow job per
crank speed; Exudyn is the optional extra ``fe`` (``validation.fe.enabled: false``
switches the comparison off).
"""

from __future__ import annotations

import itertools

import numpy as np
import xarray as xr

from ..io.provenance import global_attributes
from ..io.variables import label
from ..model.mechanism import Mechanism
from ..solve.drivers import midpoint, run_case
from ..solve.settings import Settings
from ..verification import fe
from .config import validation_grid

#: The lumped models compared, by the prefix of their variables.
MODELS = {"thesis": "nonlinear", "foreshortening": "foreshortening"}
#: The two numbers of masses of each Richardson limit.
N_PAIR = (31, 63)
KEYS = ("omega2", "mass_ratio", "length_ratio")


def limit_history(case: Mechanism, model: str, ns=N_PAIR) -> np.ndarray:
    """Midpoint deflection of the lumped ``model``'s Richardson limit n -> infinity [m].

    Parameters
    ----------
    case : Mechanism
        The case; its ``n_masses`` is replaced by each of ``ns``.
    model : str
        A model of ``flexmech.Settings``.
    ns : tuple of int
        Two numbers of masses; the error is of order 2 in 1/(n - 1/2).

    Returns
    -------
    ndarray, shape (721,)
        The limit over two revolutions, one sample per degree.
    """
    coarse, fine = (
        midpoint(run_case(case.replace(n_masses=n), Settings(model=model)).V) for n in ns
    )
    ratio = (ns[1] - 0.5) / (ns[0] - 0.5)
    return fine + (fine - coarse) / (ratio**2 - 1.0)


def comparison(mech: Mechanism, grid: dict, n_elements: int, steps_per_cycle: int) -> xr.Dataset:
    """FE and the lumped models' limits on every case of ``grid``, and their differences.

    Parameters
    ----------
    mech : Mechanism
        The fixed mechanism fields.
    grid : dict
        Lists of omega2 [rad/s], mass_ratio and length_ratio [1]: every combination.
    n_elements : int
        ANCF elements of the FE coupler (even).
    steps_per_cycle : int
        FE steps per revolution (a multiple of 360).

    Returns
    -------
    xarray.Dataset
        The histories over two revolutions [m]; per case and model the RMS and the largest
        difference to FE over the second revolution, and the difference of the peaks,
        each relative to the FE peak over the second revolution.
    """
    shape = [len(grid[k]) for k in KEYS]
    theta = np.arange(0, 721, 1.0)
    last = theta >= 360.0
    hist = {name: np.empty((*shape, theta.size)) for name in ("fe", *MODELS)}
    measures = {
        f"{name}_fe_{what}": np.empty(shape) for name in MODELS for what in ("rms", "max", "peak")
    }
    for idx in itertools.product(*(range(s) for s in shape)):
        case = mech.replace(**{k: grid[k][i] for k, i in zip(KEYS, idx)})
        hist["fe"][idx] = fe.fe_midpoint(
            case, n_elements=n_elements, steps_per_cycle=steps_per_cycle
        )[1]
        reference = hist["fe"][idx][last]
        peak = np.abs(reference).max()
        for name, model in MODELS.items():
            hist[name][idx] = limit_history(case, model)
            diff = hist[name][idx][last] - reference
            measures[f"{name}_fe_rms"][idx] = np.sqrt(np.mean(diff**2)) / peak
            measures[f"{name}_fe_max"][idx] = np.abs(diff).max() / peak
            measures[f"{name}_fe_peak"][idx] = np.abs(hist[name][idx][last]).max() / peak - 1.0
    dims = (*KEYS, "crank_angle")
    ds = xr.Dataset(
        {f"{name}_midpoint_deflection": (dims, h) for name, h in hist.items()}
        | {name: (KEYS, values) for name, values in measures.items()},
        coords={k: np.asarray(grid[k], float) for k in KEYS}
        | {
            "crank_angle": theta,
            "fe_elements": np.int32(n_elements),
            "fe_steps_per_cycle": np.int32(steps_per_cycle),
        },
        attrs=global_attributes(
            "flexmech validation: the lumped models against finite elements",
            "The midpoint deflection of the coupler as a geometrically exact finite-element "
            "beam (Exudyn, ANCF cable elements) against the n -> infinity limits of the "
            "thesis model and of the foreshortening model, with the RMS, largest and peak "
            "differences over the second revolution relative to the FE peak.",
        ),
    )
    return label(ds)


def part(config: dict, index: int) -> xr.Dataset:
    """The comparison at the ``index``-th crank speed of the validation grid.

    Parameters
    ----------
    config : dict
        The validated config (``validation.fe`` gives the FE resolution).
    index : int
        The crank speed.
    """
    base = validation_grid(config)
    spec = config["validation"]["fe"]
    return comparison(
        Mechanism(**config["mechanism"]),
        {**base, "omega2": [base["omega2"][index]]},
        spec["n_elements"],
        spec["steps_per_cycle"],
    )


def finish(parts: list[xr.Dataset]) -> xr.Dataset:
    """Merge the parts (one per crank speed) into one labelled dataset."""
    attrs = parts[0].attrs
    ds = label(xr.merge([p.drop_attrs() for p in parts], compat="no_conflicts", join="outer"))
    ds.attrs.update(attrs)
    return ds


def table(ds: xr.Dataset) -> str:
    """One CSV row per case: the RMS, largest and peak differences of each model [%]."""
    measures = [f"{m}_fe_{w}" for m in MODELS for w in ("rms", "max", "peak")]
    rows = [",".join([*KEYS, *(f"{name}_percent" for name in measures)])]
    for idx in itertools.product(*(range(ds.sizes[k]) for k in KEYS)):
        at = dict(zip(KEYS, idx))
        values = [f"{float(ds[k][i]):g}" for k, i in at.items()]
        values += [f"{100 * float(ds[name].isel(at)):.3f}" for name in measures]
        rows.append(",".join(values))
    return "\n".join(rows) + "\n"
