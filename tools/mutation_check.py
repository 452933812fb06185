#!/usr/bin/env python
"""Mutation checks: break the code on purpose, in a copy, and see which test fails.

Each mutation replaces one exact piece of text in one file of a temporary copy of the
working tree (the tracked and untracked, not ignored, files of ``git ls-files``), runs its
pytest selection there with the copy's ``src`` first on ``PYTHONPATH``, and reports

* ``killed``   — the selection failed (the first failing test is named);
* ``survived`` — the selection passed although the code was broken: a missing test;
* ``stale``    — the text to replace is not found exactly once (the source has moved on:
  update the mutation, do not read this as a pass).

The working tree itself is never modified.  With ``--baseline`` each selection is first run
on an unmodified copy and must pass, so that a kill means the mutation and not a test that
fails anyway.

Usage (from the repository root, with the workbook's environment)::

    python tools/mutation_check.py                 # every mutation
    python tools/mutation_check.py --list          # what they are
    python tools/mutation_check.py --only a,e      # some of them
    python tools/mutation_check.py --baseline --only c

This is not part of ``make test`` (each mutation runs a test selection; all of them together
take minutes).  docs/mutation-checks.md records the outcome.
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
UNIT = ("tests", "--ignore=tests/test_docstrings.py")
"""The unit tests, without the docstring audit (it fails today for objects still being
documented, and is no physics test)."""
NBVAL = ["--nbval", "--nbval-current-env", "--nbval-sanitize-with", "notebooks/sanitize.cfg"]


@dataclass(frozen=True)
class Mutation:
    key: str
    what: str
    path: str
    old: str
    new: str
    selection: tuple[str, ...]


MUTATIONS = [
    Mutation(
        "a", "support stiffness k1 × (1 + 1e-6) in the library's support transfer matrix "
             "(the wave model's supports; the FE model keeps k1)",
        "src/wavenb/model/element.py",
        "    return gen.support_transfer_matrix(support.k1, support.k2)",
        "    return gen.support_transfer_matrix(support.k1 * (1 + 1e-6), support.k2)",
        UNIT),
    Mutation(
        "b", "mass-matrix entry M[0, 0] × (1 + 1e-3) in the generated closed forms",
        "src/wavenb/model/_generated.py",
        "    out[..., 0, 0] = _x1\n    out[..., 0, 1] = _x3\n",
        "    out[..., 0, 0] = _x1 * (1 + 1e-3)\n    out[..., 0, 1] = _x3\n",
        UNIT),
    Mutation(
        "b2", "as b, without the test that the generated file is byte-identical to a fresh "
              "generation: do the physics tests see a wrong mass entry?",
        "src/wavenb/model/_generated.py",
        "    out[..., 0, 0] = _x1\n    out[..., 0, 1] = _x3\n",
        "    out[..., 0, 0] = _x1 * (1 + 1e-3)\n    out[..., 0, 1] = _x3\n",
        (*UNIT, "-k", "not generated_module_is_what_the_derivation_prints")),
    Mutation(
        "c", "λ order swapped: the left-going waves returned first, the right-going second",
        "src/wavenb/waves/decomposition.py",
        "    order = np.concatenate([order_right, order_left], axis=-1)",
        "    order = np.concatenate([order_left, order_right], axis=-1)",
        UNIT),
    Mutation(
        "c2", "right/left classification inverted (|λ| > 1 taken as right-going)",
        "src/wavenb/waves/decomposition.py",
        "    right = log_mod < 0\n",
        "    right = log_mod > 0\n",
        UNIT),
    Mutation(
        "d", "compensator gain × 1.005 where notebook 07 reads data/model.json's gain",
        "notebooks/07_closed_loop_figure6.ipynb",
        '"g = model_json[\\"controller\\"][\\"gain\\"]\\n"',
        '"g = 1.005 * model_json[\\"controller\\"][\\"gain\\"]\\n"',
        (*NBVAL, "notebooks/07_closed_loop_figure6.ipynb")),
    Mutation(
        "d2", "compensator gain × 1.005 in the committed data/model.json (as if notebook 06 "
              "had written a different gain): the data tests must see it",
        "data/model.json",
        None,  # type: ignore[arg-type]  (a computed edit, see _apply)
        None,  # type: ignore[arg-type]
        UNIT),
    Mutation(
        "e", "the CLI's non-finite guard removed",
        "src/wavenb/cli.py",
        "        if not np.all(finite):  # the non-finite guard: never write inf or nan\n",
        "        if False:  # mutation: guard removed\n",
        ("tests/test_cli.py",)),
    Mutation(
        "f", "BeamParameters' length range check removed (issue 13's 1e-160 / 1e80 m)",
        "src/wavenb/model/parameters.py",
        "        if not low <= self.length <= high:\n",
        "        if False:  # mutation: range check removed\n",
        ("tests/test_element.py", "tests/test_cli.py")),
    Mutation(
        "g", "--out - written to a file named '-' again",
        "src/wavenb/cli.py",
        '    if out is not None and out != "-":\n',
        "    if out is not None:\n",
        ("tests/test_cli.py",)),
    Mutation(
        "h", "atomic_open replaces a symbolic link instead of writing through it",
        "src/wavenb/io.py",
        "    target = Path(os.path.realpath(os.fspath(path)))\n",
        "    target = Path(os.fspath(path))\n",
        ("tests/test_io.py", "tests/test_cli.py")),
    Mutation(
        "i", "rows collected in memory and written at the end (no streaming)",
        "src/wavenb/cli.py",
        "            for freq, h in iter_frf(args, progress=True):\n"
        "                sink.write(_rows(freq, h).encode(\"ascii\"))\n",
        "            parts = [_rows(freq, h) for freq, h in iter_frf(args, progress=True)]\n"
        "            sink.write(\"\".join(parts).encode(\"ascii\"))\n",
        ("tests/test_cli.py",)),
    Mutation(
        "j", "the closed loop's stability not checked",
        "src/wavenb/cli.py",
        "    if args.gain is not None:\n        verdict = closed_loop_stability(args)\n",
        "    if False:\n        verdict = closed_loop_stability(args)\n",
        ("tests/test_cli.py",)),
    Mutation(
        "k", "a failure of the environment reported with status 2 (bad input) instead of 1",
        "src/wavenb/cli.py",
        "        return _fail(str(exc), 1)\n",
        "        return _fail(str(exc), 2)\n",
        ("tests/test_cli.py",)),
]


def _copy_tree(dest: Path) -> None:
    files = subprocess.run(
        ["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
        cwd=ROOT, capture_output=True, check=True).stdout.split(b"\0")
    for name in files:
        if not name:
            continue
        src = ROOT / os.fsdecode(name)
        if not src.is_file():
            continue  # deleted in the working tree
        target = dest / os.fsdecode(name)
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(src, target)


def _apply(tree: Path, m: Mutation) -> bool:
    path = tree / m.path
    text = path.read_text(encoding="utf-8")
    if m.key == "d2":
        import json

        data = json.loads(text)
        data["controller"]["gain"] = 1.005 * float(data["controller"]["gain"])
        path.write_text(json.dumps(data, indent=2) + "\n", encoding="utf-8")
        return True
    if text.count(m.old) != 1:
        return False
    path.write_text(text.replace(m.old, m.new), encoding="utf-8")
    return True


def _run(tree: Path, selection: tuple[str, ...], timeout: float,
         stop: bool = True) -> tuple[int, str]:
    env = {**os.environ, "PYTHONPATH": str(tree / "src"), "OPENBLAS_NUM_THREADS": "1",
           "OMP_NUM_THREADS": "1", "MPLBACKEND": "Agg", "COLUMNS": "1000"}
    cmd = [sys.executable, "-m", "pytest", *(["-x"] if stop else []), "-q", "-rf",
           "-p", "no:cacheprovider", *selection]
    try:
        proc = subprocess.run(cmd, cwd=tree, env=env, capture_output=True, text=True,
                              timeout=timeout)
    except subprocess.TimeoutExpired:
        return -1, "timeout"
    return proc.returncode, proc.stdout + proc.stderr


def _failures(output: str) -> list[str]:
    """The failing test ids of pytest's ``-rf`` summary (ids may contain spaces)."""
    return [m.group(2) for m in re.finditer(r"^(FAILED|ERROR) (.+?)(?: - .*)?$", output,
                                            re.MULTILINE)]


