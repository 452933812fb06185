"""Benchmark: the wave engine on cells of real size (issue 24; not run by the tests).

Run with ``.venv/bin/python benchmarks/bench_engine.py``.  Three tables, each measured side by
side in one run, so that their ratios hold whatever the machine's speed at the time:

1. **against pywfe**, on the same cells: ``wavenb waves --cell`` as a whole process (start-up,
   reading, writing the CSV) against pywfe's ``Model.dispersion_relation`` in-process, at the
   same 200 log-spaced frequencies.  pywfe is not a dependency: set ``PYWFE_PYTHON`` to a
   Python that can ``import pywfe`` (and ``PYWFE_DATABASE`` to its database folder for its own
   published pipe), or the table says it was skipped;
2. **against the floor**, for a cell with 100+ DOFs per face: the in-process wave split
   against ``numpy.linalg.eigvals`` of as many random complex ``2n × 2n`` matrices, the bare
   LAPACK call any method must make;
3. **growth**: time and peak memory (``VmHWM`` of a child process) against the DOFs per
   face of a spring-lattice strip cell, with the fitted slope of ``log time`` against
   ``log n``.

The scikit-fem cells (``wavenb.model.skfem_cells``, extra ``[fe]``) are written to
``build/cells/`` first.  BLAS runs on one thread, as in ``make``.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np  # noqa: E402

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
CELLS = ROOT / "build" / "cells"
GRID = (10.0, 1.0e4, 200)          # fmin, fmax, points of the pywfe comparison

_PYWFE_TIMER = r"""
import json, sys, time, numpy as np, pywfe, logging
K, M = np.load(sys.argv[1]), np.load(sys.argv[2])
dof = {k: v for k, v in np.load(sys.argv[3], allow_pickle=True).items()}
freq = np.geomspace(float(sys.argv[4]), float(sys.argv[5]), int(sys.argv[6]))
model = pywfe.Model(K, M, dof, logging_level=logging.WARNING)
start = time.perf_counter()
k = model.dispersion_relation(freq)
print(json.dumps({"seconds": time.perf_counter() - start, "waves": int(np.shape(k)[-1])}))
"""


def lattice(n: int):
    """The spring-lattice strip: ``3 × n`` masses, ``n`` DOFs per face, light loss."""
    import wavenb as wn

    size = 3 * n
    K = np.zeros((size, size))
    M = np.diag([0.5] * n + [1.0] * n + [0.5] * n)
    for layer in range(2):
        for a in range(n):
            i, j, k = layer * n + a, (layer + 1) * n + a, 1e6 * (1 + 0.01 * a)
            K[i, i] += k
            K[j, j] += k
            K[i, j] -= k
            K[j, i] -= k
    for layer in range(3):
        for a in range(n - 1):
            i, j = layer * n + a, layer * n + a + 1
            K[i, i] += 5e5
            K[j, j] += 5e5
            K[i, j] -= 5e5
            K[j, i] -= 5e5
    return wn.FECell(K * (1 + 1e-3j), M, np.arange(n), np.arange(2 * n, 3 * n))


def skfem_cells() -> dict[str, Path]:
    """Write the scikit-fem cells (and their pywfe dof layouts) to ``build/cells``."""
    try:
        sys.path.insert(0, str(HERE))
        from make_cells import cells, write
    except ImportError as exc:
        print(f"(scikit-fem cells skipped: {exc})")
        return {}
    CELLS.mkdir(parents=True, exist_ok=True)
    return {name: write(name, cell, CELLS)[0] for name, cell in cells().items()}


def wavenb_process(path: Path) -> float:
    """Wall time of ``wavenb waves --cell path`` at :data:`GRID`, as a whole process."""
    fmin, fmax, points = GRID
    with tempfile.TemporaryDirectory() as tmp:
        start = time.perf_counter()
        subprocess.run([sys.executable, "-m", "wavenb", "waves", "--cell", str(path),
                        "--fmin", str(fmin), "--fmax", str(fmax), "--points", str(points),
                        "--out", str(Path(tmp) / "w.csv")], check=True,
                       stderr=subprocess.DEVNULL)
        return time.perf_counter() - start


def pywfe_in_process(python: str, K: Path, M: Path, dof: Path) -> float | None:
    fmin, fmax, points = GRID
    out = subprocess.run([python, "-c", _PYWFE_TIMER, str(K), str(M), str(dof), str(fmin),
                          str(fmax), str(points)], capture_output=True, text=True)
    if out.returncode:
        print(f"  (pywfe failed: {out.stderr.strip().splitlines()[-1:]})")
        return None
    return json.loads(out.stdout.strip().splitlines()[-1])["seconds"]


def against_pywfe(cells: dict[str, Path]) -> None:
    print(f"1. against pywfe: {GRID[2]} log-spaced frequencies, {GRID[0]:g} Hz .. {GRID[1]:g} Hz")
    python = os.environ.get("PYWFE_PYTHON")
    if not python:
        print("   skipped: set PYWFE_PYTHON to a Python that imports pywfe")
        return
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for name, path in cells.items():
            if name == "bar_10x10":
                continue
            data = np.load(path)
            k, m = Path(tmp) / f"{name}.K.npy", Path(tmp) / f"{name}.M.npy"
            np.save(k, data["K"])
            np.save(m, data["M"])
            dof = path.with_suffix(".dof.npz")
            rows.append((name, int(data["left"].size), k, m, dof, path))
        database = os.environ.get("PYWFE_DATABASE")
        if database:
            folder = Path(database) / "AXISYM_thin_0pt1pc_damping"
            d = dict(np.load(folder / "dof.npz", allow_pickle=True))
            from wavenb.model.faces import cell_from_export

            cell = cell_from_export(np.load(folder / "K.npy"), np.load(folder / "M.npy"),
                                    d["coord"], d["fieldvar"], axis=0)
            left = cell["left"]
            ours = Path(tmp) / "pywfe_pipe.npz"
            np.savez(ours, K=cell["K"], M=cell["M"], left=cell["left"], right=cell["right"])
            rows.append(("pywfe's pipe", left.size, folder / "K.npy", folder / "M.npy",
                         folder / "dof.npz", ours))
        print(f"   {'cell':<14} {'n':>4} {'wavenb process [s]':>19} {'pywfe [s]':>10} "
              f"{'ratio':>7}")
        for name, n, k, m, dof, path in rows:
            ours = min(wavenb_process(path) for _ in range(2))
            theirs = pywfe_in_process(python, k, m, dof)
            if theirs is None:
                continue
            print(f"   {name:<14} {n:>4} {ours:>19.2f} {theirs:>10.2f} {ours / theirs:>6.2f}x")


def against_floor(cells: dict[str, Path]) -> None:
    import wavenb as wn

    path = cells.get("bar_5x5")
    cell = wn.FECell.from_npz(path) if path else lattice(108)
    count = 200
    omega = 2 * np.pi * np.geomspace(10.0, 1e4, count)
    m = 2 * cell.n
    rng = np.random.default_rng(0)
    a = rng.standard_normal((count, m, m)) + 1j * rng.standard_normal((count, m, m))
    wn.fe_cell_waves(cell, omega[:2], warn=False)
    ours = floor = np.inf
    for _ in range(2):
        start = time.perf_counter()
        wn.fe_cell_waves(cell, omega, warn=False)
        ours = min(ours, time.perf_counter() - start)
        start = time.perf_counter()
        np.linalg.eigvals(a)
        floor = min(floor, time.perf_counter() - start)
    print(f"2. against the floor: {'bar_5x5' if path else 'lattice'} cell, n = {cell.n} DOFs per "
          f"face, {count} frequencies")
    print(f"   wave split {ours:.2f} s, numpy eigvals of {count} random complex {m} x {m}: "
          f"{floor:.2f} s, ratio {ours / floor:.2f}x")


_GROWTH_CHILD = r"""
import sys, time, numpy as np
sys.path.insert(0, sys.argv[3])
from bench_engine import lattice
from wavenb.waves.general import cell_wave_chunks
n, count = int(sys.argv[1]), int(sys.argv[2])
cell = lattice(n)
omega = 2 * np.pi * np.geomspace(1.0, 1e3, count)
start = time.perf_counter()
for _, waves in cell_wave_chunks(cell, omega):
    waves.right_eigenvalues.copy()
