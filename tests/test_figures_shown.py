"""Every saved figure is displayed once, as the stored PNG itself, with alt text.

Read statically from the stored notebooks (nothing is executed): nbval cannot catch a figure
that is saved but not shown, because images are not compared and the ``<Figure size …>``
text is sanitised.  For each ``figures/*.png``:

- exactly one ``image/png`` output in all of ``notebooks/NN_*.ipynb`` has exactly its bytes
  (``plotting.show_figure`` displays the saved file, so a re-rendered or stale image fails);
- that output carries an ``alt`` of at least eight words in ``output.metadata["image/png"]``.

For each notebook: no output is a bare ``<Figure size …>`` text (a figure left undisplayed),
every ``image/png`` output has such alt text, and no code cell saves a figure with
``save_figure`` (which shows nothing) instead of ``show_figure``.  The unstable
non-collocated loop's frequency response, removed from notebook 11, stays removed.
"""

from __future__ import annotations

import base64
import json
import sys
from pathlib import Path

import pytest

from wavenb.paper import repo_root

ROOT = repo_root()
NOTEBOOKS = sorted((ROOT / "notebooks").glob("[0-9][0-9]*_*.ipynb"))
FIGURES = sorted((ROOT / "figures").glob("*.png"))


def _outputs(path: Path):
    nb = json.loads(path.read_text(encoding="utf-8"))
    for k, cell in enumerate(nb["cells"]):
        for out in cell.get("outputs", []):
            yield k, out


def _text(value) -> str:
    return "".join(value) if isinstance(value, list) else str(value)


def _png_outputs() -> list[tuple[str, int, bytes, dict]]:
    found = []
    for path in NOTEBOOKS:
        for k, out in _outputs(path):
            data = out.get("data", {})
            if "image/png" in data:
                png = base64.b64decode(_text(data["image/png"]))
                meta = out.get("metadata", {}).get("image/png", {})
                found.append((path.name, k, png, meta))
    return found


PNGS = _png_outputs()


def test_there_are_notebooks_and_figures() -> None:
    assert len(NOTEBOOKS) >= 8, f"notebooks missing: {[p.name for p in NOTEBOOKS]}"
    assert len(FIGURES) >= 3, f"figures missing: {[p.name for p in FIGURES]}"


@pytest.mark.parametrize("figure", FIGURES, ids=[p.stem for p in FIGURES])
def test_each_saved_figure_is_shown_once_with_alt_text(figure: Path) -> None:
    assert figure.with_suffix(".pdf").is_file(), f"{figure.name} has no PDF beside it"
    stored = figure.read_bytes()
    shown = [(nb, k, meta) for nb, k, png, meta in PNGS if png == stored]
    assert len(shown) == 1, (
        f"{figure.name} is displayed {len(shown)} times as its stored bytes "
        f"({[(nb, k) for nb, k, _ in shown]}); use plotting.show_figure(fig, stem, alt=...)")
    nb, k, meta = shown[0]
    alt = meta.get("alt", "")
    assert isinstance(alt, str) and len(alt.split()) >= 8, (
        f"{figure.name} ({nb}, cell {k}) has no real alt text")


@pytest.mark.parametrize("notebook", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_no_figure_is_left_undisplayed_or_without_alt(notebook: Path) -> None:
    for k, out in _outputs(notebook):
        data = out.get("data", {})
        plain = _text(data.get("text/plain", ""))
        assert not ("image/png" not in data and plain.startswith("<Figure size")), (
            f"{notebook.name}, cell {k}: a figure is printed as text, not displayed")
        if "image/png" in data:
            alt = out.get("metadata", {}).get("image/png", {}).get("alt", "")
            assert len(str(alt).split()) >= 8, (
                f"{notebook.name}, cell {k}: image/png without real alt text")
    nb = json.loads(notebook.read_text(encoding="utf-8"))
    for k, cell in enumerate(nb["cells"]):
        if cell["cell_type"] == "code":
            assert "save_figure(" not in _text(cell["source"]), (
                f"{notebook.name}, cell {k}: saved without display; use plotting.show_figure")


def test_removed_noncollocated_frequency_response_stays_removed() -> None:
    """The unstable non-collocated loop has no steady state: its FRF figure must not come back."""
    assert not (ROOT / "figures" / "noncollocated_closed_loop.png").exists()
    text = (ROOT / "notebooks" / "11_generality.ipynb").read_text(encoding="utf-8")
    assert "noncollocated_closed_loop" not in text
    assert "UNSTABLE" in text  # the verdict is printed


def test_site_template_writes_the_alt_text() -> None:
    """tools/build_site.py's page template turns the image/png metadata's alt into <img alt>."""
    import importlib.util

    import nbformat

    spec = importlib.util.spec_from_file_location("build_site", ROOT / "tools" / "build_site.py")
    build_site = importlib.util.module_from_spec(spec)
    sys.modules.setdefault("build_site", build_site)  # dataclasses look their module up
    spec.loader.exec_module(build_site)
    png = base64.b64encode(FIGURES[0].read_bytes()).decode()
    cell = nbformat.v4.new_code_cell("show()")
    cell.outputs = [nbformat.v4.new_output("display_data", data={"image/png": png},
                                           metadata={"image/png": {"alt": "a <test> figure"}}),
                    nbformat.v4.new_output("display_data", data={"image/png": png})]
    nb = nbformat.v4.new_notebook(cells=[cell])
    exporter = build_site.HTMLExporter(template_name="lab",
                                       extra_template_paths=[str(build_site.TEMPLATES)])
    exporter.template_file = "notebook.html.j2"
    resources = {"wavenb_nav": {"index": "index.html", "prev": None, "next": None},
                 "wavenb_mathjax_src": "mathjax/x.js"}
    page, _ = exporter.from_notebook_node(nb, resources=resources)
    assert 'alt="a &lt;test&gt; figure"' in page
    assert build_site.missing_alt_text(page) == 1
