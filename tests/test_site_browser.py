"""The documentation site as a reader sees it: headless Chromium opens build/site/.

Every page reachable from index.html is loaded in the browser from a local HTTP server
(127.0.0.1, so a missing file is a 404): every internal link, image, stylesheet, script
and ``<link href>`` must answer 200, no page may log a SEVERE entry (a JavaScript error,
a failed resource load), every ``<img>`` must be decoded (naturalWidth > 0), every
``#fragment`` of an internal link must name an element of its page, and the site links
nowhere outside itself. (The site is served, as `mkdocs serve` or `python -m http.server`
serve it: from file:// the search index cannot be fetched, which the browser logs as an
error, so search needs a server.) Screenshots of the
home page and the model page are saved as PNG into $FLEXMECH_SCREENSHOTS (default: a
temporary folder) for a person to look at.

Needs Debian's ``chromium`` and ``chromium-driver`` (``make browser`` installs them; ``make
test`` runs it) and the Python package ``selenium``, driven through /usr/bin/chromedriver
so that Selenium Manager downloads nothing. Nothing here is skipped: without the site the
test builds it with ``make docs``; without the browser it fails.
"""

import base64
import http.server
import os
import subprocess
import threading
import time
import urllib.error
import urllib.request
from dataclasses import dataclass, field
from functools import partial
from pathlib import Path
from urllib.parse import unquote, urldefrag, urljoin, urlsplit

import pytest

REPO = Path(__file__).resolve().parents[1]
BUILT = REPO / "build" / "site"
CHROMIUM = Path("/usr/bin/chromium")
CHROMEDRIVER = Path("/usr/bin/chromedriver")
WIDTH, HEIGHT = 1280, 900
SCREENSHOTS = {"index.html": "home.png", "model.html": "model.png"}

# What each loaded page reports from the browser's DOM (after its scripts ran): the raw
# and the resolved address of each reference, the ids that fragments may name.
COLLECT = """
const refs = (selector, attr) => Array.from(document.querySelectorAll(selector))
  .filter(e => e.hasAttribute(attr))
  .map(e => [e.tagName.toLowerCase() + (e.rel ? ' rel=' + e.rel : ''),
             e.getAttribute(attr), new URL(e.getAttribute(attr), document.baseURI).href]);
return {
  links: refs('a[href]', 'href'),
  resources: [].concat(refs('img[src]', 'src'), refs('script[src]', 'src'),
                       refs('link[href]', 'href'), refs('iframe[src]', 'src'),
                       refs('source[src]', 'src')),
  ids: Array.from(document.querySelectorAll('[id]')).map(e => e.id)
       .concat(Array.from(document.querySelectorAll('a[name]')).map(e => e.name)),
};
"""
IMAGES = """
return Array.from(document.images).map(
  img => [img.getAttribute('src'), img.complete, img.naturalWidth]);
"""


@dataclass(repr=False)
class Crawl:
    """What the crawl of the site found; each problem names its page."""

    pages: list[str] = field(default_factory=list)
    broken: list[str] = field(default_factory=list)  # 404s and other non-200 answers
    severe: list[str] = field(default_factory=list)  # SEVERE entries of the browser log
    images: list[str] = field(default_factory=list)  # <img> not decoded
    fragments: list[str] = field(default_factory=list)  # #fragment naming no element
    external: list[str] = field(default_factory=list)  # links or resources off the site
    screenshots: dict[str, Path] = field(default_factory=dict)

    def __repr__(self) -> str:
        return f"Crawl({len(self.pages)} pages)"


@pytest.fixture(scope="module")
def site() -> Path:
    """build/site/, built with make docs when missing."""
    if not (BUILT / "index.html").is_file():
        proc = subprocess.run(
            ["make", "docs"], cwd=REPO, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True
        )
        tail = proc.stdout[-4000:]
        assert proc.returncode == 0, f"build/site/ is missing and `make docs` failed:\n{tail}"
        assert (BUILT / "index.html").is_file(), "`make docs` made no build/site/index.html"
    return BUILT


class QuietHandler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, format, *args):  # noqa: A002 (the signature of the base class)
        pass


@pytest.fixture(scope="module")
def server(site):
    """The site served on 127.0.0.1 (a free port) by a thread; yields its base URL."""
    httpd = http.server.ThreadingHTTPServer(
        ("127.0.0.1", 0), partial(QuietHandler, directory=str(site))
    )
    thread = threading.Thread(target=httpd.serve_forever, daemon=True)
    thread.start()
    try:
        yield f"http://127.0.0.1:{httpd.server_address[1]}/"
    finally:
        httpd.shutdown()
        httpd.server_close()
        thread.join(timeout=5)


@pytest.fixture(scope="module")
def driver(tmp_path_factory):
    """Headless Chromium through Debian's chromedriver; its browser log kept at ALL."""
    missing = [str(p) for p in (CHROMIUM, CHROMEDRIVER) if not p.is_file()]
    if missing:
        pytest.fail(f"{', '.join(missing)} missing: run `make browser` (as root) to install them")
    try:
        from selenium import webdriver
        from selenium.webdriver.chrome.service import Service
    except ImportError as error:
        pytest.fail(f"the Python package selenium is missing from the venv: {error}")
    os.environ["SE_OFFLINE"] = "1"  # Selenium Manager never downloads a driver or browser
    options = webdriver.ChromeOptions()
    options.binary_location = str(CHROMIUM)
    profile = tmp_path_factory.mktemp("chromium-profile")
    for flag in (
        "--headless=new",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-dev-shm-usage",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        f"--user-data-dir={profile}",
        f"--window-size={WIDTH},{HEIGHT}",
    ):
        options.add_argument(flag)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    browser = webdriver.Chrome(options=options, service=Service(str(CHROMEDRIVER)))
    browser.set_page_load_timeout(30)
    try:
        yield browser
    finally:
        browser.quit()


