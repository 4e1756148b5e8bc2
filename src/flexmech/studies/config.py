"""The workflow config: read, checked against the schema (which fills in every default),
and checked by the typed objects for what a schema cannot say.

The schema is ``flexmech/config.schema.yaml`` (``workflow/schemas/`` links to it); every
key, its default and its meaning are listed in ``config/README.md``.
"""

from __future__ import annotations

import copy
import importlib.util
import math
from pathlib import Path

import jsonschema
import yaml

from ..errors import ParameterError
from ..model.mechanism import Mechanism
from ..solve.settings import Settings, resolve_steps, rk4_step_limit

# Every section is checked with the objects it becomes, from the shared modules and the
# sweep (which, like the other studies, takes the validated config as a dict).
from .axes import axis, chart_points
from .figures import check_figures
from .four_bar import check_study
from .sweep import MAP_AXES, Sweep, map_axis

SCHEMA = Path(__file__).resolve().parents[1] / "config.schema.yaml"


def schema() -> dict:
    """The config schema as a mapping (a fresh one each call)."""
    return yaml.safe_load(SCHEMA.read_text())


def _integer(sub) -> bool:
    kind = sub.get("type") if isinstance(sub, dict) else None
    return kind == "integer" or (isinstance(kind, list) and "integer" in kind)


def _whole(value):
    """A whole float as the int it is (9.0 -> 9): the one rule for counts, as in the API."""
    return int(value) if isinstance(value, float) and value.is_integer() else value


def _filling_validator():
    """Draft202012Validator extended to fill in defaults (the jsonschema FAQ's recipe, as
    ``snakemake.utils.validate`` does it), each default a copy of its own; a whole number
    given as a float where the schema wants an integer (``cases_per_job: 9.0``, which the
    schema accepts) becomes that int, in place."""
    base = jsonschema.Draft202012Validator
    properties = base.VALIDATORS["properties"]
    items = base.VALIDATORS["items"]
    prefix_items = base.VALIDATORS["prefixItems"]

    def fill_then_check(validator, props, instance, subschema):
        """Set the missing keys of an object to copies of their defaults, then validate it."""
        if validator.is_type(instance, "object"):
            for key, sub in props.items():
                if "default" in sub and key not in instance:
                    instance[key] = copy.deepcopy(sub["default"])
                if key in instance and _integer(sub):
                    instance[key] = _whole(instance[key])
        yield from properties(validator, props, instance, subschema)

    def whole_items(validator, sub, instance, subschema):
        """Whole floats of an array of integers as ints, then validate it."""
        if validator.is_type(instance, "array") and _integer(sub):
            instance[:] = [_whole(v) for v in instance]
        yield from items(validator, sub, instance, subschema)

    def whole_prefix_items(validator, subs, instance, subschema):
        """Whole floats at the integer places of a [start, stop, count] as ints."""
        if validator.is_type(instance, "array"):
            for i, sub in enumerate(subs[: len(instance)]):
                if _integer(sub):
                    instance[i] = _whole(instance[i])
        yield from prefix_items(validator, subs, instance, subschema)

    return jsonschema.validators.extend(
        base,
        {"properties": fill_then_check, "items": whole_items, "prefixItems": whole_prefix_items},
    )


def _check(key, make):
    try:
        return make()
    except ParameterError as exc:
        raise ParameterError(f"config key {key}: {exc}") from None


def validation_grid(config: dict) -> dict:
    """The cases of the validation report's Galerkin comparison.

    Parameters
    ----------
    config : dict
        A validated workflow config.

    Returns
    -------
    dict
        ``omega2`` [rad/s], ``mass_ratio`` and ``length_ratio`` [1], each a list: those of
        ``validation.grid``, and for a key it leaves out (or when it is absent) those of
        ``grid``.
    """
    # No schema default for validation.grid: absent, it is the Chapter 3 grid.
    merged = {**config["grid"], **config["validation"].get("grid", {})}
    return {k: merged[k] for k in ("omega2", "mass_ratio", "length_ratio")}


