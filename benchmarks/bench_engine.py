"""Benchmark: the wave engine on cells of real size (issue 24; not run by the tests).

Run with ``.venv/bin/python benchmarks/bench_engine.py [TABLE ...]`` (default all three:
``1 2 3``).  Three tables, each measured side by
side in one run, so that their ratios hold whatever the machine's speed at the time:

1. **against pywfe**, on the same cells: ``wavenb waves --cell`` as a whole process (start-up,
   reading, writing the CSV) against pywfe's ``Model.dispersion_relation`` in-process, at the
   same 200 log-spaced frequencies.  pywfe is not a dependency: set ``PYWFE_PYTHON`` to a
   Python that can ``import pywfe`` (and ``PYWFE_DATABASE`` to its database folder for its own
   published pipe), or the table says it was skipped;
2. **against the floor**, on each cell: in-process, the library's wave split
   (:func:`wavenb.waves.general.cell_wave_chunks`, eigenvectors and all: the path of
   ``wavenb waves`` before) and the eigenvalue path ``wavenb waves`` takes now
   (:func:`wavenb.waves.spectrum.cell_spectrum`), side by side, against
   ``numpy.linalg.eigvals`` of as many random complex ``2n × 2n`` matrices, the bare LAPACK
   call any full-size method must make;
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
    env = dict(os.environ)
    database = os.environ.get("PYWFE_DATABASE")
    if database:  # a source checkout (…/pywfe/database): its root on the child's path
        root = str(Path(database).resolve().parents[1])
        env["PYTHONPATH"] = os.pathsep.join(filter(None, [root, env.get("PYTHONPATH")]))
    out = subprocess.run([python, "-c", _PYWFE_TIMER, str(K), str(M), str(dof), str(fmin),
                          str(fmax), str(points)], capture_output=True, text=True, env=env)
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
    """Table 2: the library's split and the eigenvalue path of ``wavenb waves`` in-process,
    side by side, against the floor, on each cell at :data:`GRID`."""
    import warnings

    import wavenb as wn
    from wavenb.waves.general import cell_wave_chunks
    from wavenb.waves.spectrum import cell_spectrum

    fmin, fmax, count = GRID
    omega = 2 * np.pi * np.geomspace(fmin, fmax, count)
    named = {name: wn.FECell.from_npz(path) for name, path in cells.items()
             if name != "bar_10x10"} or {"lattice": lattice(108)}
    print(f"2. against the floor, in-process, {count} frequencies: the library's split (the "
          f"path of wavenb waves before), the eigenvalue path of wavenb waves now, and numpy "
          f"eigvals of {count} random complex 2n x 2n matrices")
    print(f"   {'cell':<9} {'n':>4} {'library [s]':>12} {'eigenvalues [s]':>16} "
          f"{'floor [s]':>10} {'library/floor':>14} {'eigenvalues/floor':>18}  routes")
    rng = np.random.default_rng(0)
    for name, cell in named.items():
        m = 2 * cell.n
        a = rng.standard_normal((count, m, m)) + 1j * rng.standard_normal((count, m, m))
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", wn.waves.WaveConditioningWarning)
            cell_spectrum(cell, omega[:2])
            library = fast = floor = np.inf
            for _ in range(3):
                start = time.perf_counter()
                for _, waves in cell_wave_chunks(cell, omega):
                    waves.right_eigenvalues.copy()
                library = min(library, time.perf_counter() - start)
                start = time.perf_counter()
                spectrum = cell_spectrum(cell, omega)
                fast = min(fast, time.perf_counter() - start)
                start = time.perf_counter()
                np.linalg.eigvals(a)
                floor = min(floor, time.perf_counter() - start)
        routes = ", ".join(f"{r} {int(np.sum(spectrum.route == r))}"
                           for r in ("transfer", "pencil", "full"))
        print(f"   {name:<9} {cell.n:>4} {library:>12.2f} {fast:>16.2f} {floor:>10.2f} "
              f"{library / floor:>13.2f}x {fast / floor:>17.2f}x  {routes}")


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


def main(argv: list[str] | None = None) -> None:
    tables = set(argv if argv is not None else sys.argv[1:]) or {"1", "2", "3"}
    cells = skfem_cells()
    if "1" in tables:
        against_pywfe(cells)
    if "2" in tables:
        against_floor(cells)
    if "3" in tables:
        growth()


if __name__ == "__main__":
    main()
