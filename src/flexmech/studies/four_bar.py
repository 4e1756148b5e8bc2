"""The workflow's four-bar study: the mechanism of config key ``four_bar``, and the
midpoint deflection of its coupler (and of its rocker, when elastic) from rest at a few
crank speeds.

Its design map and stability chart are a sweep and a chart of the config like any other
(``sweeps.<name>.linkage: four-bar``, ``stability_charts.<name>.linkage: four-bar``); this
module holds only what is the study's own: the one mechanism that is drawn, and its
histories, one case per speed (``sweep.stacked_cases``, as a sweep's histories are).
"""

from __future__ import annotations

import xarray as xr

from ..io.provenance import global_attributes
from ..model.four_bar import FourBar
from ..solve.settings import Settings
from .axes import axis
from .sweep import stacked_cases

#: The keys of config ``four_bar`` that are the four-bar's fields.
MECHANISM_KEYS = (
    "length_ratio",
    "ground_ratio",
    "rocker_ratio",
    "rocker_inertia_ratio",
    "mass_ratio",
    "branch",
    "rocker_n_masses",
)


def study_mechanism(config: dict) -> FourBar:
    """The study's four-bar at its first speed: the section and material of ``mechanism``
    (the rocker's too, when elastic), the four-bar's fields and n of ``four_bar``.

    Parameters
    ----------
    config : dict
        A validated config (``studies.config.validate_config``) with a ``four_bar`` key.

    Raises
    ------
    ParameterError
        In one line, if the four-bar cannot be assembled or its crank cannot turn fully.
    """
    spec = config["four_bar"]
    fields = {k: spec[k] for k in MECHANISM_KEYS}
    first = float(axis("omega2", spec["speeds"])[0])
    return FourBar(**config["mechanism"], **fields, n_masses=spec["n_masses"], omega2=first)


def study_speeds(config: dict) -> list[float]:
    """The study's crank speeds [rad/s], each checked (``axes.axis``)."""
    return [float(w) for w in axis("omega2", config["four_bar"]["speeds"])]


def check_study(config: dict) -> None:
    """Refuse a study that cannot run, in one line: its four-bar, its speeds, its revolutions.

    Parameters
    ----------
    config : dict
        A validated config with a ``four_bar`` key.
    """
    mech = study_mechanism(config)
    for w in study_speeds(config):
        mech.replace(omega2=w)
    Settings(cycles=config["four_bar"]["cycles"])


def study_histories(config: dict) -> xr.Dataset:
    """The study's histories: one case per speed, from rest, ``cycles`` revolutions.

    Parameters
    ----------
    config : dict
        A validated config with a ``four_bar`` key.

    Returns
    -------
    xarray.Dataset
        The case datasets of ``flexmech.io.case`` stacked on ``case`` (omega2 its
        coordinate): the coupler's variables, and the rocker's when it is elastic.
    """
    mech = study_mechanism(config)
    cases = {k: mech.replace(omega2=w) for k, w in enumerate(study_speeds(config))}
    ds = stacked_cases(cases, Settings(cycles=config["four_bar"]["cycles"]))
    rocker = "an elastic rocker" if mech.rocker_elastic else "a rigid rocker"
    ds.attrs.update(
        global_attributes(
            f"flexmech four-bar study: the elastic coupler's midpoint deflection with {rocker}",
            "The four-bar study of the flexmech workflow: one four-bar (an elastic coupler, "
            f"{rocker}) from rest at each of a few crank speeds, over crank angle: every "
            "variable of a case dataset, stacked on case.",
        )
    )
    ds.attrs["linkage"] = "four-bar"
    return ds
