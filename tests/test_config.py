"""The config schema: its defaults are filled in, as Snakemake fills them, and every key is
documented in config/README.md."""

import copy
import re

import jsonschema
import pytest
import yaml

from flexmech.errors import ParameterError
from flexmech.studies.config import SCHEMA, schema, validate_config

from .test_workflow import REPO, reduced_config

README = REPO / "config" / "README.md"


def keys(node, prefix=""):
    """(dotted path, subschema, required) of every key of ``node``, recursively: the
    properties of every object, a sweep's or a chart's as ``<name>``."""
    for key, sub in node.get("properties", {}).items():
        path = prefix + key
        yield path, sub, key in node.get("required", [])
        yield from keys(sub, path + ".")
    if isinstance(node.get("additionalProperties"), dict):
        yield from keys(node["additionalProperties"], prefix + "<name>.")


def only_required(node, instance):
    """The keys of ``instance`` that ``node`` requires, recursively."""
    out = {}
    for key in node.get("required", []):
        value, sub = instance[key], node["properties"][key]
        out[key] = only_required(sub, value) if "required" in sub else copy.deepcopy(value)
    return out


def minimal_configs():
    """config/config.yaml cut to its required keys; and the same with its sweeps, charts,
    steady state and four-bar study, each cut to its own required keys (and its linkage,
    which says which keys it may have)."""
    full = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    root = schema()
    bare = only_required(root, full)
    items = copy.deepcopy(bare)
    for section in ("sweeps", "stability_charts"):
        item = root["properties"][section]["additionalProperties"]
        items[section] = {
            name: {**only_required(item, spec), **{k: spec[k] for k in ("linkage",) if k in spec}}
            for name, spec in full[section].items()
        }
    for section in ("steady_state", "four_bar"):
        items[section] = only_required(root["properties"][section], full[section])
    return bare, items


def test_the_schema_is_valid_and_linked_from_the_workflow():
    jsonschema.Draft202012Validator.check_schema(schema())
    link = REPO / "workflow" / "schemas" / "config.schema.yaml"
    assert link.is_symlink() and link.resolve() == SCHEMA.resolve()
    assert not (REPO / "src" / "flexmech" / "config.schema.json").exists()


def test_every_default_is_valid_for_its_own_key():
    root = schema()
    for path, sub, required in keys(root):
        if "default" in sub:
            assert not required, f"{path} is required and has a default"
            check = {"$defs": root["$defs"], **sub}
            assert jsonschema.Draft202012Validator(check).is_valid(sub["default"]), path


def test_every_default_is_filled_in():
    root = schema()
    defaults = {path for path, sub, _ in keys(root) if "default" in sub}
    seen = set()

    def check(node, given, filled, prefix):
        for key, sub in node.get("properties", {}).items():
            path = prefix + key
            if "default" in sub and key not in given:
                seen.add(path)
                assert key in filled, path
                if isinstance(sub["default"], dict):
                    assert isinstance(filled[key], dict), path
                else:
                    assert filled[key] == sub["default"], path
            if key in filled and isinstance(filled[key], dict):
                check(sub, given.get(key, {}), filled[key], path + ".")
        item = node.get("additionalProperties")
        if isinstance(item, dict):
            for name, value in filled.items():
                check(item, given.get(name, {}), value, prefix + "<name>.")

    for given in minimal_configs():
        filled = validate_config(copy.deepcopy(given))
        check(root, given, filled, "")
    assert seen == defaults
    bare, _ = minimal_configs()
    filled = validate_config(bare)
    assert filled is bare  # in place, as Snakemake does it
    assert "steady_state" not in filled  # optional: its presence switches the study on
    assert filled["figures"] == [f"fig3_{k:02d}" for k in range(1, 16)]


def test_no_default_object_is_shared():
    _, given = minimal_configs()
    given["sweeps"]["other"] = copy.deepcopy(given["sweeps"]["design"])
    one, two = validate_config(copy.deepcopy(given)), validate_config(copy.deepcopy(given))
    assert one["sweeps"]["design"]["histories"] is not one["sweeps"]["other"]["histories"]
    assert one["sweeps"]["design"]["integration"] is not one["sweeps"]["other"]["integration"]
    assert one["figures"] is not two["figures"]
    one["figures"].clear()
    one["sweeps"]["design"]["histories"]["omega2"] = [1.0]
    three = validate_config(copy.deepcopy(given))
    assert three == two and len(three["figures"]) == 15
    assert three["sweeps"]["other"]["histories"] == {}


