"""Static checks of the stored notebooks: what nbval compares must be stable and clean."""

import json
import re
from pathlib import Path

import pytest

from wavenb.paper import repo_root

NOTEBOOKS = sorted((repo_root() / "notebooks").glob("[0-9][0-9]*_*.ipynb"))


def _outputs(path: Path):
    nb = json.loads(path.read_text(encoding="utf-8"))
    for cell in nb["cells"]:
        if cell["cell_type"] == "code":
            yield cell, cell.get("outputs", [])


def _text(output) -> str:
    text = output.get("text", "")
    plain = output.get("data", {}).get("text/plain", "")
    return "".join(text) + "".join(plain)


def test_there_are_notebooks() -> None:
    assert len(NOTEBOOKS) >= 7


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_kernel_is_python3(path: Path) -> None:
    nb = json.loads(path.read_text(encoding="utf-8"))
    assert nb["metadata"]["kernelspec"]["name"] == "python3"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_stored_outputs_are_stable(path: Path) -> None:
    cells = list(_outputs(path))
    assert any(outs for _, outs in cells), "no stored outputs: nbval would compare nothing"
    for cell, outs in cells:
        for a, b in zip(outs, outs[1:], strict=False):
            # A kernel splits printed text into stream messages by timing; stored notebooks
            # must have them merged (make workbook does) or reruns differ byte for byte.
            assert not (a["output_type"] == b["output_type"] == "stream"
                        and a["name"] == b["name"]), f"unmerged stream output in {cell['id']}"
        for out in outs:
            text = _text(out)
            assert out["output_type"] != "error", f"stored error in {cell['id']}"
            assert "Traceback" not in text
            assert not re.search(r"np\.(float|complex|int)\d*\(", text), "NumPy scalar repr"
            assert not re.search(r" at 0x[0-9a-f]+", text), "memory address in an output"
            if out.get("name") == "stderr":
                assert "Warning" not in text, f"warning stored in {cell['id']}"

