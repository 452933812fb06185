"""Build the offline HTML site of the workbook from the notebooks' stored outputs.

    python tools/build_site.py --mathjax build/site-deps/node_modules/mathjax [--out site]

Nothing is executed: each ``notebooks/NN_*.ipynb`` is converted as stored, with its image
outputs embedded as data URIs, into ``<out>/<stem>.html``. ``<out>/index.html`` is the landing
page: what the paper claims (``tools/site_template/claims.md``), the generated reproduction
report ``data/reproduction_report.md``, and the reading order, whose one-line descriptions are
taken from each notebook's first markdown cell. A figure's alt text, which
``wavenb.plotting.show_figure`` stores in the output's ``image/png`` metadata, becomes the
``alt`` attribute of its ``<img>`` (``tools/site_template/notebook.html.j2``; the stock template
drops it); images without one are listed on standard error. MathJax 3 is copied into
``<out>/mathjax/``, and the build fails if any page would still load a script, style sheet,
font or image from the network.  ``<out>`` is replaced as a whole: nothing else is kept there
(the browser test writes its screenshots to ``build/screenshots/``, outside the site).
"""

from __future__ import annotations

import argparse
import html
import json
import re
import shutil
import sys
import tomllib
from dataclasses import dataclass
from pathlib import Path

import jinja2
import nbformat
from nbconvert import HTMLExporter
from nbconvert.filters.markdown_mistune import markdown2html_mistune

ROOT = Path(__file__).resolve().parents[1]
TEMPLATES = Path(__file__).resolve().parent / "site_template"
NOTEBOOK_GLOB = "[0-9][0-9]*_*.ipynb"  # also 05a_…, 05b_…
MATHJAX_ENTRY = "tex-svg-full.js"  # every TeX extension built in: no on-demand loading
FALLBACK_TITLE = "A wave-based controller design for general flexible structures"


@dataclass
class NotebookEntry:
    path: Path
    stem: str
    href: str
    title: str
    summary_html: str


# ----------------------------------------------------------------------------------------------
# Text taken from the notebooks
# ----------------------------------------------------------------------------------------------

_MATH = re.compile(r"\$\$.+?\$\$|\$[^$]+?\$", re.S)
# A sentence ends at . ! ? or : followed by white space, except after common abbreviations.
_SENTENCE_END = re.compile(r"(?<!\beq)(?<!\beqs)(?<!\be\.g)(?<!\bi\.e)(?<!\bcf)(?<!\bFig)"
                           r"[.!?:](?=\s|$)")


def first_heading_and_paragraph(nb: nbformat.NotebookNode) -> tuple[str, str]:
    """The first markdown heading and the first prose paragraph after it."""
    for cell in nb.cells:
        if cell.cell_type != "markdown" or not cell.source.strip():
            continue
        heading, paragraph, lines = "", "", cell.source.splitlines()
        i = 0
        while i < len(lines):
            line = lines[i].strip()
            if not line:
                i += 1
            elif line.startswith("#") and not heading:
                heading = line.lstrip("#").strip()
                i += 1
            else:
                block = []
                while i < len(lines) and lines[i].strip():
                    block.append(lines[i].strip())
                    i += 1
                paragraph = " ".join(block)
                break
        return heading, paragraph
    return "", ""


def first_sentence(paragraph: str) -> str:
    """The paragraph's first sentence, never split inside maths; an unfinished end gets '…'."""
    masked = _MATH.sub(lambda m: "M" * len(m.group()), paragraph)
    match = _SENTENCE_END.search(masked)
    if match is None:
        return paragraph.rstrip() + " …"
    sentence = paragraph[: match.start()].rstrip()
    return sentence + ("…" if match.group() == ":" else ".")


def short_title(stem: str, heading: str) -> str:
    """The heading without a leading 'NN —' that repeats the notebook's number."""
    number = stem.split("_", 1)[0]
    title = re.sub(rf"^{re.escape(number)}\s*[—–:-]\s*", "", heading).strip()
    return title or stem


def paper_title() -> str:
    """The paper's title as pyproject.toml's description quotes it."""
    try:
        description = tomllib.loads((ROOT / "pyproject.toml").read_text("utf-8"))["project"][
            "description"]
    except (OSError, KeyError, tomllib.TOMLDecodeError):
        return FALLBACK_TITLE
    quoted = re.search(r"['‘“\"](.+?)['’”\"]", description)
    return quoted.group(1) if quoted else FALLBACK_TITLE


