"""Notebooks 09–11 publish every saved figure exactly once, as the saved PNG, with alt text."""

import base64
import json
import re
from pathlib import Path

import pytest

from wavenb.paper import repo_root

ROOT = repo_root()
NOTEBOOKS = [ROOT / "notebooks" / name for name in
             ("09_time_domain.ipynb", "10_statespace_hinf.ipynb", "11_generality.ipynb")]
SHOW = re.compile(r"show_figure\(\s*fig\s*,\s*\"([^\"]+)\"")


def _cells(path: Path):
    nb = json.loads(path.read_text(encoding="utf-8"))
    return [c for c in nb["cells"] if c["cell_type"] == "code"]


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_every_figure_is_shown_once_as_the_saved_png(path: Path) -> None:
    stems = []
    for cell in _cells(path):
        source = "".join(cell["source"])
        assert "save_figure(" not in source, "save without display: use plotting.show_figure"
        assert not re.search(r"^fig\s*$", source, re.M), "a bare `fig` displays a second copy"
        shown = SHOW.findall(source)
        images = [o for o in cell["outputs"] if "image/png" in o.get("data", {})]
        assert len(images) == len(shown), f"{len(shown)} figures saved, {len(images)} displayed"
        for stem, out in zip(shown, images, strict=True):
            png = ROOT / "figures" / f"{stem}.png"
            assert png.is_file(), f"missing {png}"
            assert (ROOT / "figures" / f"{stem}.pdf").is_file()
            assert base64.b64decode(out["data"]["image/png"]) == png.read_bytes(), \
                f"displayed image is not figures/{stem}.png"
            alt = out.get("metadata", {}).get("image/png", {}).get("alt", "")
            assert len(alt.split()) >= 8, f"no real alt text for {stem}"
        for out in cell["outputs"]:
            text = "".join(out.get("data", {}).get("text/plain", "")) + "".join(out.get("text", ""))
            assert "<Figure size" not in text, "a figure shown as text only"
        stems += shown
    assert stems, "no figure at all"
    assert len(stems) == len(set(stems)), "a stem is saved twice"


def test_removed_noncollocated_frequency_response_stays_removed() -> None:
    """The unstable non-collocated loop has no steady state: its FRF figure must not come back."""
    assert not (ROOT / "figures" / "noncollocated_closed_loop.png").exists()
    text = NOTEBOOKS[2].read_text(encoding="utf-8")
    assert "noncollocated_closed_loop" not in text
    assert "UNSTABLE" in text  # the verdict is printed
