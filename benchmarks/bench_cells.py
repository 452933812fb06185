"""Benchmark: general FE cells — the wave split and chains of N cells (not run by the tests).

Run with ``.venv/bin/python benchmarks/bench_cells.py``.  The cell is the zigzag planar frame
(3 DOFs per face, 3 interior DOFs); 2000 log-spaced frequencies from 1 Hz to 10 kHz.  Prints
the best of a few repeats for the condensation, the wave split (with and without the pencil
refinement) and the free-end receptance of chains of N = 1 … 10⁵ cells (log N star products),
and the global FE of the 10-cell chain for comparison (one LU, and refined).
"""

from __future__ import annotations

import timeit

import numpy as np

import wavenb as wn
from wavenb.structures.fe import fe_receptance


def best(fn, repeat: int = 5) -> float:
    """Best wall time of ``repeat`` single runs of ``fn``, in s."""
    return min(timeit.repeat(fn, number=1, repeat=repeat))


def chain_time(chain, omega):
    """A callable computing the chain's receptance at ``omega``."""
    return lambda: chain.receptance(omega)


def main() -> None:
    """Print the timings."""
    frame = wn.FrameParameters(EA=2.4e9, EI=2.0e6, rhoA=89.0, length=0.2, eps=1e-3)
    cell = wn.zigzag_cell(frame, np.deg2rad(20.0), support=np.diag([1e6, 1e5, 1e5]))
    omega = 2 * np.pi * np.geomspace(1.0, 1.0e4, 2000)
    print(f"cell: {cell.K.shape[0]} DOFs, n = {cell.n} per face; {omega.size} frequencies")
    print(f"condensation        {best(lambda: cell.impedance(omega)):.3f} s")
    print(f"wave split          {best(lambda: wn.fe_cell_waves(cell, omega)):.3f} s")
    try:
        t_plain = best(lambda: wn.fe_cell_waves(cell, omega, refine=False))
        print(f"  without refining  {t_plain:.3f} s")
    except ValueError as exc:  # decompose's symplectic check refuses the unrefined T
        print(f"  without refining  refused: {str(exc).split(' at ')[0]}")
    for n in (1, 10, 100, 1000, 10_000, 100_000):
        chain = wn.FECellChain(cell, n)
        print(f"chain N = {n:6d}     {best(chain_time(chain, omega), 3):.3f} s")
    chain = wn.FECellChain(cell, 10)
    t_lu = best(lambda: fe_receptance(chain, omega, refine=False), 3)
    print(f"global FE, N = 10   {t_lu:.3f} s (one double LU)")
    print(f"  refined           {best(lambda: fe_receptance(chain, omega), 3):.3f} s "
          f"(double-double residuals, the reference)")


if __name__ == "__main__":
    main()