peak = next(line.split()[1] for line in open("/proc/self/status") if line.startswith("VmHWM"))
print(time.perf_counter() - start, peak)
"""


def growth() -> None:
    print("3. growth: spring-lattice cells, frequencies 1 Hz .. 1 kHz; time per 2000 "
          "frequencies (measured at F, scaled by 2000/F where F < 2000)")
    print(f"   {'n':>4} {'F':>5} {'time [s]':>9} {'per 2000 [s]':>13} {'peak RSS [MB]':>14}")
    sizes = [(2, 2000), (4, 2000), (8, 2000), (16, 2000), (32, 2000), (64, 1000),
             (128, 200), (256, 50), (500, 10)]
    logs = []
    for n, count in sizes:
        out = subprocess.run([sys.executable, "-c", _GROWTH_CHILD, str(n), str(count),
                              str(HERE)], capture_output=True, text=True, check=True)
        seconds, rss = out.stdout.split()
        per = float(seconds) * 2000 / count
        logs.append((n, per))
        print(f"   {n:>4} {count:>5} {float(seconds):>9.2f} {per:>13.1f} "
              f"{int(rss) / 1024:>14.0f}")
    big = np.array([(np.log(n), np.log(t)) for n, t in logs if n >= 32])
    slope = np.polyfit(big[:, 0], big[:, 1], 1)[0]
    print(f"   fitted slope of log time against log n for n >= 32: {slope:.2f} "
          f"(an eigen-solve of a 2n x 2n matrix costs n^3)")


def main() -> None:
    cells = skfem_cells()
    against_pywfe(cells)
    against_floor(cells)
    growth()


if __name__ == "__main__":
    main()