def _check_sweep(config: dict, name: str) -> None:
    sweep = _check(f"sweeps.{name}", lambda: Sweep.from_config(config, name))
    spec = config["sweeps"][name]
    sizes = {k: len(v) for k, v in sweep.axes.items()}
    if spec["map"] and ("omega2" not in sweep.axes or map_axis(sizes) is None):
        raise ParameterError(
            f"config key sweeps.{name}.map: true is not allowed without an omega2 axis and one "
            f"of {', '.join(MAP_AXES)}: a design map is drawn over omega2 and the first of "
            "them that has two values or more (one column per mass_ratio)"
        )
    if sweep.steps_per_cycle is not None:
        # The RK4 step limit is 2 sqrt 2 over the highest lumped frequency, which grows with
        # n, E and h and falls with rho and L3 (b cancels), an elastic rocker's with 1/L4^2:
        # the worst case is one mechanism.
        extreme = {"n_masses": max, "E": max, "h": max, "rho": min, "L3": min, "omega2": min}
        extreme["rocker_ratio"] = min
        worst = sweep.mechanism_of(
            {k: pick(sweep.axes[k]) for k, pick in extreme.items() if k in sweep.axes}
        )
        need = math.ceil(2 * math.pi / (worst.omega2 * rk4_step_limit(worst)))
        if sweep.steps_per_cycle < need:
            raise ParameterError(
                f"config key sweeps.{name}.integration.steps_per_cycle: "
                f"{sweep.steps_per_cycle} steps per revolution put the step above the RK4 "
                f"stability limit for some cases (n_masses = {worst.n_masses}, omega2 = "
                f"{worst.omega2:g}): use at least {need}"
            )


def _check_steady_state(config: dict) -> None:
    spec = config["steady_state"]
    key = "steady_state"
    base = _check(
        key,
        lambda: Mechanism(**config["mechanism"], n_masses=spec["n_masses"]).with_damping_ratio(
            spec["damping_ratio"]
        ),
    )
    speeds = _check(f"{key}.peak_speeds", lambda: axis("omega2", spec["peak_speeds"]))
    for w in speeds:
        _check(f"{key}.peak_speeds", lambda: base.replace(omega2=float(w)))


def validate_config(config: dict) -> dict:
    """Check ``config`` and fill in the schema's defaults; a ParameterError names the first
    bad key and what is allowed.

    Every section is checked with the typed objects it becomes, so that a config that
    would fail in a job fails here, before anything runs: the mechanism, the integration
    and its step limit, the grid and the cases the figures draw, each sweep
    (``Sweep.from_config``: its axes, histories and map), each stability chart's
    mechanisms, the steady state's and the validation grid's. A whole number given as a
    float (``9.0``) where an integer is wanted is taken as that int (in place).

    Parameters
    ----------
    config : dict
        The parsed config; the keys it leaves out are set to their defaults, in place.

    Returns
    -------
    dict
        ``config`` itself, with every default filled in.

    Raises
    ------
    ParameterError
        In one line, naming the first bad key (``config key <key>: ...``).
    """
    if not isinstance(config, dict):
        raise ParameterError(
            f"config key (top level): {type(config).__name__} is not allowed: the config must "
            "be a mapping of keys to values"
        )
    errors = sorted(_filling_validator()(schema()).iter_errors(config), key=lambda e: list(e.path))
    if errors:
        err = errors[0]
        where = ".".join(str(p) for p in err.absolute_path) or "(top level)"
        message = err.message
        if err.validator == "oneOf" and err.absolute_path:
            # An axis of none of its forms: axes.axis says what is wrong with it.
            try:
                axis(str(err.absolute_path[-1]), err.instance)
            except ParameterError as exc:
                message = str(exc)
        raise ParameterError(f"config key {where}: {message}".splitlines()[0])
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
    check_figures(config)
    for name in config["sweeps"]:
        _check_sweep(config, name)
    for name, spec in config["stability_charts"].items():
        _check(f"stability_charts.{name}", lambda: chart_points(spec, config["mechanism"]))
    if "steady_state" in config:
        _check_steady_state(config)
    if "four_bar" in config:
        _check("four_bar", lambda: check_study(config))
    if config["validation"]["enabled"]:
        cases = validation_grid(config)
        for key, values in cases.items():
            for value in values:
                _check(
                    f"validation.grid.{key}",
                    lambda: Mechanism(**{**config["mechanism"], key: value}),
                )
        if config["validation"]["fe"]["enabled"] and importlib.util.find_spec("exudyn") is None:
            raise ParameterError(
                "config key validation.fe.enabled: true needs the Python package exudyn "
                "(pip install 'flexmech[fe]'); set it to false to leave the FE comparison out"
            )
    return config


def load_config(path) -> dict:
    """Read and check a config file; a ParameterError in one line if it cannot be used."""
    path = Path(path)
    try:
        config = yaml.safe_load(path.read_text())
    except (OSError, UnicodeDecodeError, yaml.YAMLError) as exc:
        raise ParameterError(
            f"cannot read config {path}: {exc.__class__.__name__}: {exc}".splitlines()[0]
        ) from None
    if not isinstance(config, dict):
        raise ParameterError(f"config {path}: not a mapping of keys to values")
    return validate_config(config)
