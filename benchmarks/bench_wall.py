"""Wall time of ``make workbook`` and ``make test`` with ``.venv`` in place.

Each target runs once, in a subprocess of this repository's Makefile, with the default number
of parallel jobs (one per core); the table gives the wall time and the number of cores.  Run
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


def main() -> int:
    cores = os.cpu_count()
    rows = [(target, _wall(target)) for target in ("workbook", "test")]
    print(f"{'command':<20}{'wall [s]':>10}{'cores':>8}")
    for target, seconds in rows:
        print(f"{'make ' + target:<20}{seconds:>10.1f}{cores:>8}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
