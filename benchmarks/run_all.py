"""Run every benchmark and write their tables to ``benchmarks/RESULTS.md``.

``make bench`` runs this.  The README's performance section carries ``RESULTS.md`` verbatim
between its ``benchmarks`` markers (``tests/test_readme.py`` checks that), so every timing the
README quotes comes from the last benchmark run, on the machine named in the file.
"""

from __future__ import annotations

import os
import platform
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
BENCHES = (
    ("Start-up of the command line", "bench_startup.py"),
    ("Free-end receptance, wave model against the baselines", "bench_frf.py"),
    ("General FE cells: condensation, wave split and chains", "bench_cells.py"),
    ("The wave engine at real sizes: pywfe, the eigenvalue floor, growth", "bench_engine.py"),
    ("Wall time of the two commands", "bench_wall.py"),
)


def main(argv: list[str]) -> int:
    import numpy
    import scipy
    from bench_frf import _cpu_model  # this folder is on sys.path when run as a script

    # --skip-wall leaves out bench_wall.py (which runs make workbook and make test itself).
    benches = [b for b in BENCHES if not ("--skip-wall" in argv and b[1] == "bench_wall.py")]

    parts = [
        "<!-- Written by 'make bench' (benchmarks/run_all.py); do not edit. -->",
        f"Measured on {os.cpu_count()} cores ({_cpu_model()}), Python "
        f"{platform.python_version()}, numpy {numpy.__version__}, scipy {scipy.__version__}.",
    ]
    for title, script in benches:
        print(f"bench: {script}", file=sys.stderr, flush=True)
        out = subprocess.run([sys.executable, str(HERE / script)], check=True,
                             stdout=subprocess.PIPE, text=True).stdout
        parts += ["", f"**{title}** (`benchmarks/{script}`):", "", "```", out.rstrip("\n"), "```"]
    (HERE / "RESULTS.md").write_text("\n".join(parts) + "\n", encoding="utf-8")
    print("bench: wrote benchmarks/RESULTS.md", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
