"""Open every page of the built site in headless Chromium and check what a reader would see.

Run with ``make browser-test`` (it builds ``site/`` first). The site is served from a local
``http.server`` on 127.0.0.1; any request to another host is aborted and reported. For each
page the test checks that every image loaded, that the maths was typeset (no ``$...$`` left in
the visible text, MathJax output present wherever the page's source has maths, no TeX errors),
that there were no console errors, failed requests or HTTP errors, and saves a full-page
screenshot to ``build/screenshots/<page>.png`` (outside ``site/``, which ``make site`` replaces
whole).

The browser is Debian's ``/usr/bin/chromium`` (``WAVENB_CHROMIUM`` overrides the path); the
playwright package only drives it.
"""

from __future__ import annotations

import functools
import json
import os
import re
import threading
from html.parser import HTMLParser
from http.server import SimpleHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path
from urllib.parse import urlsplit

import pytest
from playwright.sync_api import sync_playwright

ROOT = Path(__file__).resolve().parents[1]
SITE = ROOT / "site"
SCREENSHOTS = ROOT / "build" / "screenshots"
NOTEBOOKS = sorted((ROOT / "notebooks").glob("[0-9][0-9]*_*.ipynb"))
CHROMIUM = os.environ.get("WAVENB_CHROMIUM", "/usr/bin/chromium")
CHROMIUM_FLAGS = [
    "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
    "--disable-background-networking", "--disable-component-update", "--disable-sync",
]
LOOPBACK = {"127.0.0.1", "localhost", "::1", "[::1]"}
TYPESET_TIMEOUT_MS = 120_000

# The page list comes from the notebooks, not from site/, so a missing page is a failure.
PAGES = ["index.html"] + [f"{nb.stem}.html" for nb in NOTEBOOKS]

# Raw TeX as MathJax would have replaced it: $$...$$, $...$, \(...\), \[...\], \begin{...}.
RAW_MATH = re.compile(
    r"\$\$.+?\$\$"
    r"|(?<![\\$])\$(?![\s$])[^$\n]+?(?<![\s\\])\$"
    r"|\\\(.+?\\\)|\\\[.+?\\\]|\\begin\{[a-z*]+\}",
    re.S,
)
SKIPPED_TAGS = {"script", "style", "pre", "code", "textarea", "noscript", "title"}


class _ProseText(HTMLParser):
    """Text of a page outside script/style/pre/code: where MathJax looks for maths."""

    def __init__(self) -> None:
        super().__init__(convert_charrefs=True)
        self.depth = 0
        self.parts: list[str] = []

    def handle_starttag(self, tag: str, attrs: object) -> None:
        if tag in SKIPPED_TAGS:
            self.depth += 1

    def handle_endtag(self, tag: str) -> None:
        if tag in SKIPPED_TAGS and self.depth:
            self.depth -= 1

    def handle_data(self, data: str) -> None:
        if not self.depth:
            self.parts.append(data)


def source_has_math(page_html: str) -> bool:
    parser = _ProseText()
    parser.feed(page_html)
    return bool(RAW_MATH.search(" ".join(parser.parts)))


def expected_images(page: str) -> int:
    """How many image outputs the notebook behind the page stores (0 for the index)."""
    path = ROOT / "notebooks" / page.replace(".html", ".ipynb")
    if not path.is_file():
        return 0
    nb = json.loads(path.read_text("utf-8"))
    return sum(
        1
        for cell in nb.get("cells", [])
        for out in cell.get("outputs", [])
        if {"image/png", "image/jpeg"} & set(out.get("data", {}))
    )


_WAIT_FOR_MATHJAX = """async (timeoutMs) => {
  const mj = window.MathJax;
  if (!mj || !mj.startup || !mj.startup.promise) return 'MathJax is not loaded';
  const timeout = new Promise(resolve => setTimeout(() => resolve('MathJax timed out'), timeoutMs));
  return await Promise.race([mj.startup.promise.then(() => 'typeset'), timeout]);
}"""

_INSPECT = """() => {
  const skip = new Set(['SCRIPT', 'STYLE', 'PRE', 'CODE', 'TEXTAREA', 'NOSCRIPT', 'MJX-CONTAINER']);
  const walker = document.createTreeWalker(document.body, NodeFilter.SHOW_TEXT, {
    acceptNode(node) {
      for (let e = node.parentElement; e; e = e.parentElement)
        if (skip.has(e.tagName)) return NodeFilter.FILTER_REJECT;
      return NodeFilter.FILTER_ACCEPT;
    }
  });
  const text = [];
  while (walker.nextNode()) text.push(walker.currentNode.nodeValue);
  return {
    text: text.join(' '),
    mathjax: document.querySelectorAll('mjx-container').length,
    texErrors: Array.from(document.querySelectorAll(
      'mjx-merror, [data-mjx-error], [data-mml-node="merror"]'))
      .map(e => e.getAttribute('data-mjx-error') || e.textContent),
    images: Array.from(document.images).map(i => ({
      src: (i.getAttribute('src') || '').slice(0, 80),
      ok: i.complete && i.naturalWidth > 0,
    })),
    links: Array.from(document.querySelectorAll('a[href]')).map(a => a.getAttribute('href')),
    navs: Array.from(document.querySelectorAll('nav.wavenb-nav')).map(n => ({
      where: n.classList.contains('wavenb-bottom') ? 'bottom' : 'top',
      links: Array.from(n.querySelectorAll('a[href]')).map(a => a.getAttribute('href')),
      belowAll: n.getBoundingClientRect().top >= Math.max(0, ...Array.from(
        document.querySelectorAll('.jp-Cell')).map(c => c.getBoundingClientRect().bottom)),
    })),
    pres: Array.from(document.querySelectorAll('.jp-OutputArea-output pre')).map(p => ({
      wordBreak: getComputedStyle(p).wordBreak,
      overflows: p.scrollWidth > p.clientWidth + 1,
    })),
  };
}"""


