"""Wall time of ``make workbook`` and ``make test`` against a bare one-cell notebook execution.

The yardstick is the smallest thing the two commands do many times: executing a notebook of
one cell (``1 + 1``) with the ecosystem's own runner, ``jupyter execute`` (nbclient) in the
venv, which starts a Python kernel, runs the cell and stops the kernel.  Its time is what the
machine gives to one notebook's start-up, so ``make workbook`` and ``make test`` are stated as
multiples of it, measured side by side in one run: each repeat times the bare execution three
times, then the target.  A shared machine's neighbours move single runs by 10–20 %, so the
ratios of one table count, not the seconds of different tables.

Each target runs ``--repeats`` times (default 2) with ``FORCE=1`` (every notebook executed or
checked, as in a fresh clone).  Each repeat also times ``make test`` right after ``make
workbook FORCE=1`` (the README's order; the nbval stamps are removed before the workbook, so
any notebook nbval skips was skipped because the workbook reproduced it byte for byte), and
the column ``nbval`` says on how many notebooks nbval ran; ``make test`` always runs every
unit test and doctest.  At the end ``make workbook`` runs once as it is (nothing changed since:
every notebook is skipped by its stamp).  The table
gives the fastest and slowest wall time, the CPU time of the fastest run (user + system of
every process it waited for), and the fastest run over the median bare execution.  Run with
``make bench`` (every benchmark) or ``.venv/bin/python benchmarks/bench_wall.py``.  It rewrites
the notebooks, data and figures exactly as ``make workbook`` does.
"""

from __future__ import annotations

import os
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
VENV_BIN = ROOT / ".venv" / "bin"


def _env() -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if not k.startswith(("MAKE", "MFLAGS"))}
    env.pop("FORCE", None)
    return env


def _timed(cmd: list[str], what: str, **kwargs) -> tuple[float, float, str]:
    """Wall and CPU seconds of one command run to completion (it must succeed), and its
    standard output."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    run = subprocess.run(cmd, cwd=ROOT, env=_env(), capture_output=True, text=True, **kwargs)
    seconds = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if run.returncode != 0:
        tail = "\n".join((run.stdout + run.stderr).splitlines()[-30:])
        raise SystemExit(f"bench_wall: {what} failed (exit {run.returncode}):\n{tail}")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return seconds, cpu, run.stdout


def _one_cell_notebook(source: str, path: Path) -> Path:
    """Write a notebook of one code cell, ``source``, with the venv's ``python3`` kernel."""
    import nbformat

    nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell(source)])
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3",
                                 "language": "python"}
    nbformat.write(nb, path)
    return path


def bare_notebook(folder: Path) -> Path:
    """A notebook of one code cell, ``1 + 1``, with the venv's ``python3`` kernel."""
    return _one_cell_notebook("1 + 1", folder / "bare.ipynb")


def _execute(path: Path) -> float:
    """Wall seconds of ``jupyter execute`` on the notebook ``path`` in the venv."""
    env_path = f"{ROOT / '.venv' / 'share' / 'jupyter'}"
    cmd = ["env", f"JUPYTER_PATH={env_path}", "JUPYTER_PREFER_ENV_PATH=1",
           "OMP_NUM_THREADS=1", "OPENBLAS_NUM_THREADS=1",
           str(VENV_BIN / "jupyter-execute"), str(path)]
    return _timed(cmd, f"jupyter execute {path.name}")[0]


def import_notebook(notebook: Path, folder: Path) -> Path:
    """A notebook of one cell holding the top-level import statements of every code cell of
    ``notebook`` (and its ``%matplotlib`` line, if any), nothing else: what that notebook pays
    before it computes anything.  Imports that the package makes lazily on first use are not
    in it, so its time is a lower bound of that start-up."""
    import ast

    import nbformat

    lines: list[str] = []
    for cell in nbformat.read(notebook, as_version=4).cells:
        if cell.cell_type != "code":
            continue
        source = cell.source.splitlines()
        lines += [line for line in source if line.startswith("%matplotlib")]
        tree = ast.parse("\n".join(line for line in source if not line.lstrip().startswith("%")))
        lines += [ast.unparse(node) for node in tree.body
                  if isinstance(node, ast.Import | ast.ImportFrom)]
    return _one_cell_notebook("\n".join(lines), folder / f"imports_{notebook.stem}.ipynb")


def _make(target: str, force: bool) -> tuple[float, float, str]:
    """Wall and CPU seconds of ``make target`` and the notebooks it covered ("" for workbook)."""
    import re

    cmd = ["make", "--no-print-directory", target] + (["FORCE=1"] if force else [])
    seconds, cpu, out = _timed(cmd, f"make {target}" + (" FORCE=1" if force else ""))
    if target == "workbook":
        return seconds, cpu, ""
    found = re.search(r"nbval on (\d+) of (\d+) notebooks", out)
    if found is None:
        raise SystemExit("bench_wall: make test did not say on how many notebooks nbval ran")
    return seconds, cpu, f"{found[1]} of {found[2]}"


def main(argv: list[str] | None = None) -> int:
    import argparse

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=2,
                        help="runs of each target with FORCE=1 (every notebook)")
    args = parser.parse_args(argv)
    bare: list[float] = []
    runs: dict[tuple[str, str], list[tuple[float, float, str]]] = {}

    def timed(target: str, mode: str, force: bool) -> None:
        bare.extend(_execute(path) for _ in range(3))
        runs.setdefault((target, mode), []).append(_make(target, force))

    with tempfile.TemporaryDirectory(prefix="wavenb-bench-") as tmp:
        path = bare_notebook(Path(tmp))
        for _ in range(max(1, args.repeats)):
            shutil.rmtree(ROOT / "build" / "stamps" / "nbval", ignore_errors=True)
            timed("workbook", "every notebook", True)
            timed("test", "after workbook", False)
            timed("test", "every notebook", True)
        timed("workbook", "none changed", False)
        notebooks = sorted((ROOT / "notebooks").glob("[0-9][0-9]*_*.ipynb"))
        floor = sum(_execute(import_notebook(nb, Path(tmp))) for nb in notebooks)
    unit = statistics.median(bare)
    print(f"bare one-cell notebook (jupyter execute): median {unit:.2f} s, "
          f"range {min(bare):.2f}-{max(bare):.2f} s over {len(bare)} runs; "
          f"{os.cpu_count()} cores")
    print(f"{'command':<16}{'notebooks':<17}{'nbval':>9}{'fastest [s]':>12}{'slowest [s]':>12}"
          f"{'CPU [s]':>9}{'runs':>6}{'x bare':>8}")
    for (target, mode), found in sorted(runs.items(), key=lambda item: item[0][0] != "workbook"):
        walls = [w for w, _, _ in found]
        cpu = min(found)[1]
        covered = "/".join(sorted({c for _, _, c in found})) or "-"
        print(f"{'make ' + target:<16}{mode:<17}{covered:>9}{min(walls):>12.1f}{max(walls):>12.1f}"
              f"{cpu:>9.0f}{len(found):>6}{min(walls) / unit:>7.1f}x")
    cores = os.cpu_count() or 1
    print(f"floor: the {len(notebooks)} notebooks' import statements alone, each in a fresh "
          f"kernel one after the other: {floor:.1f} s ({floor / unit:.1f}x bare); spread over "
          f"{cores} cores at best {floor / cores:.1f} s ({floor / cores / unit:.1f}x bare), "
          "before any notebook computes or draws")
    return 0


if __name__ == "__main__":
    sys.exit(main())
