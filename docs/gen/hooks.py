"""mkdocs hooks of the flexmech site: the generated pages and the generated figures.

- ``cli.md``: the help of the ``flexmech`` command and of each subcommand, from
  ``flexmech.cli.build_parser()`` (written nowhere else);
- ``api/*.md``: one page per layer, a mkdocstrings ``:::`` block per module, found by
  walking ``src/flexmech/`` (a new module appears without an edit here);
- ``examples.md``: each ``examples/*.py`` with its summary, its figures, what it printed
  and its source;
- the PNG files of ``build/docs-assets/`` (made by ``docs/gen/build_assets.py``) become
  ``assets/...`` of the site, so that a page links ``assets/figures/validation.png``.

A missing figure is a broken link, and an example not yet run a warning: either fails
``mkdocs build --strict``.
"""

from __future__ import annotations

import argparse
import ast
import logging
import os
import re
from pathlib import Path

from mkdocs.structure.files import File, Files

log = logging.getLogger("mkdocs.hooks.flexmech")

ROOT = Path(__file__).resolve().parents[2]
SRC = ROOT / "src"
ASSETS = ROOT / "build" / "docs-assets"
EXAMPLES = ROOT / "examples"

#: Width of the generated help (argparse reads COLUMNS), so the page does not depend on
#: the terminal that builds it.
HELP_COLUMNS = "100"

#: The API pages: page, title, the packages or modules it documents, and a line of intro.
API_PAGES = (
    ("api/core.md", "flexmech.core", ["flexmech.core"], "The numba kernels (the lowest layer)."),
    ("api/model.md", "flexmech.model", ["flexmech.model"], "Validated parameters, the beam."),
    ("api/solve.md", "flexmech.solve", ["flexmech.solve"], "Settings, drivers, batches."),
    ("api/io.md", "flexmech.io", ["flexmech.io"], "Variables, datasets, files, provenance."),
    ("api/studies.md", "flexmech.studies", ["flexmech.studies"], "Grids, sweeps, charts."),
    (
        "api/verification.md",
        "flexmech.verification",
        ["flexmech.verification"],
        "Independent reference models.",
    ),
    ("api/plots.md", "flexmech.plots", ["flexmech.plots"], "Figures, each of a dataset."),
    (
        "api/faces.md",
        "flexmech.cli, flexmech.rules, flexmech.errors",
        ["flexmech.cli", "flexmech.rules", "flexmech.errors"],
        "The command line, what the workflow scripts share, the exceptions.",
    ),
)


# --- the CLI reference ---------------------------------------------------------------------


def cli_helps() -> list[tuple[str, str]]:
    """(prog, help text) of the ``flexmech`` parser, then of each subcommand in order."""
    from flexmech.cli import build_parser

    before = os.environ.get("COLUMNS")
    os.environ["COLUMNS"] = HELP_COLUMNS
    try:
        parser = build_parser()
        helps = [(parser.prog, parser.format_help())]
        for action in parser._actions:
            if isinstance(action, argparse._SubParsersAction):
                helps += [(sub.prog, sub.format_help()) for sub in action.choices.values()]
    finally:
        if before is None:
            del os.environ["COLUMNS"]
        else:
            os.environ["COLUMNS"] = before
    return helps


def fence(text: str, lang: str = "text", title: str | None = None) -> str:
    """A fenced code block longer than any run of backticks in the text."""
    ticks = "`" * max(3, 1 + max((len(m) for m in re.findall(r"`+", text)), default=0))
    head = f'{ticks}{lang} title="{title}"' if title else f"{ticks}{lang}"
    return f"{head}\n{text.rstrip()}\n{ticks}\n"


def cli_page() -> str:
    """The CLI reference: the help of every parser, as ``--help`` prints it."""
    helps = cli_helps()
    top_prog, top_help = helps[0]
    lines = [
        "# CLI reference",
        "",
        "The `flexmech` command (installed into `.venv/bin/` by `make venv`). This page is "
        "generated when the site is built, from `flexmech.cli.build_parser()`: it is what "
        "`flexmech --help` and `flexmech COMMAND --help` print. Errors are one line, exit "
        "status 2. Examples of each command are on the [home page](index.md) and under "
        "[Sweeps and cluster runs](sweeps.md).",
        "",
        f"## {top_prog}",
        "",
        fence(top_help),
    ]
    for prog, text in helps[1:]:
        lines += [f"## {prog}", "", fence(text)]
    return "\n".join(lines)


# --- the API reference ---------------------------------------------------------------------


def modules_of(name: str) -> list[tuple[str, bool]]:
    """(dotted name, is a package) of a module or package and everything under it.

    Private modules (a leading underscore) are left out; a package comes before its
    modules, each level in alphabetical order.
    """
    path = SRC.joinpath(*name.split("."))
    if not path.is_dir():
        return [(name, False)]
    out = [(name, True)]
    for child in sorted(path.iterdir()):
        if child.name.startswith("_"):
            continue
        if child.is_dir() and (child / "__init__.py").is_file():
            out += modules_of(f"{name}.{child.name}")
        elif child.suffix == ".py":
            out.append((f"{name}.{child.stem}", False))
    return out


