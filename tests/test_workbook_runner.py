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


def _run(path: Path, **kwargs) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, str(RUNNER), str(path)], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, start_new_session=True, **kwargs)


def test_success_writes_outputs(tmp_path):
    # The kernel renders figures (WAVENB_OUTPUTS=write) even when the caller exported
    # 'check', as make test does for nbval.
    path = _notebook(tmp_path, "import os\nprint(os.environ.get('WAVENB_OUTPUTS'))")
    proc = _run(path, env=dict(os.environ, WAVENB_OUTPUTS="check"))
    out, err = proc.communicate(timeout=120)
    assert proc.returncode == 0, err
    assert "executed in" in out
    nb = nbformat.read(path, as_version=4)
    assert nb.cells[0].outputs[0]["text"] == "42\n"
    assert nb.cells[1].outputs[0]["text"] == "write\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["case.ipynb"]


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


@pytest.mark.parametrize("line", [ln for ln in deps_makefile().splitlines()[3:]
                                  if not ln.startswith(("#", "NB_FIRST = "))])
def test_deps_lines_have_the_make_shape(line):
    target, _, prereqs = line.partition(": ")
    assert target.startswith("nb-") and prereqs
    assert all(p.startswith("nb-") for p in prereqs.split())


def test_the_waited_for_notebooks_start_first_and_in_a_valid_order():
    # Every notebook another waits for is in start_order, each after all it depends on, and
    # the dry run of make workbook runs them first, one after another as a single job
    # (nb-first), before every other notebook.
    order = notebook_order()
    first = start_order()
    assert set(first) == {dep for deps in order.values() for dep in deps}
    for k, nb in enumerate(first):
        assert set(order.get(nb, ())) <= set(first[:k]), nb
    dry = subprocess.run(["make", "-n", "-o", ".venv/.installed", "workbook", "JOBS=1"],
                         cwd=ROOT, capture_output=True, text=True, check=True,
                         env={**os.environ, "WAVENB_KERNEL_SERVER": "off"}).stdout
    jobs = []  # the notebooks of each job, in the order make starts the jobs
    for line in dry.splitlines():
        if "tools/execute_notebook.py " not in line:
            continue
        if line.startswith("for nb in "):
            jobs.append(line.removeprefix("for nb in ").split(";")[0].split())
        else:
            jobs.append([line.split("tools/execute_notebook.py ")[1].split()[0]])
    stems = [[Path(nb).stem for nb in job] for job in jobs]
    assert stems[0] == list(first), stems
    assert all(len(job) == 1 for job in stems[1:]), stems
    assert sorted(sum(stems, [])) == sorted(
        p.stem for p in (ROOT / "notebooks").glob("[0-9][0-9]*_*.ipynb"))


def test_fast_imports_skips_the_iri_grammar_and_notebooks_still_validate() -> None:
    # tools/fast_imports.py, imported by the runner and by make test's pytest processes before
    # nbformat, keeps jsonschema from importing rfc3987_syntax (1.7 s); nbformat must still
    # read, validate and write every notebook of the workbook unchanged without it.
    script = (
        "import sys; sys.path.insert(0, sys.argv[1]); import fast_imports, nbformat\n"
        "from pathlib import Path\n"
        "for path in sorted(Path(sys.argv[2]).glob('[0-9][0-9]*_*.ipynb')):\n"
        "    nb = nbformat.read(path, as_version=4)\n"
        "    nbformat.validate(nb)\n"
        "    assert nbformat.writes(nb) + '\\n' == path.read_text(encoding='utf-8'), path\n"
        "print(sorted(m for m in sys.modules if m.startswith('rfc3987')),"
        " sys.modules['rfc3987_syntax'])\n")
    out = subprocess.run([sys.executable, "-c", script, str(ROOT / "tools"),
                          str(ROOT / "notebooks")], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "['rfc3987_syntax'] None"
