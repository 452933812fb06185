"""Wall time and CPU time of ``make workbook`` and ``make test`` with ``.venv`` in place.

Each target runs ``--repeats`` times (default 2) as the Makefile runs it, with forked kernels
(and, for ``make test``, forked pytest workers: ``tools/forked_kernels.py``), and
``--ordinary-repeats`` times (default 1) with ordinary ones (``WAVENB_KERNEL_SERVER=off``),
all runs alternating, each in a subprocess with the
Makefile's default parallelism (``make workbook`` one notebook per core, ``make test`` one
pytest worker more).  The table gives the fastest and the slowest wall time, the CPU time of
the fastest run (user + system, of every process the run waited for, forked kernels
included) and the number of cores; a shared machine's neighbours move single runs by 10–20 %,
so compare the rows of one table, not tables of different runs.  Run with ``make bench``
(which runs every benchmark) or ``.venv/bin/python benchmarks/bench_wall.py``.  It rewrites the
notebooks, data and figures exactly as ``make workbook`` does.
"""

from __future__ import annotations

import os
import resource
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
KINDS = {"forked processes": {}, "ordinary processes": {"WAVENB_KERNEL_SERVER": "off"}}


def _run(target: str, extra: dict[str, str]) -> tuple[float, float]:
    """Wall and CPU seconds of one ``make target``."""
    env = {k: v for k, v in os.environ.items() if not k.startswith(("MAKE", "MFLAGS"))}
    env.pop("WAVENB_KERNEL_SERVER", None)
    env.update(extra)
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    run = subprocess.run(["make", "--no-print-directory", target], cwd=ROOT, env=env,
                         capture_output=True, text=True)
    seconds = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if run.returncode != 0:
        tail = "\n".join((run.stdout + run.stderr).splitlines()[-30:])
        raise SystemExit(f"bench_wall: make {target} failed (exit {run.returncode}):\n{tail}")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return seconds, cpu


def main(argv: list[str] | None = None) -> int:
    import argparse

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=2,
                        help="runs of each target with forked kernels and workers")
    parser.add_argument("--ordinary-repeats", type=int, default=1,
                        help="runs of each target with ordinary kernels and workers")
    args = parser.parse_args(argv)
    cores = os.cpu_count()
    targets = ("workbook", "test")
    repeats = {"forked processes": max(1, args.repeats),
               "ordinary processes": max(0, args.ordinary_repeats)}
    runs: dict[tuple[str, str], list[tuple[float, float]]] = {
        (t, k): [] for t in targets for k in KINDS if repeats[k]}
    for r in range(max(repeats.values())):
        for kind, extra in KINDS.items():
            for target in targets:
                if r < repeats[kind]:
                    runs[target, kind].append(_run(target, extra))
    print(f"{'command':<16}{'processes':<20}{'fastest [s]':>12}{'slowest [s]':>12}"
          f"{'CPU [s]':>9}{'runs':>6}{'cores':>7}")
    for (target, kind), found in runs.items():
        walls = [w for w, _ in found]
        cpu = min(found)[1]
        print(f"{'make ' + target:<16}{kind:<20}{min(walls):>12.1f}{max(walls):>12.1f}"
              f"{cpu:>9.0f}{len(found):>6}{cores:>7}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
