"""mkdocs hooks of the flexmech site: the generated pages and the generated figures.

- ``cli.md``: the help of the ``flexmech`` command and of each subcommand, from
  ``flexmech.cli.build_parser()`` (written nowhere else);
- ``api/*.md``: one page per layer, a mkdocstrings ``:::`` block per module, found by
  walking ``src/flexmech/`` (a new module appears without an edit here);
- ``examples.md``: each ``examples/*.py`` with its summary, its figures, what it printed
  and its source;
- the PNG files of ``build/docs-assets/`` (made by ``docs/gen/build_assets.py``) become
  ``assets/...`` of the site, so that a page links ``assets/figures/validation.png``;
- the mathematics: ``pymdownx.arithmatex`` (generic) leaves each ``$...$`` as
  ``<span class="arithmatex">\\(...\\)</span>`` and each ``$$...$$`` as
  ``<div class="arithmatex">\\[...\\]</div>``; ``on_page_content`` turns them into MathML
  with ``latex2mathml``, which the browser draws itself: no script, no network. A display
  equation's ``\\tag{2.69}`` becomes its number, set at the right
  (``docs/stylesheets/math.css``). TeX that does not convert fails the build.

A missing figure is a broken link, and an example not yet run a warning: either fails
``mkdocs build --strict``.
"""

from __future__ import annotations

import argparse
import ast
import html
import logging
import os
import re
from pathlib import Path
from xml.etree import ElementTree

from mkdocs.exceptions import PluginError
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


# --- the mathematics ----------------------------------------------------------------------

#: What pymdownx.arithmatex (generic: true) writes: inline \(...\), display \[...\].
ARITHMATEX = re.compile(
    r'<span class="arithmatex">\\\((?P<inline>.*?)\\\)</span>'
    r'|<div class="arithmatex">\\\[(?P<display>.*?)\\\]</div>',
    re.DOTALL,
)
#: A thesis number, \tag{2.69}: taken out of the TeX and set beside the equation.
TAG = re.compile(r"\\tag\{([^{}]*)\}")
#: What latex2mathml leaves of TeX it does not know: a command as text (<mi>\foo</mi>), or
#: the & of an environment it does not align (aligned) as a bare character.
UNCONVERTED = re.compile(r"\\|&(?!#x[0-9A-Fa-f]+;|amp;|lt;|gt;|quot;)")

#: \lvert, \rvert: latex2mathml makes both a bare | (spaced as an infix operator); as
#: \left| and \right| they are fences. (A \lvert without its \rvert then fails, as it should.)
FENCES = (
    (re.compile(r"\\lvert(?![A-Za-z])"), r"\\left|"),
    (re.compile(r"\\rvert(?![A-Za-z])"), r"\\right|"),
)

#: Touches to latex2mathml's MathML, so that the browser spaces it as TeX would (the order
#: matters: operator names become identifiers before the function spacing is added).
POLISH = (
    # \operatorname{asin}, \max: identifiers, like \sin (an <mo> of unknown name is spaced
    # as a relation).
    (re.compile(r"<mo>([A-Za-z]{2,})</mo>"), r"<mi>\1</mi>"),
    # A function name before its argument takes a thin space (not before a parenthesis or an
    # operator, nor as the base of a script).
    (
        re.compile(
            r"(?<!<msub>)(?<!<msup>)(?<!<msubsup>)(?<!<munder>)(?<!<mover>)"
            r"(<mi>[A-Za-z]{2,}</mi>)(?=<m(?!o[ >/]|space))"
        ),
        r'\1<mspace width="0.1667em" />',
    ),
    # A minus or plus after an operator or an opening fence is a sign: prefix, not spaced.
    (
        re.compile(
            r"(<mo(?: [^>]*)?>(?!\)|\]|&#x00029;|&#x0007D;|&#x0007C;)[^<]*</mo>)"
            r"<mo>(&#x02212;|&#x0002B;)</mo>"
        ),
        r'\1<mo form="prefix">\2</mo>',
    ),
    # \pm, \mp: binary operators (latex2mathml makes \pm an identifier).
    (re.compile(r"<mi>(&#x000B1;|&#x02213;)</mi>"), r"<mo>\1</mo>"),
    # An operator that ends a formula (a piece of an inline formula cut after it) keeps the
    # spacing of a binary operator or relation: MathML would take it as postfix.
    (
        re.compile(
            r"<mo>(&#x0003D;|&#x0002B;|&#x02212;|&#x0003C;|&#x0003E;|&#x02264;|&#x02265;|"
            r"&#x02192;|&#x02248;|&#x02190;|&#x02208;|&#x0221D;|&#x000B1;|&#x02213;)</mo>"
            r"(?=</mrow></math>$)"
        ),
        r'<mo form="infix">\1</mo>',
    ),
    # \dots: an ellipsis, not an operator (spaced as one, "= … ," reads oddly).
    (re.compile(r"<mo>&#x02026;</mo>"), r"<mi>&#x02026;</mi>"),
    # \infty: a symbol, not an operator ("n \to \infty", "\rho_\infty" are spaced as TeX).
    (re.compile(r"<mo>&#x0221E;</mo>"), r"<mi>&#x0221E;</mi>"),
    # Primes beside their symbol, not raised again as a superscript (a prime is a raised
    # glyph already; without a math font the browser would set it twice as high).
    (
        re.compile(r"<msup>(<m[ion][^>]*>[^<]*</m[ion]>)<mi>(&#x0203[234];|&#x02057;)</mi></msup>"),
        r"\1<mi>\2</mi>",
    ),
    (
        re.compile(
            r"<msubsup>(<m[ion][^>]*>[^<]*</m[ion]>)(<m[ion][^>]*>[^<]*</m[ion]>)"
            r"<mi>(&#x0203[234];|&#x02057;)</mi></msubsup>"
        ),
        r"<msub>\1\2</msub><mi>\3</mi>",
    ),
    # Capital Greek upright, as TeX sets it (the browser slants a one-letter identifier).
    (re.compile(r"<mi>(&#x00(?:39[1-9A-F]|3A[0-9]);)</mi>"), r'<mi mathvariant="normal">\1</mi>'),
)


