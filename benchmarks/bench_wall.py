"""Wall time of ``make workbook`` and ``make test`` with ``.venv`` in place.

Each target runs ``--repeats`` times (default 2), alternating, in a subprocess of this
repository's Makefile with its default parallelism (``make workbook`` one notebook per core,
``make test`` one pytest worker more); the table gives the fastest and the slowest run and the
number of cores (a shared machine's neighbours move single runs by 10–20 %).  Run
with ``make bench`` (which runs every benchmark) or ``.venv/bin/python benchmarks/bench_wall.py``.
It rewrites the notebooks, data and figures exactly as ``make workbook`` does.
"""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _wall(target: str) -> float:
    env = {k: v for k, v in os.environ.items() if not k.startswith(("MAKE", "MFLAGS"))}
    start = time.perf_counter()
    run = subprocess.run(["make", "--no-print-directory", target], cwd=ROOT, env=env,
                         capture_output=True, text=True)
    seconds = time.perf_counter() - start
    if run.returncode != 0:
        tail = "\n".join((run.stdout + run.stderr).splitlines()[-30:])
        raise SystemExit(f"bench_wall: make {target} failed (exit {run.returncode}):\n{tail}")
    return seconds


def main(argv: list[str] | None = None) -> int:
    import argparse

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=2, help="runs of each target")
    args = parser.parse_args(argv)
    cores = os.cpu_count()
    targets = ("workbook", "test")
    times: dict[str, list[float]] = {t: [] for t in targets}
    for _ in range(max(1, args.repeats)):
        for target in targets:
            times[target].append(_wall(target))
    print(f"{'command':<20}{'fastest [s]':>12}{'slowest [s]':>12}{'runs':>6}{'cores':>7}")
    for target in targets:
        print(f"{'make ' + target:<20}{min(times[target]):>12.1f}{max(times[target]):>12.1f}"
              f"{len(times[target]):>6}{cores:>7}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
