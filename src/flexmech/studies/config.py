"""The workflow config: read, checked against the schema (which fills in every default),
and checked by the typed objects for what a schema cannot say.

The schema is ``flexmech/config.schema.yaml`` (``workflow/schemas/`` links to it); every
key, its default and its meaning are listed in ``config/README.md``.
"""

from __future__ import annotations

import copy
from pathlib import Path

import yaml

from ..errors import ParameterError
from ..model.mechanism import Mechanism
from ..solve.settings import Settings, resolve_steps

SCHEMA = Path(__file__).resolve().parents[1] / "config.schema.yaml"


def schema() -> dict:
    """The config schema as a mapping (a fresh one each call)."""
    return yaml.safe_load(SCHEMA.read_text())


def _filling_validator():
    """Draft202012Validator extended to fill in defaults (the jsonschema FAQ's recipe, as
    ``snakemake.utils.validate`` does it), each default a copy of its own."""
    import jsonschema

    base = jsonschema.Draft202012Validator
    properties = base.VALIDATORS["properties"]

    def fill_then_check(validator, props, instance, subschema):
        """Set the missing keys of an object to copies of their defaults, then validate it."""
        if validator.is_type(instance, "object"):
            for key, sub in props.items():
                if "default" in sub and key not in instance:
                    instance[key] = copy.deepcopy(sub["default"])
        yield from properties(validator, props, instance, subschema)

    return jsonschema.validators.extend(base, {"properties": fill_then_check})


def _check(key, make):
    try:
        return make()
    except ParameterError as exc:
        raise ParameterError(f"config key {key}: {exc}") from None


def validate_config(config: dict) -> dict:
    """Check ``config`` and fill in the schema's defaults; a ParameterError names the first
    bad key and what is allowed.

    Parameters
    ----------
    config : dict
        The parsed config; the keys it leaves out are set to their defaults, in place.

    Returns
    -------
    dict
        ``config`` itself, with every default filled in.
    """
    errors = sorted(_filling_validator()(schema()).iter_errors(config), key=lambda e: list(e.path))
    if errors:
        err = errors[0]
        where = ".".join(str(p) for p in err.absolute_path) or "(top level)"
        raise ParameterError(f"config key {where}: {err.message}")
    # Finite values and the step limits, so that every error is found before anything runs.
    s = _check("integration", lambda: Settings(**config["integration"]))
    grid = config["grid"]
    _check("mechanism", lambda: Mechanism(**config["mechanism"]))
    for key, values in grid.items():
        for value in values:
            _check(f"grid.{key}", lambda: Mechanism(**{**config["mechanism"], key: value}))
    # The finest step the grid needs: most masses at the lowest speed (in steps per turn).
    worst = Mechanism(
        **config["mechanism"], omega2=min(grid["omega2"]), n_masses=max(grid["n_masses"])
    )
    _check("integration.steps_per_cycle", lambda: resolve_steps(worst, s))
    figure_n = config["figure_n_masses"]
    if figure_n not in grid["n_masses"]:
        raise ParameterError(
            f"config key figure_n_masses: {figure_n} is not in grid.n_masses {grid['n_masses']}"
        )
    return config


def load_config(path) -> dict:
    """Read and check a config file; a ParameterError in one line if it cannot be used."""
    path = Path(path)
    try:
        config = yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError) as exc:
        raise ParameterError(
            f"cannot read config {path}: {exc.__class__.__name__}: {exc}".splitlines()[0]
        ) from None
    if not isinstance(config, dict):
        raise ParameterError(f"config {path}: not a mapping of keys to values")
    return validate_config(config)
