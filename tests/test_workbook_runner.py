"""``make workbook``'s runner writes notebooks atomically, and Ctrl-C stops it cleanly.

Each case executes a tiny notebook with ``tools/execute_notebook.py`` in a subprocess: a
failing cell and an interrupt must leave the notebook byte-for-byte unchanged, with no
temporary file beside it, and a non-zero exit.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import nbformat
import pytest

from wavenb.paper.datafiles import deps_makefile, notebook_order, start_order
from wavenb.paper.paths import repo_root

ROOT = repo_root()
RUNNER = ROOT / "tools" / "execute_notebook.py"


def _notebook(tmp_path: Path, source: str) -> Path:
    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_code_cell("x = 6 * 7\nprint(x)"), nbformat.v4.new_code_cell(source)]
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3",
                                 "language": "python"}
    path = tmp_path / "case.ipynb"
    nbformat.write(nb, path)
    return path


def _run(path: Path, *args: str, **kwargs) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, str(RUNNER), str(path), *args], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, start_new_session=True, **kwargs)


def test_success_writes_outputs(tmp_path):
    # The kernel renders figures (WAVENB_OUTPUTS=write) even when the caller exported
    # 'check', as make test does for nbval.
    # The stored notebook had no outputs, so it was not reproduced: no nbval stamp.
    path = _notebook(tmp_path, "import os\nprint(os.environ.get('WAVENB_OUTPUTS'))")
    stamp = tmp_path.parent / f"{tmp_path.name}-stamp"
    proc = _run(path, "--reproduced", str(stamp), env=dict(os.environ, WAVENB_OUTPUTS="check"))
    out, err = proc.communicate(timeout=120)
    assert proc.returncode == 0, err
    assert "executed in" in out and "reproduced" not in out
    nb = nbformat.read(path, as_version=4)
    assert nb.cells[0].outputs[0]["text"] == "42\n"
    assert nb.cells[1].outputs[0]["text"] == "write\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["case.ipynb"]
    assert not stamp.exists()


def test_failing_cell_leaves_the_notebook_unchanged(tmp_path):
    path = _notebook(tmp_path, "1 / 0")
    before = path.read_bytes()
    proc = _run(path)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 1
    assert "a cell failed; the notebook is unchanged" in err
    assert path.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["case.ipynb"]


def test_ctrl_c_stops_with_non_zero_exit_and_changes_nothing(tmp_path, tmp_path_factory):
    # The sleeping cell first leaves a marker outside the notebook's folder; once it is there
    # the whole process group is interrupted, as a terminal's Ctrl-C would.  (A fixed wait
    # of 6 s could end before the kernel had started on a loaded machine.)
    # The runner's temporary folder is a private one: after Ctrl-C it must hold no
    # wavenb-kernel-* folder, no socket and no connection file (issue 28).
    marker = tmp_path_factory.mktemp("marker") / "sleeping"
    temporary = tmp_path_factory.mktemp("runner-tmp")
    path = _notebook(tmp_path, f"import pathlib, time\npathlib.Path({str(marker)!r}).touch()\n"
                               "time.sleep(60)")
    before = path.read_bytes()
    proc = _run(path, env={**os.environ, "TMPDIR": str(temporary)})
    deadline = time.monotonic() + 120
    while not marker.exists():
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() < deadline, "the kernel never reached the sleeping cell"
        time.sleep(0.1)
    os.killpg(proc.pid, signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode != 0
    assert "the notebook is unchanged" in err
    assert path.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["case.ipynb"]
    left = sorted(p.name for p in temporary.iterdir())
    assert left == [], left  # no wavenb-kernel-* folder, no kernel-*.json


def test_runner_refuses_a_missing_notebook(tmp_path):
    proc = _run(tmp_path / "absent.ipynb")
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 2
    assert "no such notebook" in err


def test_deps_makefile_is_current():
    stored = (ROOT / "notebooks" / "deps.mk").read_text(encoding="utf-8")
    assert stored == deps_makefile(), "notebooks/deps.mk is stale: run 'make deps'"


def test_every_dependency_is_a_notebook():
    stems = {p.stem for p in (ROOT / "notebooks").glob("[0-9][0-9]*_*.ipynb")}
    for nb, deps in notebook_order().items():
        assert nb in stems, f"{nb} is in the data-file registry but is not a notebook"
        assert set(deps) <= stems, f"{nb} depends on {set(deps) - stems}, not notebooks"


@pytest.mark.parametrize("line", [ln for ln in deps_makefile().splitlines()
                                  if not ln.startswith(("#", "NB_FIRST = ", "NB_WAITING = "))])
def test_deps_lines_have_the_make_shape(line):
    target, _, prereqs = line.partition(": ")
    assert target.startswith("$(NB)") and prereqs
    assert all(p.startswith("$(NB)") for p in prereqs.split())


def _make_env() -> dict[str, str]:
    """This environment without the calling make's flags and settings (make test FORCE=1
    exports FORCE to its recipes and passes it on in MAKEFLAGS)."""
    return {k: v for k, v in os.environ.items()
            if k not in {"MAKEFLAGS", "MFLAGS", "MAKELEVEL", "MAKEOVERRIDES", "FORCE", "CPU",
                         "JOBS", "TEST_JOBS", "INSTALL", "WB_STAMPS", "NBV_STAMPS"}}


def _dry_output(*args: str) -> str:
    """What a dry run of make prints (its recipes, sub-makes included)."""
    return subprocess.run(["make", "-n", "--no-print-directory", "-o", ".venv/.installed",
                           *args], cwd=ROOT, capture_output=True, text=True, check=True,
                          env=_make_env()).stdout


def _dry_run(*args: str) -> list[str]:
    """The notebooks a dry run of make would execute, in the order make starts them."""
    return [Path(line.split("tools/execute_notebook.py ")[1].split()[0]).stem
            for line in _dry_output(*args).splitlines() if "tools/execute_notebook.py " in line]


def test_the_waited_for_notebooks_start_first_and_in_a_valid_order():
    # Every notebook another waits for is in start_order, each after all it depends on, and
    # the dry run of make workbook (FORCE=1: every notebook) starts them first, in that order.
    order = notebook_order()
    first = start_order()
    assert set(first) == {dep for deps in order.values() for dep in deps}
    for k, nb in enumerate(first):
        assert set(order.get(nb, ())) <= set(first[:k]), nb
    stems = _dry_run("workbook", "FORCE=1", "JOBS=1")
    assert stems[:len(first)] == list(first), stems
    assert sorted(stems) == sorted(
        p.stem for p in (ROOT / "notebooks").glob("[0-9][0-9]*_*.ipynb"))


def test_the_tied_notebooks_and_the_free_ones_are_two_groups():
    # make workbook runs the notebooks that data files tie together in one sub-make (the
    # chain first) and all the others in another; with one job slot the tied group goes first
    order = notebook_order()
    tied = set(start_order()) | set(order)
    stems = _dry_run("workbook", "FORCE=1", "JOBS=1")
    assert set(stems[:len(tied)]) == tied, stems
    free = stems[len(tied):]
    assert free and not set(free) & tied
    assert not any(set(deps) & set(free) for deps in order.values())
    dry = _dry_output("workbook", "FORCE=1")
    assert dry.count("--output-sync=target") == 2, dry   # the two groups' sub-makes


def test_workbook_skips_a_notebook_whose_inputs_are_older_than_its_stamp(tmp_path):
    # With every stamp newer than every input, make workbook executes nothing; a notebook
    # made newer than its stamp is executed again, with the notebooks that read its data
    # (05a writes the scattering data that 05b and, through them, 06 and the rest read).
    stamps = tmp_path / "stamps"
    stamps.mkdir()
    notebooks = sorted((ROOT / "notebooks").glob("[0-9][0-9]*_*.ipynb"))
    for nb in notebooks:
        (stamps / nb.stem).touch()
    future = time.time() + 3600
    for nb in notebooks:
        os.utime(stamps / nb.stem, (future, future))
    assert _dry_run("workbook", "JOBS=1", f"WB_STAMPS={stamps}") == []
    os.utime(stamps / "05b_fit_reproduction", (0, 0))
    rerun = _dry_run("workbook", "JOBS=1", f"WB_STAMPS={stamps}")
    assert rerun[0] == "05b_fit_reproduction"
    downstream = {nb for nb, deps in notebook_order().items()
                  if "06_hinf_compensator" in deps} | {"06_hinf_compensator"}
    assert set(rerun) == {"05b_fit_reproduction"} | downstream, rerun


def _stale(stamps: Path) -> list[str]:
    """The notebooks make test would check with nbval, given the stamps in ``stamps``."""
    out = subprocess.run(["make", "-s", "--no-print-directory", "nbval-stale",
                          f"NBV_STAMPS={stamps}"], cwd=ROOT, capture_output=True, text=True,
                         check=True, env=_make_env()).stdout
    return [Path(line).stem for line in out.split()]


def test_make_test_checks_only_the_notebooks_changed_since_they_passed(tmp_path):
    notebooks = sorted(p.stem for p in (ROOT / "notebooks").glob("[0-9][0-9]*_*.ipynb"))
    assert _stale(tmp_path) == notebooks  # no stamps, as in a fresh clone: every notebook
    future = time.time() + 3600
    for nb in notebooks:
        (tmp_path / nb).touch()
        os.utime(tmp_path / nb, (future, future))
    assert _stale(tmp_path) == []
    os.utime(tmp_path / "09_time_domain", (0, 0))  # older than its notebook and the code
    assert _stale(tmp_path) == ["09_time_domain"]
