"""Start-up cost of the command line against a bare ``import numpy, scipy.linalg``.

Each command runs in a fresh interpreter, interleaved with the baseline, ``REPEATS`` times;
the table gives the median wall time and the ratio to the baseline measured side by side.
Run with ``make bench`` or ``.venv/bin/python benchmarks/bench_startup.py``.
"""

from __future__ import annotations

import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPEATS = 9


def _wall(argv: list[str]) -> float:
    start = time.perf_counter()
    subprocess.run(argv, check=True, stdout=subprocess.DEVNULL)
    return time.perf_counter() - start


def main() -> int:
    out = Path(tempfile.mkdtemp()) / "frf.csv"
    py = sys.executable
    cases = {
        "import numpy, scipy.linalg": [py, "-c", "import numpy, scipy.linalg"],
        "wavenb frf --help": [py, "-m", "wavenb", "frf", "--help"],
        "wavenb frf --spans 10 --points 2000": [py, "-m", "wavenb", "frf", "--spans", "10",
                                                "--points", "2000", "--out", str(out)],
        "wavenb frf --spans 1000 --points 2000": [py, "-m", "wavenb", "frf", "--spans", "1000",
                                                  "--points", "2000", "--out", str(out)],
    }
    times: dict[str, list[float]] = {name: [] for name in cases}
    for _ in range(REPEATS):
        for name, argv in cases.items():
            times[name].append(_wall(argv))
    base = statistics.median(times["import numpy, scipy.linalg"])
    print(f"{'command':<40}{'median [s]':>12}{'vs import':>12}")
    for name, ts in times.items():
        med = statistics.median(ts)
        print(f"{name:<40}{med:>12.3f}{med / base:>11.2f}x")
    return 0


if __name__ == "__main__":
    sys.exit(main())
