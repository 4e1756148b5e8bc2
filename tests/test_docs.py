"""The documentation site: every page built, the CLI and API references complete, no
broken image.

``make test`` runs ``make docs`` first, so the site is read from ``build/site/``; without
it (a bare ``pytest``) the figures are made into ``build/docs-assets/`` as ``make docs``
does and the site is built with ``mkdocs build --strict`` into a temporary folder.
"""

import argparse
import html
import os
import re
import subprocess
import sys
from html.parser import HTMLParser
from pathlib import Path

import pytest
import yaml

from flexmech.cli import build_parser

REPO = Path(__file__).resolve().parents[1]
BUILT = REPO / "build" / "site"
BIN = Path(sys.executable).parent


@pytest.fixture(scope="module")
def site(tmp_path_factory) -> Path:
    """The built site: build/site/ if make docs made it, else a strict build of our own."""
    if (BUILT / "index.html").is_file():
        return BUILT
    subprocess.run([sys.executable, str(REPO / "docs" / "gen" / "build_assets.py")], check=True)
    out = tmp_path_factory.mktemp("site")
    proc = subprocess.run(
        [str(BIN / "mkdocs"), "build", "--strict", "--site-dir", str(out)],
        cwd=REPO,
        env={**os.environ, "NO_MKDOCS_2_WARNING": "1"},
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 0, f"mkdocs build --strict failed:\n{proc.stderr[-4000:]}"
    return out


def nav_pages(nav) -> list[str]:
    """The .md pages of mkdocs.yml's nav, at any depth."""
    if isinstance(nav, str):
        return [nav]
    if isinstance(nav, dict):
        return [p for value in nav.values() for p in nav_pages(value)]
    return [p for item in nav for p in nav_pages(item)]


def html_page(page: str) -> str:
    """The HTML file of a page (use_directory_urls: false: a.md -> a.html)."""
    return page.removesuffix(".md") + ".html"


def text_of(markup: str) -> str:
    """The text of some HTML, tags dropped, entities decoded, whitespace collapsed."""
    return " ".join(html.unescape(re.sub(r"<[^>]+>", "", markup)).split())


def test_every_nav_page_is_built(site):
    config = yaml.safe_load((REPO / "mkdocs.yml").read_text())
    assert config["use_directory_urls"] is False
    pages = nav_pages(config["nav"])
    assert len(pages) >= 11
    missing = [page for page in pages if not (site / html_page(page)).is_file()]
    assert not missing, f"nav pages not built: {missing}"


def test_cli_reference_has_every_help(site):
    # Wrapping depends on the terminal's width (and breaks at hyphens); the characters and
    # their order do not: compare without whitespace.
    page = "".join(text_of((site / "cli.html").read_text(encoding="utf-8")).split())
    parser = build_parser()
    subparsers = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    helps = {parser.prog: parser.format_help()}
    helps.update({sub.prog: sub.format_help() for sub in subparsers.choices.values()})
    assert {"flexmech simulate", "flexmech grid", "flexmech sweep"} <= set(helps)
    for prog, text in helps.items():
        assert "".join(text.split()) in page, f"the help of {prog!r} is not on cli.html"


def test_api_reference_documents_the_public_api(site):
    import flexmech

    page = (site / "api" / "index.html").read_text(encoding="utf-8")
    for name in ("simulate", "Mechanism", "Settings"):
        match = re.search(rf'<h2 id="flexmech\.{name}"', page)
        assert match, f"no entry for flexmech.{name} on api/index.html"
        entry = page[match.start() : page.find("<h2 ", match.end())]
        # Documented: its docstring's summary follows its heading (markup dropped).
        summary = getattr(flexmech, name).__doc__.strip().splitlines()[0]
        assert " ".join(summary.replace("`", "").split()) in text_of(entry), name
    for layer in ("core", "model", "solve", "io", "studies", "verification", "plots"):
        layer_page = (site / "api" / f"{layer}.html").read_text(encoding="utf-8")
        assert f'id="flexmech.{layer}' in layer_page, f"api/{layer}.html documents nothing"


class Images(HTMLParser):
    """The src of every <img> of a page."""

    def __init__(self):
        super().__init__()
        self.sources: list[str] = []

    def handle_starttag(self, tag, attrs):
        if tag == "img":
            self.sources.append(dict(attrs).get("src") or "")


def test_every_image_exists(site):
    broken, count = [], 0
    for page in sorted(site.rglob("*.html")):
        parser = Images()
        parser.feed(page.read_text(encoding="utf-8"))
        for src in parser.sources:
            count += 1
            if src.startswith("data:"):
                continue
            assert not re.match(r"[a-z]+://", src), f"{page.name}: external image {src}"
            if not (page.parent / src.split("#")[0].split("?")[0]).is_file():
                broken.append(f"{page.relative_to(site)}: {src}")
    assert not broken, "images missing from the site:\n" + "\n".join(broken)
    assert count >= 6  # the workflow figures at least


def test_figures_are_on_their_pages(site):
    for page, figure in [
        ("validation.html", "assets/figures/validation.png"),
        ("stability.html", "assets/figures/stability_speed.png"),
        ("stability.html", "assets/figures/steady_state.png"),
    ]:
        assert f'src="{figure}"' in (site / page).read_text(encoding="utf-8"), (page, figure)


# --- the mathematics: TeX in the pages, MathML on the site (docs/gen/hooks.py) -------------

#: The formulas of docs/model.md when its equations were typeset (Sections 1-10 and the
#: errata table): 22 display equations, 8 of them with the thesis number, and 363 inline.
MODEL_DISPLAY, MODEL_INLINE, MODEL_TAGGED = 22, 363, 8


def source_formulas(page: str) -> tuple[list[str], list[str]]:
    """The display ($$...$$) and inline ($...$) formulas of docs/PAGE, code left out."""
    text = (REPO / "docs" / page).read_text(encoding="utf-8")
    text = re.sub(r"^ *(```|~~~).*?^ *\1", "", text, flags=re.DOTALL | re.MULTILINE)
    text = re.sub(r"`[^`\n]*`", "", text)
    display = re.findall(r"\$\$(.*?)\$\$", text, flags=re.DOTALL)
    inline = re.findall(r"\$([^$\n]+?)\$", re.sub(r"\$\$.*?\$\$", "", text, flags=re.DOTALL))
    return display, inline


def outside_code(markup: str) -> str:
    """A page's text, code, scripts and MathML dropped."""
    markup = re.sub(r"<(code|pre|script|math)\b.*?</\1>", "", markup, flags=re.DOTALL)
    return text_of(markup)


def test_model_equations_are_mathml(site):
    display, inline = source_formulas("model.md")
    assert len(display) >= MODEL_DISPLAY and len(inline) >= MODEL_INLINE
    assert sum("\\tag" in tex for tex in display) >= MODEL_TAGGED
    page = (site / "model.html").read_text(encoding="utf-8")
    # Each formula of the source is one arithmatex element of the page, made of MathML
    # (an inline formula may be cut into several <math>, so that it can wrap).
    blocks = re.findall(r'<div class="arithmatex[^"]*"><math [^>]*display="block"', page)
    spans = re.findall(r'<span class="arithmatex"><math [^>]*display="inline"', page)
    assert len(blocks) == len(display), "a display equation of model.md is not MathML"
    assert len(spans) == len(inline), "an inline formula of model.md is not MathML"
    assert page.count("<math") >= MODEL_DISPLAY + MODEL_INLINE
    # The thesis numbers beside their equations: 2.69 is a_x = ..., 2.75 kept as corrected.
    numbered = dict(
        (number, body)
        for body, number in re.findall(
            r'<div class="arithmatex tagged"><math [^>]*display="block"[^>]*>(.*?)</math>'
            r'<span class="eqno">\(([^)<]+)\)</span></div>',
            page,
            flags=re.DOTALL,
        )
    )
    assert len(numbered) >= MODEL_TAGGED
    assert numbered["2.69"].startswith("<mrow><msub><mi>a</mi><mi>x</mi></msub><mo>&#x0003D;")
    assert {"2.70", "2.73", "2.74", "2.75 corrected", "2.76", "2.78", "2.83 corrected"} <= set(
        numbered
    )


def test_no_tex_is_left_on_the_site(site):
    # What arithmatex leaves when the hook did not convert it, or TeX it did not see.
    for html_file in sorted(site.rglob("*.html")):
        text = outside_code(html_file.read_text(encoding="utf-8"))
        for raw in ("\\(", "\\)", "\\[", "\\]", "$$", "\\tag"):
            assert raw not in text, f"{html_file.relative_to(site)}: raw {raw!r} in its text"
    for page in ("model.html", "conventions.html"):
        assert "$" not in outside_code((site / page).read_text(encoding="utf-8")), page


def test_conventions_equations_are_mathml(site):
    display, inline = source_formulas("conventions.md")
    assert len(display) >= 1 and len(inline) >= 150
    page = (site / "conventions.html").read_text(encoding="utf-8")
    assert page.count('<span class="arithmatex"><math ') == len(inline)
    assert '<span class="eqno">(2.79 corrected)</span>' in page


def test_tex_that_does_not_convert_fails_the_build():
    import importlib.util

    from mkdocs.exceptions import PluginError

    spec = importlib.util.spec_from_file_location("site_hooks", REPO / "docs" / "gen" / "hooks.py")
    hooks = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(hooks)
    assert "<mi>&#x003B8;</mi>" in hooks.mathml(r"\theta_3", display=False)
    # An unknown command, an environment latex2mathml does not align, unbalanced TeX.
    for tex in (r"\foo x", r"\begin{aligned} a &= b \end{aligned}", r"\frac{a", r"\lvert x"):
        with pytest.raises(PluginError):
            hooks.mathml(tex, display=True)
    # A long inline formula is cut after its relations and binary operators only.
    assert hooks.line_breaks(r"a = -b + (c - d)^{-1}") == ["a =", " -b +", " (c -", " d)^{-1}"]