class _QuietHandler(SimpleHTTPRequestHandler):
    def log_message(self, format: str, *args: object) -> None:  # noqa: A002
        pass


@pytest.fixture(scope="module")
def server():
    if not (SITE / "index.html").is_file():
        pytest.fail(f"{SITE / 'index.html'} missing: build the site first (make site)")
    httpd = ThreadingHTTPServer(("127.0.0.1", 0),
                                functools.partial(_QuietHandler, directory=str(SITE)))
    thread = threading.Thread(target=httpd.serve_forever, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{httpd.server_address[1]}"
    httpd.shutdown()
    httpd.server_close()


@pytest.fixture(scope="module")
def browser(tmp_path_factory):
    if not Path(CHROMIUM).is_file():
        pytest.fail(f"no browser at {CHROMIUM} (make browser-deps installs Debian's chromium)")
    profile = tmp_path_factory.mktemp("chromium-profile")  # fresh and empty
    offsite: list[str] = []
    with sync_playwright() as pw:
        context = pw.chromium.launch_persistent_context(
            str(profile), executable_path=CHROMIUM, headless=True, args=CHROMIUM_FLAGS,
            viewport={"width": 1280, "height": 900}, service_workers="block",
        )

        def only_loopback(route, request):
            host = urlsplit(request.url).hostname or ""
            if request.url.startswith(("http:", "https:", "ws:", "wss:")) and host not in LOOPBACK:
                offsite.append(request.url)
                route.abort("blockedbyclient")
            else:
                route.continue_()

        context.route("**/*", only_loopback)
        context.wavenb_offsite = offsite  # read and cleared by each test
        yield context
        context.close()


def test_every_notebook_has_a_page() -> None:
    assert NOTEBOOKS, "no notebooks/NN_*.ipynb found"
    missing = [p for p in PAGES if not (SITE / p).is_file()]
    assert not missing, f"pages missing from {SITE}: {missing} (run make site)"


@pytest.mark.parametrize("page_name", PAGES)
def test_page(page_name: str, server: str, browser) -> None:
    source = SITE / page_name
    assert source.is_file(), f"{page_name}: not built (run make site)"
    problems: list[str] = []
    browser.wavenb_offsite.clear()
    page = browser.new_page()
    page.on("console", lambda m: problems.append(f"console {m.type}: {m.text}")
            if m.type == "error" else None)
    page.on("pageerror", lambda e: problems.append(f"uncaught exception: {e}"))
    page.on("requestfailed", lambda r: problems.append(
        f"request failed: {r.url[:120]} ({r.failure})"))
    page.on("response", lambda r: problems.append(f"HTTP {r.status}: {r.url[:120]}")
            if r.status >= 400 else None)
    try:
        page.goto(f"{server}/{page_name}", wait_until="load")
        mathjax_state = page.evaluate(_WAIT_FOR_MATHJAX, TYPESET_TIMEOUT_MS)
        page.wait_for_load_state("networkidle")
        seen = page.evaluate(_INSPECT)
        SCREENSHOTS.mkdir(parents=True, exist_ok=True)
        page.screenshot(path=str(SCREENSHOTS / source.with_suffix(".png").name), full_page=True)
    finally:
        page.close()

    problems += [f"request to a non-loopback host: {url[:120]}" for url in browser.wavenb_offsite]

    bad_images = [img["src"] for img in seen["images"] if not img["ok"]]
    if bad_images:
        problems.append(f"{len(bad_images)} image(s) did not load: {bad_images}")
    n_expected = expected_images(page_name)
    if len(seen["images"]) < n_expected:
        problems.append(f"{len(seen['images'])} <img> on the page, but the notebook stores "
                        f"{n_expected} image outputs")

    if source_has_math(source.read_text("utf-8")):
        if mathjax_state != "typeset":
            problems.append(f"page has maths but {mathjax_state}")
        if seen["mathjax"] == 0:
            problems.append("page has maths but no MathJax output (mjx-container) appeared")
    raw = [m.group()[:60] for m in RAW_MATH.finditer(seen["text"])]
    if raw:
        problems.append(f"{len(raw)} raw TeX span(s) left in the visible text, e.g. {raw[:3]}")
    if seen["texErrors"]:
        problems.append(f"MathJax TeX errors: {seen['texErrors'][:3]}")

    powers = re.findall(r"\bs\^-?[\d.]+", seen["text"])
    if powers:
        problems.append(f"untypeset powers of s in the visible text: {powers[:3]}")

    if page_name == "index.html":
        unlinked = [p for p in PAGES[1:] if p not in seen["links"]]
        if unlinked:
            problems.append(f"index does not link to {unlinked}")
    else:
        # The previous/next links at the top and again below the last cell.
        navs = {n["where"]: n for n in seen["navs"]}
        if set(navs) != {"top", "bottom"}:
            problems.append(f"navigation bars found: {sorted(navs)} (want top and bottom)")
        elif navs["top"]["links"] != navs["bottom"]["links"] or not navs["bottom"]["belowAll"]:
            problems.append(f"bottom navigation {navs['bottom']} is not the top one "
                            f"{navs['top']['links']} below the last cell")
        # Printed lines wrap at spaces inside the page instead of breaking mid-word.
        broken = [p for p in seen["pres"] if p["wordBreak"] == "break-all"]
        wide = [p for p in seen["pres"] if p["overflows"]]
        if broken or wide:
            problems.append(f"{len(broken)} printed output(s) break mid-word, "
                            f"{len(wide)} overflow the page")

    assert not problems, f"{page_name}:\n  " + "\n  ".join(problems)