def _first_failure(output: str) -> str:
    names = _failures(output)
    return names[0] if names else "(no test named; see the output)"


def check(m: Mutation, baseline: bool, timeout: float, keep: bool, stop: bool = True) -> dict:
    with tempfile.TemporaryDirectory(prefix=f"wavenb-mutation-{m.key}-") as tmp:
        tree = Path(tmp)
        _copy_tree(tree)
        if baseline:
            code, out = _run(tree, m.selection, timeout)
            if code != 0:
                return {"key": m.key, "result": "baseline fails",
                        "test": _first_failure(out), "seconds": 0.0}
        if not _apply(tree, m):
            return {"key": m.key, "result": "stale", "test": f"text not found in {m.path}",
                    "seconds": 0.0}
        start = time.perf_counter()
        code, out = _run(tree, m.selection, timeout, stop)
        seconds = time.perf_counter() - start
        if keep:
            kept = Path(tempfile.mkdtemp(prefix=f"wavenb-mutation-{m.key}-out-"))
            (kept / "pytest.log").write_text(out)
        if code == 0:
            return {"key": m.key, "result": "survived", "test": "-", "seconds": seconds}
        if code in (1,):
            names = _failures(out)
            test = _first_failure(out) if stop else f"{len(names)} failed: " + "; ".join(names)
            return {"key": m.key, "result": "killed", "test": test, "seconds": seconds}
        return {"key": m.key, "result": f"error (pytest exit {code})",
                "test": _first_failure(out), "seconds": seconds}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--list", action="store_true", help="list the mutations and exit")
    parser.add_argument("--only", default=None, help="comma-separated keys, e.g. a,c,e")
    parser.add_argument("--baseline", action="store_true",
                        help="first check that each selection passes unmodified")
    parser.add_argument("--timeout", type=float, default=1800.0, help="seconds per run")
    parser.add_argument("--keep-logs", action="store_true", help="keep each pytest log")
    parser.add_argument("--record", default=None, metavar="PATH",
                        help="also write the outcome as a Markdown table to PATH (no "
                             "timings: the same code gives the same file)")
    parser.add_argument("--all-failures", action="store_true",
                        help="run each selection to the end (no -x) and list every failing "
                             "test, not only the first")
    args = parser.parse_args(argv)
    chosen = MUTATIONS
    if args.only:
        keys = set(args.only.split(","))
        unknown = keys - {m.key for m in MUTATIONS}
        if unknown:
            parser.error(f"unknown mutation keys: {sorted(unknown)}")
        chosen = [m for m in MUTATIONS if m.key in keys]
    if args.list:
        for m in chosen:
            print(f"{m.key:3s} {m.path}: {m.what}\n    pytest {' '.join(m.selection)}")
        return 0
    survived = 0
    rows = []
    for m in chosen:
        r = check(m, args.baseline, args.timeout, args.keep_logs, not args.all_failures)
        survived += r["result"] != "killed"
        rows.append((m, r))
        print(f"{r['key']:3s} {r['result']:9s} {r['seconds']:7.1f} s  {r['test']}  — {m.what}",
              flush=True)
    if args.record:
        _write_record(Path(args.record), rows, args.all_failures)
    return 1 if survived else 0


def _write_record(path: Path, rows: list, all_failures: bool) -> None:
    """The outcome as Markdown, written by this tool (``--record``), not by hand."""
    def cell(text: str) -> str:
        return text.replace("|", "\\|").replace("\n", " ")

    lines = [
        "<!-- written by tools/mutation_check.py --record; do not edit by hand -->",
        "",
        "| key | file | mutation | pytest selection | result | "
        + ("failing tests" if all_failures else "first failing test") + " |",
        "|---|---|---|---|---|---|",
    ]
    for m, r in rows:
        lines.append(f"| {m.key} | `{m.path}` | {cell(m.what)} | "
                     f"`pytest {cell(' '.join(m.selection))}` | {r['result']} | "
                     f"{cell(r['test'])} |")
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")


if __name__ == "__main__":
    sys.exit(main())
