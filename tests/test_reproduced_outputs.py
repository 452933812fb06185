"""A rerun that reproduces a file leaves it untouched, so make's times tell what changed.

``make workbook`` executes a notebook and, when the fresh kernel gives back the stored
notebook byte for byte, touches its nbval stamp: ``make test`` after it then skips the
notebook (its stored outputs were just reproduced exactly).  For that, neither the notebook
nor the data files that a rerun reproduces may get new modification times, since ``make
test`` re-checks a notebook when any data file is newer than its stamp.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import nbformat

from wavenb import io as wio
from wavenb.paper.paths import repo_root

ROOT = repo_root()
RUNNER = ROOT / "tools" / "execute_notebook.py"
OLD = 1_000_000_000  # a modification time long past [s since the epoch]


def _aged(path: Path, data: bytes) -> Path:
    path.write_bytes(data)
    os.utime(path, (OLD, OLD))
    return path


def test_the_same_bytes_leave_the_file_and_its_time_alone(tmp_path):
    path = _aged(tmp_path / "rows.csv", b"a,b\n1,2\n")
    assert wio.atomic_write_bytes(path, b"a,b\n1,2\n") == path
    assert path.stat().st_mtime == OLD
    assert wio.atomic_write_text(path, "a,b\n1,2\n") == path
    assert path.stat().st_mtime == OLD
    assert sorted(p.name for p in tmp_path.iterdir()) == ["rows.csv"]


def test_other_bytes_replace_the_file(tmp_path):
    # the same length, one byte different: the comparison is of content, not of size
    path = _aged(tmp_path / "rows.csv", b"a,b\n1,2\n")
    wio.atomic_write_bytes(path, b"a,b\n1,3\n")
    assert path.read_bytes() == b"a,b\n1,3\n"
    assert path.stat().st_mtime > OLD


def test_a_link_to_the_same_bytes_is_left_alone(tmp_path):
    target = _aged(tmp_path / "target.csv", b"x\n")
    link = tmp_path / "link.csv"
    link.symlink_to(target)
    wio.atomic_write_bytes(link, b"x\n")
    assert link.is_symlink() and target.stat().st_mtime == OLD


def test_the_runner_stamps_a_notebook_that_it_reproduces(tmp_path):
    # the stored output is what a fresh kernel prints, written as the runner writes (nbformat's
    # JSON and a final newline); a notebook that is not reproduced gets no stamp
    # (test_workbook_runner.test_success_writes_outputs)
    cell = nbformat.v4.new_code_cell("print(6 * 7)", execution_count=1, outputs=[
        nbformat.v4.new_output("stream", name="stdout", text="42\n")])
    nb = nbformat.v4.new_notebook(cells=[cell])
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3",
                                 "language": "python"}
    from ipykernel.ipkernel import IPythonKernel  # what the kernel reports of itself

    nb.metadata["language_info"] = IPythonKernel.language_info
    path = tmp_path / "case.ipynb"
    path.write_text(nbformat.writes(nb) + "\n", encoding="utf-8")
    os.utime(path, (OLD, OLD))
    stamp = tmp_path / "stamps" / "case"
    run = subprocess.run([sys.executable, str(RUNNER), str(path), "--reproduced", str(stamp)],
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    assert "reproduced byte for byte" in run.stdout
    assert stamp.exists() and path.stat().st_mtime == OLD


def test_make_workbook_passes_the_nbval_stamp_except_under_another_cpu():
    def dry(*args):
        return subprocess.run(["make", "-n", "--no-print-directory", "-B", *args,
                               "build/stamps/workbook/02_waves_figure4"], cwd=ROOT,
                              capture_output=True, text=True, check=True).stdout

    assert "--reproduced build/stamps/nbval/02_waves_figure4" in dry()
    assert "--reproduced" not in dry("CPU=other")