# ----------------------------------------------------------------------------------------------
# Offline check
# ----------------------------------------------------------------------------------------------

# Attributes and CSS forms through which a browser fetches something when the page loads.
# (<a href> is a link a reader may follow, not a load, so it is allowed to point anywhere.)
_LOADING_REFS = [
    re.compile(r"<(?:script|img|iframe|source|audio|video|embed|input)\b[^>]*?\bsrc\s*=\s*"
               r"[\"']?\s*((?:https?:)?//[^\"'\s>]+)", re.I),
    re.compile(r"<link\b[^>]*?\bhref\s*=\s*[\"']?\s*((?:https?:)?//[^\"'\s>]+)", re.I),
    re.compile(r"<object\b[^>]*?\bdata\s*=\s*[\"']?\s*((?:https?:)?//[^\"'\s>]+)", re.I),
    re.compile(r"url\(\s*[\"']?\s*((?:https?:)?//[^\"')\s]+)", re.I),
    re.compile(r"@import\s+[\"']((?:https?:)?//[^\"']+)", re.I),
    re.compile(r"\bimport\(\s*[\"']((?:https?:)?//[^\"']+)", re.I),
]


def external_loads(page_html: str) -> list[str]:
    """URLs on other hosts that the page would load by itself."""
    found: list[str] = []
    for pattern in _LOADING_REFS:
        found += pattern.findall(page_html)
    return sorted(set(found))


# ----------------------------------------------------------------------------------------------
# Build
# ----------------------------------------------------------------------------------------------


_STYLE = re.compile(r"(<style\b[^>]*>)(.*?)(</style>)", re.S | re.I)
_CSS_COMMENT = re.compile(r"/\*.*?\*/", re.S)


def strip_css_comments(page_html: str) -> str:
    """Drop comments from inline style sheets (JupyterLab's cite design sources by URL there)."""
    return _STYLE.sub(lambda m: m.group(1) + _CSS_COMMENT.sub("", m.group(2)) + m.group(3),
                      page_html)


# nbconvert writes this placeholder into every <img> that has no alt attribute of its own.
_NO_ALT = "No description has been provided for this image"


def missing_alt_text(page_html: str) -> int:
    """How many images of a page lack a real text alternative (alt empty or nbconvert's stub)."""
    alts = re.findall(r"<img\b[^>]*?\balt\s*=\s*\"([^\"]*)\"", page_html, flags=re.I | re.S)
    images = len(re.findall(r"<img\b", page_html, flags=re.I))
    return images - sum(1 for a in alts if a.strip() and a != _NO_ALT)


# A power of s as the reproduction report prints it in plain text: "s^-1.5", "s^3", "s^0".
_POWER_OF_S = re.compile(r"\bs\^(-?\d+(?:\.\d+)?)")


def typeset_powers(report_html: str) -> str:
    """Set the report's plain-text powers of ``s`` as superscripts: ``s^-1.5`` → s⁻¹·⁵.

    The report is Markdown that the README quotes verbatim, so it keeps ``s^-1.5``; on the
    site it is shown as ``<i>s</i><sup>−1.5</sup>`` (with a real minus sign).

    >>> typeset_powers("<td>5.0e-4 s^-1.5</td><td>1 s^0</td>")
    '<td>5.0e-4 <i>s</i><sup>−1.5</sup></td><td>1 <i>s</i><sup>0</sup></td>'
    """
    return _POWER_OF_S.sub(lambda m: f"<i>s</i><sup>{m.group(1).replace('-', '−')}</sup>",
                           report_html)


def discover(notebook_dir: Path) -> list[Path]:
    return sorted(notebook_dir.glob(NOTEBOOK_GLOB))


def copy_mathjax(mathjax_pkg: Path, out: Path) -> str:
    """Copy the npm package's es5/ build to <out>/mathjax/; return the MathJax version."""
    es5 = mathjax_pkg / "es5"
    if not (es5 / MATHJAX_ENTRY).is_file():
        sys.exit(f"build_site: {es5 / MATHJAX_ENTRY} not found (make installs it with npm)")
    target = out / "mathjax"
    shutil.copytree(es5, target)
    for name in ("LICENSE", "package.json"):
        if (mathjax_pkg / name).is_file():
            shutil.copy2(mathjax_pkg / name, target / name)
    return json.loads((mathjax_pkg / "package.json").read_text("utf-8")).get("version", "3")