def api_page(title: str, names: list[str], intro: str) -> str:
    """A layer's page: each package's docstring, then every module with its members."""
    lines = [f"# {title}", "", intro, ""]
    for top in names:
        for name, package in modules_of(top):
            lines.append(f"::: {name}")
            if package:  # its docstring; the modules follow, each with its members
                lines += ["    options:", "      members: false"]
            lines.append("")
    return "\n".join(lines)


def public_api_page() -> str:
    """The public API: what ``import flexmech`` gives."""
    return "\n".join(
        [
            "# Public API",
            "",
            "What `import flexmech` gives: `simulate`, `Mechanism`, `Settings`, the errors, the "
            "warning category and `__version__`. Everything below it is reached by its module "
            "(see [Architecture](../architecture.md) and the pages of each layer).",
            "",
            "::: flexmech",
            "    options:",
            "      show_root_heading: false",
            "      show_root_toc_entry: false",
            "",
        ]
    )


# --- the examples --------------------------------------------------------------------------


def example_scripts() -> list[Path]:
    """examples/*.py, in the order examples/README.md first names them (then by name)."""
    scripts = sorted(EXAMPLES.glob("*.py")) if EXAMPLES.is_dir() else []
    readme = EXAMPLES / "README.md"
    text = readme.read_text(encoding="utf-8") if readme.is_file() else ""

    def key(script: Path) -> tuple[int, str]:
        where = text.find(script.name)
        return (where if where >= 0 else len(text) + 1, script.name)

    return sorted(scripts, key=key)


def summary_of(source: str) -> str:
    """The first paragraph of a script's docstring, on one line."""
    try:
        doc = ast.get_docstring(ast.parse(source)) or ""
    except SyntaxError:
        doc = ""
    return " ".join(doc.strip().split("\n\n")[0].split())


def examples_page() -> str:
    """Each example: summary, figures (from build/docs-assets/examples), output, source."""
    lines = [
        "# Examples",
        "",
        "The scripts under `examples/`, each run with `.venv/bin/python examples/NAME.py` "
        "(writing into `examples/output/`, or the folder given by `FLEXMECH_EXAMPLES_OUT`). "
        "The figures and output below were made when this site was built, by running each "
        "script in its quick mode (`FLEXMECH_EXAMPLES_QUICK=1`: fewer lumped masses or "
        "points, so they differ a little from a full run). `tests/test_examples.py` runs "
        "them too and checks what they print.",
        "",
    ]
    scripts = example_scripts()
    if not scripts:
        lines += ['!!! note "No examples yet"', "", "    `examples/` is empty or missing.", ""]
        return "\n".join(lines)
    for script in scripts:
        source = script.read_text(encoding="utf-8")
        out = ASSETS / "examples" / script.stem
        lines += [f"## {script.name}", "", summary_of(source), ""]
        if not (out / ".stamp").is_file():
            log.warning(
                "examples/%s has not been run for the site: run .venv/bin/python "
                "docs/gen/build_assets.py (make docs does)",
                script.name,
            )
        else:
            pngs = sorted(out.glob("*.png"))
            for png in pngs:
                uri = f"assets/examples/{script.stem}/{png.name}"
                lines += [f"![{png.name}, made by {script.name}]({uri})", ""]
            if not pngs:
                lines += ["It draws no figure.", ""]
            # The build's folder reads as the default one, examples/output (no local path).
            printed = (out / "stdout.txt").read_text(encoding="utf-8")
            printed = printed.replace(str(out), "examples/output")
            if printed.strip():
                lines += ["What it printed (quick mode):", "", fence(printed), ""]
        lines += [fence(source, "python", f"examples/{script.name}"), ""]
    return "\n".join(lines)


# --- the hooks -----------------------------------------------------------------------------


def on_config(config):
    """Include files (config/README.md) relative to the repository, wherever mkdocs runs."""
    snippets = config["mdx_configs"].setdefault("pymdownx.snippets", {})
    snippets["base_path"] = [str(ROOT)]
    return config


def on_files(files: Files, config) -> Files:
    """Add the generated pages and the figures of build/docs-assets/."""
    pages = {
        "cli.md": cli_page(),
        "examples.md": examples_page(),
        "api/index.md": public_api_page(),
    }
    for path, title, names, intro in API_PAGES:
        pages[path] = api_page(title, names, intro)
    for path, content in pages.items():
        if files.get_file_from_path(path) is not None:
            log.warning("docs/%s exists but is generated: remove it", path)
            files.remove(files.get_file_from_path(path))
        files.append(File.generated(config, path, content=content))
    if ASSETS.is_dir():
        for png in sorted(ASSETS.rglob("*.png")):
            uri = "assets/" + png.relative_to(ASSETS).as_posix()
            files.append(File.generated(config, uri, abs_src_path=str(png)))
    return files
