"""The workflow's four-bar study: the mechanism of config key ``four_bar``, and its
coupler's midpoint deflection from rest at a few crank speeds.

Its design map and stability chart are a sweep and a chart of the config like any other
(``sweeps.<name>.linkage: four-bar``, ``stability_charts.<name>.linkage: four-bar``); this
module holds only what is the study's own: the one mechanism that is drawn, and its
histories, which are the histories of a small sweep over the speeds (so that they are
run, labelled and archived as every sweep's are).
"""

from __future__ import annotations

import xarray as xr

from ..model.four_bar import FourBar
from .axes import axis
from .sweep import Sweep, histories

#: The keys of config ``four_bar`` that are the four-bar's fields.
MECHANISM_KEYS = (
    "length_ratio",
    "ground_ratio",
    "rocker_ratio",
    "rocker_inertia_ratio",
    "mass_ratio",
    "branch",
)


def _fields(config: dict) -> dict:
    spec = config["four_bar"]
    return {**config["mechanism"], **{k: spec[k] for k in MECHANISM_KEYS}}


def study_mechanism(config: dict) -> FourBar:
    """The study's four-bar at its first speed: the section and material of ``mechanism``,
    the four-bar's fields and n of ``four_bar``.

    Parameters
    ----------
    config : dict
        A validated config (``studies.config.validate_config``) with a ``four_bar`` key.
    """
    spec = config["four_bar"]
    first = float(axis("omega2", spec["speeds"])[0])
    return FourBar(**_fields(config), n_masses=spec["n_masses"], omega2=first)


def study_sweep(config: dict) -> Sweep:
    """The study's histories as a sweep over its speeds, every case kept.

    Parameters
    ----------
    config : dict
        A validated config with a ``four_bar`` key.

    Raises
    ------
    ParameterError
        In one line, if the four-bar cannot be assembled or its crank cannot turn fully, or
        a speed is not allowed.
    """
    spec = config["four_bar"]
    speeds = [float(w) for w in axis("omega2", spec["speeds"])]
    return Sweep(
        name="four_bar",
        axes={"omega2": speeds, "n_masses": [spec["n_masses"]]},
        mechanism=_fields(config),
        cycles=spec["cycles"],
        histories={"omega2": speeds},
        linkage="four-bar",
    )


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
        coordinate), with the sweep's attributes.
    """
    return histories(study_sweep(config))
