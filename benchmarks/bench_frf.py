"""Benchmark: free-end receptance of the N-span beam, wave model against the baselines.

Run with ``make bench`` (or ``.venv/bin/python benchmarks/bench_frf.py``).  For each
N in {10, 100, 1000} and 2000 log-spaced frequencies from 1 Hz to 10 kHz it times

- ``wave``          the wave model, :meth:`wavenb.structures.MultiSpanBeam.receptance`
                    (eigen-decomposition included; the split is printed separately);
- ``condensation``  batched block-tridiagonal Gaussian elimination of the global FE matrix;
- ``tmm``           the plain transfer-matrix product ``T (F T)^{N−1}`` + boundary conditions;
- ``fe banded``     per-frequency global FE solve, ``scipy.linalg.solve_banded``;
- ``fe spsolve``    per-frequency global FE solve, ``scipy.sparse.linalg.spsolve`` (SuperLU);

and reports the median time of repeated runs, the ratio to the wave model, and the largest
relative error (open loop, and closed loop with ``u = g s^{3/2} y_0 + f``, ``g = −2300``)
against the banded FE solve and against an extended-precision reference (the condensation run
in ``np.clongdouble``, 64-bit mantissa on x86; from the same float64 element matrices, so it
shows how far each float64 method is from the exact solution of the rounded FE model).
It is not a test and is not run by ``make test``.
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import sys
import time
from pathlib import Path

import numpy as np
import scipy

sys.path.insert(0, str(Path(__file__).resolve().parent))

import baselines  # noqa: E402

from wavenb import fractional_compensator, paper  # noqa: E402


def _cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def _median_time(fn, repeats: int) -> tuple[float, object]:
    times, result = [], None
    for _ in range(repeats):
        start = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times), result


def _max_rel_error(h: np.ndarray, ref: np.ndarray) -> tuple[float, int]:
    """Largest relative error over the finite entries, and the number of non-finite ones."""
    finite = np.isfinite(h)
    err = np.abs(h[finite] - ref[finite]) / np.abs(ref[finite])
    return (float(err.max()) if err.size else float("nan")), int((~finite).sum())


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--spans", type=int, nargs="+", default=[10, 100, 1000])
    parser.add_argument("--points", type=int, default=2000)
    parser.add_argument("--repeats", type=int, default=5, help="repeats of the fast methods")
    parser.add_argument("--fe-repeats", type=int, default=3, help="repeats of the FE loops")
    parser.add_argument("--spsolve-subset", type=int, default=200,
                        help="frequencies timed for spsolve when N ≥ 1000 (extrapolated)")
    parser.add_argument("--gain", type=float, default=-2300.0)
    args = parser.parse_args(argv)

    freq = np.geomspace(1.0, 1.0e4, args.points)
    freq[0], freq[-1] = 1.0, 1.0e4
    omega = 2 * np.pi * freq
    comp = fractional_compensator(args.gain, 1.5)

    print("wavenb benchmark: free-end receptance y0/f of the N-span beam")
    print(f"machine: {os.cpu_count()} logical CPUs ({_cpu_model()}), Python "
          f"{platform.python_version()}, numpy {np.__version__}, scipy {scipy.__version__}, "
          f"OMP/OPENBLAS threads {os.environ.get('OMP_NUM_THREADS', '?')}/"
          f"{os.environ.get('OPENBLAS_NUM_THREADS', '?')}")
    print(f"grid: {args.points} log-spaced frequencies, 1 Hz .. 10 kHz; times are medians of "
          f"{args.repeats} runs ({args.fe_repeats} for the FE loops)")
    print(f"errors: max relative error, open loop / closed loop (g = {args.gain:g}), against "
          "the banded FE solve (FE) and the extended-precision condensation (xp)")
    paper.beam(2).receptance(omega[:4])  # warm-up

    header = (f"{'N':>5}  {'method':<13} {'time [s]':>10} {'vs wave':>8}  "
              f"{'FE open':>9} {'FE closed':>9}  {'xp open':>9} {'xp closed':>9}")
    notes = []
    print()
    print(header)
    print("-" * len(header))
    for n in args.spans:
        s = paper.beam(n)
        ref_open = baselines.fe_banded(s, omega)
        ref_closed = baselines.fe_banded(s, omega, comp)
        xp_open = baselines.condensation(s, omega, dtype=np.clongdouble)
        xp_closed = baselines.condensation(s, omega, comp, dtype=np.clongdouble)

        rows = []
        t_wave, h = _median_time(lambda s=s: s.receptance(omega), args.repeats)
        rows.append(("wave", t_wave, h, s.receptance(omega, comp), ""))
        t_dec, _ = _median_time(lambda s=s: s.waves(omega).decomposition, args.repeats)
        notes.append(f"N = {n}: wave model {t_wave * 1e3:.1f} ms, of which eigen-decomposition "
                     f"{t_dec * 1e3:.1f} ms and wave recursion {(t_wave - t_dec) * 1e3:.1f} ms")
        for name, fn in (("condensation", baselines.condensation),
                         ("tmm", baselines.tmm_product)):
            t, h = _median_time(lambda fn=fn, s=s: fn(s, omega), args.repeats)
            rows.append((name, t, h, fn(s, omega, comp), ""))
        t, h = _median_time(lambda s=s: baselines.fe_banded(s, omega), args.fe_repeats)
        rows.append(("fe banded", t, h, ref_closed, ""))
        if n >= 1000 and args.spsolve_subset < args.points:
            idx = np.unique(np.linspace(0, args.points - 1, args.spsolve_subset).astype(int))
            t, h_sub = _median_time(lambda s=s, idx=idx: baselines.fe_sparse(s, omega[idx]),
                                    args.fe_repeats)
            t *= args.points / idx.size
            h = np.full(omega.shape, np.nan + 0j)
            hc = np.full(omega.shape, np.nan + 0j)
            h[idx] = h_sub
            hc[idx] = baselines.fe_sparse(s, omega[idx], comp)
            rows.append(("fe spsolve", t, h, hc, "*"))
            notes.append(f"* N = {n}: spsolve timed on {idx.size} of {args.points} "
                         f"frequencies and extrapolated linearly; its errors are over "
                         f"those frequencies")
        else:
            t, h = _median_time(lambda s=s: baselines.fe_sparse(s, omega), args.fe_repeats)
            rows.append(("fe spsolve", t, h, baselines.fe_sparse(s, omega, comp), ""))

        for name, t, h_open, h_closed, mark in rows:
            sel = ~np.isnan(h_open) if mark else slice(None)  # subset-timed rows
            total = int(np.size(h_open[sel]))
            errs, bads = [], []
            for h, ref in ((h_open, ref_open), (h_closed, ref_closed), (h_open, xp_open),
                           (h_closed, xp_closed)):
                e, bad = _max_rel_error(h[sel], ref[sel])
                errs.append(f"{e:9.1e}")
                bads.append(bad)
            if any(bads):
                notes.append(f"N = {n}: {name} gives inf/nan at {bads[0]} (open loop) and "
                             f"{bads[1]} (closed loop) of {total} frequencies; its errors are "
                             "over the finite ones")
            if name == "fe banded":
                errs[:2] = [f"{'(ref)':>9}", f"{'(ref)':>9}"]
            print(f"{n:>5}  {name + mark:<13} {t:>10.4f} {t / t_wave:>7.1f}x  "
                  f"{errs[0]} {errs[1]}  {errs[2]} {errs[3]}")
        print()
    for note in notes:
        print(note)
    return 0


if __name__ == "__main__":
    sys.exit(main())