def status_of(url: str) -> int:
    """The HTTP status of a GET of url (the local server only)."""
    try:
        with urllib.request.urlopen(url, timeout=10) as response:
            response.read()
            return response.status
    except urllib.error.HTTPError as error:
        return error.code


def is_page(url: str) -> bool:
    path = urlsplit(url).path
    return path.endswith((".html", "/"))


def wait_until_loaded(browser, timeout: float = 10.0) -> None:
    """document.readyState complete and every <img> settled (loaded or failed)."""
    deadline = time.monotonic() + timeout
    script = (
        "return document.readyState === 'complete' && [...document.images].every(i => i.complete);"
    )
    while not browser.execute_script(script):
        if time.monotonic() > deadline:
            return
        time.sleep(0.05)


def full_page_png(browser) -> bytes:
    """A screenshot of the whole page (DevTools, beyond the viewport), as PNG."""
    metrics = browser.execute_cdp_cmd("Page.getLayoutMetrics", {})
    size = metrics.get("cssContentSize") or metrics["contentSize"]
    clip = {
        "x": 0,
        "y": 0,
        "width": max(WIDTH, int(size["width"])),
        "height": min(int(size["height"]), 16000),
        "scale": 1,
    }
    shot = browser.execute_cdp_cmd(
        "Page.captureScreenshot", {"format": "png", "captureBeyondViewport": True, "clip": clip}
    )
    return base64.b64decode(shot["data"])


@pytest.fixture(scope="module")
def crawl(site, server, driver, tmp_path_factory) -> Crawl:
    """Every page reachable from index.html, loaded in Chromium, with what it references."""
    out = os.environ.get("FLEXMECH_SCREENSHOTS")
    shots = Path(out) if out else tmp_path_factory.mktemp("screenshots")
    shots.mkdir(parents=True, exist_ok=True)
    found = Crawl()
    origin = urlsplit(server)[:2]
    queue = [urljoin(server, "index.html")]
    seen = set(queue)
    checked: dict[str, int] = {}
    ids: dict[str, set[str]] = {}
    wanted: list[tuple[str, str, str]] = []  # (page, raw href, resolved url with fragment)
    driver.get_log("browser")  # start with an empty log

    def check(page: str, what: str, raw: str, url: str) -> bool:
        """Whether url answers 200; records it in found.broken if not."""
        if url not in checked:
            checked[url] = status_of(url)
        if checked[url] != 200:
            found.broken.append(f"{page}: {what} {raw!r} -> HTTP {checked[url]}")
            return False
        return True

    while queue:
        url = queue.pop(0)
        page = urlsplit(url).path.lstrip("/") or "index.html"
        found.pages.append(page)
        driver.get(url)
        wait_until_loaded(driver)
        time.sleep(0.1)  # let errors thrown just after load reach the log
        refs = driver.execute_script(COLLECT)
        ids[url] = set(refs["ids"])
        for entry in driver.get_log("browser"):
            if entry["level"] == "SEVERE":
                found.severe.append(f"{page}: {entry['message']}")
        for src, complete, width in driver.execute_script(IMAGES):
            if not complete or width == 0:
                found.images.append(f"{page}: <img src={src!r}> not rendered (naturalWidth 0)")
        if page in SCREENSHOTS:
            path = shots / SCREENSHOTS[page]
            path.write_bytes(full_page_png(driver))
            found.screenshots[page] = path
        for what, raw, resolved in refs["resources"]:
            scheme = urlsplit(resolved).scheme
            if scheme == "data":
                continue
            if urlsplit(resolved)[:2] != origin:
                found.external.append(f"{page}: {what} {raw!r}")
                continue
            check(page, what, raw, urldefrag(resolved).url)
        for what, raw, resolved in refs["links"]:
            scheme = urlsplit(resolved).scheme
            if scheme in ("mailto", "tel", "javascript"):
                continue
            if urlsplit(resolved)[:2] != origin:
                found.external.append(f"{page}: {what} {raw!r}")
                continue
            target, fragment = urldefrag(resolved)
            if not check(page, what, raw, target):
                continue
            if fragment:
                wanted.append((page, raw, resolved))
            if is_page(target) and target not in seen:
                seen.add(target)
                queue.append(target)

    for page, raw, resolved in wanted:
        target, fragment = urldefrag(resolved)
        if target in ids and unquote(fragment) not in ids[target]:
            found.fragments.append(f"{page}: <a href={raw!r}>: no element id={fragment!r}")
    return found


def report(problems: list[str]) -> str:
    return f"{len(problems)} found:\n" + "\n".join(sorted(set(problems)))


def test_site_is_crawled(crawl):
    assert "index.html" in crawl.pages and "model.html" in crawl.pages
    assert len(crawl.pages) >= 11, crawl.pages


def test_every_internal_link_and_resource_loads(crawl):
    assert not crawl.broken, report(crawl.broken)


def test_no_javascript_error_or_failed_load(crawl):
    assert not crawl.severe, report(crawl.severe)


def test_every_image_renders(crawl):
    assert not crawl.images, report(crawl.images)


def test_every_fragment_names_an_element(crawl):
    assert not crawl.fragments, report(crawl.fragments)


def test_no_external_link(crawl):
    # The site is read offline (from file:// or a local copy): nothing points off it.
    assert not crawl.external, report(crawl.external)


def test_screenshots_saved(crawl):
    for page, name in SCREENSHOTS.items():
        path = crawl.screenshots.get(page)
        assert path is not None and path.name == name, f"no screenshot of {page}"
        data = path.read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 10_000, path
