"""Helpers of tools/build_site.py: the landing page's descriptions and the offline check."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tools"))

import build_site  # noqa: E402


def test_external_loads_finds_every_way_a_page_fetches_from_elsewhere() -> None:
    page = ('<script src="https://cdn.example/a.js"></script>'
            '<link rel="stylesheet" href="//cdn.example/b.css">'
            '<style>@import "https://cdn.example/c.css";'
            ' p { background: url(http://cdn.example/d.png) }</style>'
            '<img src="data:image/png;base64,AAAA"><script src="mathjax/tex-svg-full.js"></script>'
            '<a href="https://example.org/paper">a link to follow is not a load</a>')
    assert build_site.external_loads(page) == [
        "//cdn.example/b.css", "http://cdn.example/d.png", "https://cdn.example/a.js",
        "https://cdn.example/c.css"]


def test_first_sentence_keeps_maths_and_abbreviations_whole() -> None:
    assert build_site.first_sentence("Take $x. Y$ and eq. (3) holds. More.") == \
        "Take $x. Y$ and eq. (3) holds."
    assert build_site.first_sentence("This notebook does three things: one") == \
        "This notebook does three things…"
    assert build_site.first_sentence("No full stop here") == "No full stop here …"


def test_short_title_drops_the_repeated_number() -> None:
    title = build_site.short_title("05_x", "05 — Scattering (eqs. 16–22)")
    assert title == "Scattering (eqs. 16–22)"
    assert build_site.short_title("05_x", "") == "05_x"
