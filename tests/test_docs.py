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
