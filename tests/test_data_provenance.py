"""Every data file states its units and its provenance, and the notebooks write them that way.

The registry :data:`wavenb.paper.datafiles.DATA_FILES` is the one list of data files; these
tests hold the files in ``data/`` and the notebooks' code to it.  A missing file fails.
"""

from __future__ import annotations

import json
import re

import nbformat
import pytest

from wavenb import __version__
from wavenb import io as wio
from wavenb.paper.datafiles import DATA_FILES, lock_hash, provenance, save_data
from wavenb.paper.paths import repo_root

ROOT = repo_root()
NOTEBOOKS = {p.stem: p for p in sorted((ROOT / "notebooks").glob("[0-9][0-9]*_*.ipynb"))}


def _record_of(name: str) -> dict:
    entry = DATA_FILES[name]
    if name.endswith(".csv"):
        return wio.read_json(entry.meta_path)
    if name.endswith(".json"):
        return wio.read_json(entry.path)["provenance"]
    text = entry.path.read_text(encoding="utf-8")
    m = re.search(r"<!-- provenance: (\{.*\}) -->\n\Z", text)
    assert m, f"{name} does not end with its provenance comment"
    return json.loads(m.group(1))


@pytest.mark.parametrize("name", sorted(DATA_FILES))
def test_data_file_carries_its_provenance(name):
    entry = DATA_FILES[name]
    assert entry.path.is_file(), f"data/{name} is missing: run make workbook"
    record = _record_of(name)
    assert record == provenance(name, entry.writers[-1])
    assert record["wavenb_version"] == __version__
    assert record["lock"] == lock_hash(), f"data/{name} predates the lock: run make workbook"


@pytest.mark.parametrize("name", sorted(n for n in DATA_FILES if n.endswith(".csv")))
def test_csv_columns_are_the_registered_ones_with_units(name):
    header = DATA_FILES[name].path.read_text(encoding="ascii").splitlines()[0].split(",")
    assert header == list(DATA_FILES[name].units)
    assert all(DATA_FILES[name].units[c] for c in header)


def test_no_stray_files_in_data():
    expected = {n for n in DATA_FILES} | {f"{n}.meta.json" for n in DATA_FILES
                                          if n.endswith(".csv")}
    present = {p.name for p in (ROOT / "data").iterdir() if p.is_file()}
    assert present == expected


_MENTION = re.compile(r"""data_path\(\s*["']([^"']+)["']\s*\)|save_data\(\s*["']([^"']+)["']""")
_SAVE = re.compile(r"""save_data\(\s*["']([^"']+)["'].*?notebook\s*=\s*["']([^"']+)["']""",
                   re.DOTALL)


def _code(stem: str) -> str:
    nb = nbformat.read(NOTEBOOKS[stem], as_version=4)
    return "\n".join(c.source for c in nb.cells if c.cell_type == "code")


@pytest.mark.parametrize("stem", sorted(NOTEBOOKS))
def test_notebook_reads_and_writes_what_the_registry_says(stem):
    code = _code(stem)
    mentioned = {a or b for a, b in _MENTION.findall(code)}
    saved = dict(_SAVE.findall(code))
    writes = {n for n, e in DATA_FILES.items() if stem in e.writers}
    reads = {n for n, e in DATA_FILES.items() if stem in e.readers}
    assert set(saved) == writes, f"{stem} saves {sorted(saved)}, registry says {sorted(writes)}"
    assert all(nb == stem for nb in saved.values()), f"{stem} saves under another name"
    assert mentioned - writes == reads, (
        f"{stem} reads {sorted(mentioned - writes)}, registry says {sorted(reads)}")
    assert not re.search(r"wio\.write_(csv|json)\(\s*paper\.data_path", code), (
        f"{stem} writes a data file without its provenance: use paper.save_data")


def test_registered_notebooks_exist():
    for entry in DATA_FILES.values():
        for stem in entry.writers + entry.readers:
            assert stem in NOTEBOOKS, f"{entry.name}: no notebook {stem}"


def test_save_data_refuses_unregistered_names_and_writers(tmp_path):
    with pytest.raises(ValueError, match="name must be one of the workbook's data files"):
        save_data("other.csv", {"freq_hz": [1.0]}, notebook="02_waves_figure4")
    with pytest.raises(ValueError, match="notebook must be a writer of fig4_eigenvalues.csv"):
        save_data("fig4_eigenvalues.csv", {"freq_hz": [1.0]}, notebook="03_real_jordan")
    with pytest.raises(ValueError, match="must have the columns"):
        save_data("fig4_eigenvalues.csv", {"freq_hz": [1.0]}, notebook="02_waves_figure4")


def test_save_data_in_check_mode_writes_nothing_but_still_checks(monkeypatch):
    """Under WAVENB_OUTPUTS=check (make test) no data file changes, and bad content is refused."""
    monkeypatch.setenv(wio.OUTPUTS_VARIABLE, "check")
    entry = DATA_FILES["fig4_eigenvalues.csv"]
    before = entry.path.read_bytes(), entry.meta_path.read_bytes()
    columns = {name: [1.0] for name in entry.units}
    assert save_data("fig4_eigenvalues.csv", columns, notebook="02_waves_figure4") == entry.path
    assert (entry.path.read_bytes(), entry.meta_path.read_bytes()) == before
    with pytest.raises(ValueError, match="must have the columns"):
        save_data("fig4_eigenvalues.csv", {"freq_hz": [1.0]}, notebook="02_waves_figure4")
    with pytest.raises(ValueError, match=r"Out of range float values are not JSON compliant"):
        save_data("stability_summary.json", {"x": float("nan")},
                  notebook=_writer("stability_summary.json"))
    report = DATA_FILES["reproduction_report.md"]
    before = report.path.read_bytes()
    save_data("reproduction_report.md", "# nothing", notebook=_writer("reproduction_report.md"))
    assert report.path.read_bytes() == before


def _writer(name):
    return DATA_FILES[name].writers[0]