def test_filled_as_snakemake_fills_it():
    from snakemake.utils import validate

    for given in [*minimal_configs(), reduced_config()]:
        ours = validate_config(copy.deepcopy(given))
        theirs = copy.deepcopy(given)
        validate(theirs, str(REPO / "workflow" / "schemas" / "config.schema.yaml"))
        assert theirs == ours


def readme_rows():
    """{dotted key: (type, default, unit, meaning)} of the key tables of config/README.md."""
    rows = {}
    for line in README.read_text().splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        match = re.fullmatch(r"`([^`]+)`", cells[0]) if line.startswith("|") else None
        if match and len(cells) == 5:
            assert match[1] not in rows, f"{match[1]} is listed twice"
            rows[match[1]] = cells[1:]
    return rows


def test_every_key_is_documented_with_its_default():
    rows = readme_rows()
    root = schema()
    documented = set(rows)
    for path, sub, required in keys(root):
        assert path in rows, f"config key {path} is not in config/README.md"
        default = rows[path][1]
        if required:
            assert default == "required", path
        elif "default" in sub:
            assert re.fullmatch(r"`[^`]*`", default), path
            assert yaml.safe_load(default.strip("`")) == sub["default"], path
        else:
            assert default == "—", path
        assert rows[path][3], f"{path} has no meaning in config/README.md"
        documented.discard(path)
    assert not documented, f"config/README.md lists keys the schema lacks: {documented}"
    text = README.read_text()
    for word in ("linspace", "logspace", "--configfile", "--config", ".test/config/config.yaml"):
        assert word in text


def test_every_key_has_a_description():
    for path, sub, _ in keys(schema()):
        assert sub.get("description"), path


@pytest.mark.parametrize(
    "change, key",
    [
        (lambda c: c["mechanism"].update(L3=0.0), "mechanism.L3"),
        (lambda c: c["integration"].update(rho_inf=2.0), "integration.rho_inf"),
        (lambda c: c.update(sweeps=5), "sweeps"),
        (lambda c: c["sweeps"]["design"].update(cases_per_job=0), "sweeps.design.cases_per_job"),
        (lambda c: c["sweeps"]["design"].update(map="yes"), "sweeps.design.map"),
        (
            lambda c: c["stability_charts"]["speed"].update(axial_load=[0.1]),
            "stability_charts.speed",
        ),
        (lambda c: c["stability_charts"]["speed"].update(n_masses=0), "stability_charts.speed"),
        (lambda c: c["steady_state"].pop("damping_ratio"), "steady_state"),
        (lambda c: c.update(validation={"grid": {"n_masses": [5]}}), "validation.grid"),
        (lambda c: c.update(figure_n_masses=7), "figure_n_masses"),
        # The elastic rocker's step limit (n4 = 3, L4/L3 = 0.6 the stiffest: 262 steps).
        (
            lambda c: c["sweeps"]["four_bar_elastic"].update(integration={"steps_per_cycle": 200}),
            "sweeps.four_bar_elastic.integration.steps_per_cycle",
        ),
        (
            lambda c: c["stability_charts"]["four_bar_elastic"].update(rocker_inertia_ratio=0.2),
            "stability_charts.four_bar_elastic",
        ),
    ],
)
def test_a_bad_value_names_its_key_in_one_line(change, key):
    config = reduced_config()
    change(config)
    with pytest.raises(ParameterError) as info:
        validate_config(config)
    message = str(info.value)
    assert "\n" not in message and message.startswith(f"config key {key}"), message


def test_the_reduced_config_validates():
    config = validate_config(reduced_config())
    assert config["sweeps"]["design"]["stability"] is False
    assert reduced_config() is not reduced_config()


def test_the_workflow_pins_openblas_kernels_only_where_they_run(tmp_path, monkeypatch):
    # The digests of tests/test_workflow.py were taken with the Haswell kernels; on an
    # AVX-512 machine OpenBLAS's own choice changed the stability, steady-state and
    # validation datasets in their last bits (seen 2026-12-16, 4 of 6 digests).
    import platform

    from flexmech.rules import blas_environment

    with_avx2, without = tmp_path / "avx2", tmp_path / "sse"
    with_avx2.write_text("flags\t\t: fpu sse2 fma avx2 avx512f\n")
    without.write_text("flags\t\t: fpu sse2\n")
    monkeypatch.setattr(platform, "machine", lambda: "x86_64")
    assert blas_environment(with_avx2) == {"OPENBLAS_CORETYPE": "Haswell"}
    assert blas_environment(without) == {}
    assert blas_environment(tmp_path / "missing") == {}
    monkeypatch.setattr(platform, "machine", lambda: "aarch64")
    assert blas_environment(with_avx2) == {}