#: The tokens of TeX: a command, an escaped character, or one character.
TEX_TOKEN = re.compile(r"\\[A-Za-z]+|\\.|.", re.DOTALL)
#: MathML elements and the number of parts each must have (latex2mathml makes a fraction
#: of one part from \frac{a, rather than fail).
ARITY = {
    "mfrac": 2,
    "mroot": 2,
    "msub": 2,
    "msup": 2,
    "msubsup": 3,
    "munder": 2,
    "mover": 2,
    "munderover": 3,
}


def check(tex: str, out: str) -> None:
    """PluginError unless ``out`` is the whole of ``tex``, well formed."""
    depth = 0
    for token in TEX_TOKEN.findall(tex):
        depth += {"{": 1, "}": -1}.get(token, 0)
        if depth < 0:
            break
    if depth:
        raise PluginError(f"unbalanced braces in {tex!r}")
    left = UNCONVERTED.search(out)
    if left:
        raise PluginError(f"latex2mathml left {out[left.start() :][:40]!r} of {tex!r}")
    try:
        root = ElementTree.fromstring(out)
    except ElementTree.ParseError as error:
        raise PluginError(f"latex2mathml made no well-formed MathML of {tex!r}") from error
    for element in root.iter():
        name = element.tag.rpartition("}")[2]
        if len(element) != ARITY.get(name, len(element)):
            raise PluginError(f"latex2mathml made a {name} of {len(element)} parts of {tex!r}")


def mathml(tex: str, display: bool) -> str:
    """The MathML of one TeX formula; PluginError where latex2mathml cannot convert it."""
    from latex2mathml.converter import convert

    fenced = tex
    for pattern, replacement in FENCES:
        fenced = pattern.sub(replacement, fenced)
    try:
        out = convert(fenced, display="block" if display else "inline")
    except Exception as error:  # latex2mathml raises plain exceptions of several kinds
        raise PluginError(f"latex2mathml cannot convert {tex!r}: {error!r}") from error
    check(tex, out)
    for pattern, replacement in POLISH:
        out = pattern.sub(replacement, out)
    return out


#: After these, at the top level, TeX may break an inline formula across lines.
RELATIONS = {"=", "<", ">", r"\le", r"\ge", r"\to", r"\approx", r"\leftarrow", r"\in", r"\propto"}
BINARY = {"+", "-", r"\pm", r"\mp"}
#: After these a + or - is a sign, not a binary operator.
NO_OPERAND = RELATIONS | BINARY | {"(", "[", ",", ";", "{", "^", "_", "&", "\\\\"}


def line_breaks(tex: str) -> list[str]:
    r"""An inline formula cut where TeX may break it across lines.

    That is after a relation, or after a binary + or -, outside braces, ``\left...\right``
    and environments. MathML Core draws a ``<math>`` on one line, so a long formula (in a
    table cell above all) would not wrap: each piece becomes a ``<math>`` of its own.
    """
    fenced = tex
    for pattern, replacement in FENCES:
        fenced = pattern.sub(replacement, fenced)
    pieces, start, depth, operand = [], 0, 0, False
    for token in TEX_TOKEN.finditer(fenced):
        word = token.group()
        if word.isspace():
            continue
        if word in ("{", r"\left", r"\begin"):
            depth += 1
        elif word in ("}", r"\right", r"\end"):
            depth -= 1
        if depth == 0 and (word in RELATIONS or (word in BINARY and operand)):
            if fenced[token.end() :].strip():
                pieces.append(fenced[start : token.end()])
                start = token.end()
        operand = word not in NO_OPERAND
    return [*pieces, fenced[start:]]


def typeset(match: re.Match) -> str:
    """One arithmatex span or div as MathML (a display equation's number beside it)."""
    if match["inline"] is not None:
        tex = html.unescape(match["inline"]).strip()
        try:
            maths = [mathml(piece.strip(), display=False) for piece in line_breaks(tex)]
        except PluginError as error:
            raise PluginError(f"{error} (in ${tex}$)") from error
        return f'<span class="arithmatex">{"<wbr>".join(maths)}</span>'
    tex = html.unescape(match["display"]).strip()
    tags = TAG.findall(tex)
    if len(tags) > 1:
        raise PluginError(f"a display equation has more than one \\tag: {tex!r}")
    body = mathml(TAG.sub("", tex).strip(), display=True)
    if not tags:
        return f'<div class="arithmatex">{body}</div>'
    number = html.escape(tags[0].strip())
    return f'<div class="arithmatex tagged">{body}<span class="eqno">({number})</span></div>'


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


def on_page_content(content: str, page, config, files) -> str:
    """The page's mathematics as MathML (see ``typeset``)."""
    try:
        return ARITHMATEX.sub(typeset, content)
    except PluginError as error:
        raise PluginError(f"{page.file.src_uri}: {error}") from error