def build(notebook_dir: Path, report: Path, mathjax_pkg: Path, out: Path) -> list[Path]:
    notebooks = discover(notebook_dir)
    if not notebooks:
        sys.exit(f"build_site: no {NOTEBOOK_GLOB} in {notebook_dir}")
    if out.exists():
        shutil.rmtree(out)
    out.mkdir(parents=True)
    mathjax_version = copy_mathjax(mathjax_pkg, out)

    exporter = HTMLExporter(template_name="lab", extra_template_paths=[str(TEMPLATES)])
    exporter.template_file = "notebook.html.j2"
    exporter.exclude_anchor_links = True

    nbs = [nbformat.read(path, as_version=4) for path in notebooks]
    entries: list[NotebookEntry] = []
    for path, nb in zip(notebooks, nbs, strict=True):
        heading, paragraph = first_heading_and_paragraph(nb)
        entries.append(NotebookEntry(
            path=path, stem=path.stem, href=f"{path.stem}.html",
            title=short_title(path.stem, heading),
            summary_html=markdown2html_mistune(first_sentence(paragraph)) if paragraph else "",
        ))

    written: list[Path] = []
    for k, (entry, nb) in enumerate(zip(entries, nbs, strict=True)):
        nav = {
            "index": "index.html",
            "prev": {"href": entries[k - 1].href, "stem": entries[k - 1].stem} if k else None,
            "next": ({"href": entries[k + 1].href, "stem": entries[k + 1].stem}
                     if k + 1 < len(entries) else None),
        }
        resources = {
            "metadata": {"name": f"{entry.stem} — wavenb", "path": str(entry.path.parent)},
            "wavenb_nav": nav,
            "wavenb_mathjax_src": f"mathjax/{MATHJAX_ENTRY}",
        }
        body, _ = exporter.from_notebook_node(nb, resources=resources)
        written.append(out / entry.href)
        written[-1].write_text(strip_css_comments(body), encoding="utf-8")

    env = jinja2.Environment(loader=jinja2.FileSystemLoader(TEMPLATES), autoescape=False,
                             keep_trailing_newline=True)
    report_sources = [e for e, nb in zip(entries, nbs, strict=True) if "reproduction_report" in
                      "".join(c.source for c in nb.cells if c.cell_type == "code")]
    report_html = (typeset_powers(markdown2html_mistune(report.read_text("utf-8")))
                   if report.is_file()
                   else f"<p><strong>{html.escape(report.name)} is missing: "
                        "run the notebooks (make workbook).</strong></p>")
    index = env.get_template("landing.html.j2").render(
        paper_title=html.escape(paper_title()),
        claims_html=markdown2html_mistune((TEMPLATES / "claims.md").read_text("utf-8")),
        report_html=report_html,
        report_sources=report_sources,
        notebooks=entries,
        mathjax_version=html.escape(mathjax_version),
        resources={"wavenb_mathjax_src": f"mathjax/{MATHJAX_ENTRY}"},
    )
    written.append(out / "index.html")
    written[-1].write_text(index, encoding="utf-8")

    no_alt = {p.name: n for p in written if (n := missing_alt_text(p.read_text("utf-8")))}
    if no_alt:
        print("build_site: images without alt text (show them with plotting.show_figure): "
              + ", ".join(f"{name} {n}" for name, n in no_alt.items()), file=sys.stderr)
    bad = {p.name: urls for p in written if (urls := external_loads(p.read_text("utf-8")))}
    if bad:
        sys.exit("build_site: pages would load from the network:\n" + "\n".join(
            f"  {name}: {', '.join(urls)}" for name, urls in bad.items()))
    return written


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--mathjax", type=Path, required=True,
                        help="the installed npm package folder node_modules/mathjax")
    parser.add_argument("--notebooks", type=Path, default=ROOT / "notebooks")
    parser.add_argument("--report", type=Path, default=ROOT / "data" / "reproduction_report.md")
    parser.add_argument("--out", type=Path, default=ROOT / "site")
    args = parser.parse_args(argv)
    written = build(args.notebooks.resolve(), args.report.resolve(), args.mathjax.resolve(),
                    args.out.resolve())
    print(f"build_site: wrote {len(written)} pages to {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
