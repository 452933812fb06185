#!/usr/bin/env python
"""Mutation checks: break the code on purpose, in a copy, and see which test fails.

Each mutation replaces one exact piece of text in one file of a temporary copy of the
working tree (the tracked and untracked, not ignored, files of ``git ls-files``, and a link
to the environment's ``.venv``), runs its pytest selection there with the copy's ``src``
first on ``PYTHONPATH``, and reports

* ``killed``   — the selection failed; every failing test is listed (``--first-failure``:
  the first only);
* ``survived`` — the selection passed although the code was broken: a missing test (or, for
  a mutation that changes nothing, such as a comment, the right answer);
* ``stale``    — the text to replace is not found exactly once (the source has moved on:
  update the mutation, do not read this as a pass);
* ``error``    — pytest ended otherwise (a timeout, a collection error): not a kill.

Each mutation states the outcome it should have (``expect``); the tool exits 0 only if every
outcome is the expected one.

The baseline comes first, always: every selection is run once on an unmodified copy, and if
any test fails there the tool reports no mutation at all (exit status 2, the failing tests
listed), since a kill would then say nothing about the mutation.  The working tree itself is
never modified.

Usage (from the repository root, with the workbook's environment)::

    python tools/mutation_check.py                 # every mutation
    python tools/mutation_check.py --list          # what they are
    python tools/mutation_check.py --only a,e      # some of them
    python tools/mutation_check.py --record docs/mutation-results.md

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
    expect: str = "killed"
    """The right outcome: ``killed`` for a fault, ``survived`` for a change that is none."""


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
        "src/wavenb/_cli_args.py",
        '    named = out is not None and out != "-"\n',
        "    named = out is not None\n",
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
    Mutation(
        "l", "the loss dropped from the command line's stability test of the beam (an "
             "undamped FE model decides; issue 28, item 12)",
        "src/wavenb/cli.py",
        "fe.eps * fe.element_stiffness,\n                                     gain,",
        "0.0 * fe.element_stiffness,\n                                     gain,",
        ("tests/test_cli.py", "tests/test_cli_edges.py")),
    Mutation(
        "m", "the viscous C dropped in the double-double dynamic stiffness, without "
             "test_doubledouble: the FE reference must not share the helper it checks "
             "(issue 28, item 12)",
        "src/wavenb/_doubledouble.py",
        "    C = None if C is None or not np.any(C) else np.asarray(C, dtype=complex)\n",
        "    C = None  # mutation: C dropped\n",
        ("tests", "--ignore=tests/test_docstrings.py", "--ignore=tests/test_doubledouble.py")),
    Mutation(
        "n", "g ≤ 0 on a --cell called stable by passivity without checking the cell "
             "(issue 28, item 1)",
        "src/wavenb/cli_cell.py",
        "    if gain <= 0.0 and check.passive:\n",
        "    if gain <= 0.0:\n",
        ("tests/test_cli_cell.py", "tests/test_cli_edges.py")),
    Mutation(
        "o", "the beam's loss as Rayleigh damping matched at --fmin and --fmax again: the "
             "verdict depends on the plotted band (issue 28, item 2)",
        "src/wavenb/cli.py",
        "        roots = loss_bracketed_roots(fe, np.zeros_like(fe.mass), "
        "fe.eps * fe.element_stiffness,\n",
        "        from .analysis.beam_model import viscous_damping\n"
        "        roots = loss_bracketed_roots(fe, viscous_damping(fe, (2 * np.pi * args.fmin, "
        "2 * np.pi * args.fmax), kind=\"rayleigh\"), 0.0 * fe.element_stiffness,\n",
        ("tests/test_cli.py", "tests/test_cli_edges.py")),
    Mutation(
        "z", "no change at all (a comment added): must survive, or the tool reports kills "
             "that are not there (issue 28, item 11)",
        "src/wavenb/cli.py",
        "CHUNK = 1024\n",
        "CHUNK = 1024  # mutation: a comment, nothing else\n",
        ("tests/test_cli.py",), expect="survived"),
]


SKIPPED_OUTSIDE_GIT = {".venv", ".git", "__pycache__", ".pytest_cache", ".ipynb_checkpoints"}
"""Folders not copied from a tree that is not a git checkout (a copy of this tool's own)."""


def _tree_files() -> list[bytes]:
    """The files to copy: ``git ls-files`` in a checkout; in a copy (no ``.git``, as when
    ``tests/test_mutation_check.py`` runs inside a mutation's copy) every file but caches."""
    try:
        return subprocess.run(
            ["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
            cwd=ROOT, capture_output=True, check=True).stdout.split(b"\0")
    except (subprocess.CalledProcessError, FileNotFoundError):
        if (ROOT / ".git").exists():
            raise
    names = []
    for folder, dirs, files in os.walk(ROOT):
        dirs[:] = [d for d in dirs if d not in SKIPPED_OUTSIDE_GIT]
        names += [os.fsencode(os.path.relpath(os.path.join(folder, f), ROOT)) for f in files]
    return names


def _copy_tree(dest: Path) -> None:
    for name in _tree_files():
        if not name:
            continue
        src = ROOT / os.fsdecode(name)
        if not src.is_file():
            continue  # deleted in the working tree
        target = dest / os.fsdecode(name)
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(src, target)
    # A git repository of its own, so that tests asking git what it ignores
    # (git check-ignore reads the copied .gitignore) see what they see in the checkout.
    subprocess.run(["git", "init", "-q"], cwd=dest, check=True)
    # ... with the unmodified copy as its one commit, so that tests comparing outputs with
    # git HEAD (make check-outputs) see the files they see in the checkout.
    subprocess.run(["git", "add", "-A"], cwd=dest, check=True)
    subprocess.run(["git", "-c", "user.name=mutation_check", "-c", "user.email=none@invalid",
                    "commit", "-q", "--no-gpg-sign", "-m", "copy"], cwd=dest, check=True)
    venv = ROOT / ".venv"
    if venv.exists():  # make -n in the tests runs recipes that name .venv/bin/python
        (dest / ".venv").symlink_to(venv.resolve(), target_is_directory=True)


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
         stop: bool = False, jobs: int = 1) -> tuple[int, str]:
    env = {**os.environ, "PYTHONPATH": str(tree / "src"), "OPENBLAS_NUM_THREADS": "1",
           "OMP_NUM_THREADS": "1", "MPLBACKEND": "Agg", "COLUMNS": "1000"}
    # loadfile: a notebook's cells (nbval) and a module's fixtures stay on one worker
    parallel = (["-p", "xdist", "-n", str(jobs), "--dist", "loadfile"] if jobs > 1 and not stop
                else [])
    cmd = [sys.executable, "-m", "pytest", *(["-x"] if stop else []), *parallel, "-q", "-rfE",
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


def _passed(output: str) -> int:
    """The number of passed tests in pytest's last summary line."""
    found = re.findall(r"(\d+) passed", output)
    return int(found[-1]) if found else 0


def baseline(selections: list[tuple[str, ...]], timeout: float, jobs: int = 1) -> list[dict]:
    """Run every selection once on an unmodified copy: ``{selection, passed, failures}``."""
    rows = []
    with tempfile.TemporaryDirectory(prefix="wavenb-mutation-baseline-") as tmp:
        tree = Path(tmp)
        _copy_tree(tree)
        for selection in selections:
            code, out = _run(tree, selection, timeout, stop=False, jobs=jobs)
            failures = _failures(out)
            if code != 0 and not failures:
                failures = [f"pytest exit {code}" + (": timeout" if code == -1 else "")]
            rows.append({"selection": selection, "passed": _passed(out),
                         "failures": failures if code != 0 else []})
    return rows


def check(m: Mutation, timeout: float, keep: bool, stop: bool = False, jobs: int = 1) -> dict:
    with tempfile.TemporaryDirectory(prefix=f"wavenb-mutation-{m.key}-") as tmp:
        tree = Path(tmp)
        _copy_tree(tree)
        if not _apply(tree, m):
            return {"key": m.key, "result": "stale", "test": f"text not found in {m.path}",
                    "seconds": 0.0}
        start = time.perf_counter()
        code, out = _run(tree, m.selection, timeout, stop, jobs)
        seconds = time.perf_counter() - start
        if keep:
            kept = Path(tempfile.mkdtemp(prefix=f"wavenb-mutation-{m.key}-out-"))
            (kept / "pytest.log").write_text(out)
        names = _failures(out)
        if code == 0:
            return {"key": m.key, "result": "survived", "test": "-", "seconds": seconds}
        if code == 1 and names:
            test = names[0] if stop else f"{len(names)} failed: " + "; ".join(names)
            return {"key": m.key, "result": "killed", "test": test, "seconds": seconds}
        what = "timeout" if code == -1 else f"pytest exit {code}"
        return {"key": m.key, "result": f"error ({what})", "test": _first_failure(out),
                "seconds": seconds}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--list", action="store_true", help="list the mutations and exit")
    parser.add_argument("--only", default=None, help="comma-separated keys, e.g. a,c,e")
    parser.add_argument("--timeout", type=float, default=1800.0, help="seconds per run")
    parser.add_argument("--keep-logs", action="store_true", help="keep each pytest log")
    parser.add_argument("--record", default=None, metavar="PATH",
                        help="also write the outcome as a Markdown table to PATH (no "
                             "timings: the same code gives the same file)")
    parser.add_argument("--first-failure", action="store_true",
                        help="stop each selection at its first failure (pytest -x) and name "
                             "only that test, instead of every test the mutation broke")
    parser.add_argument("--jobs", type=int, default=1,
                        help="pytest-xdist workers per selection (default 1)")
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
            print(f"{m.key:3s} {m.path}: {m.what} (expected: {m.expect})\n"
                  f"    pytest {' '.join(m.selection)}")
        return 0
    selections = list(dict.fromkeys(m.selection for m in chosen))
    base = baseline(selections, args.timeout, args.jobs)
    for row in base:
        state = "passes" if not row["failures"] else "FAILS: " + "; ".join(row["failures"])
        print(f"baseline: pytest {' '.join(row['selection'])}: {row['passed']} passed; {state}",
              flush=True)
    if any(row["failures"] for row in base):
        print("mutation_check: the baseline fails, so no mutation is reported (a kill would "
              "not be the mutation's); fix the failing tests first", file=sys.stderr)
        return 2
    unexpected = 0
    rows = []
    for m in chosen:
        r = check(m, args.timeout, args.keep_logs, args.first_failure, args.jobs)
        r["verdict"] = "as expected" if r["result"] == m.expect else "UNEXPECTED"
        unexpected += r["verdict"] != "as expected"
        rows.append((m, r))
        print(f"{r['key']:3s} {r['result']:9s} ({r['verdict']}) {r['seconds']:7.1f} s  "
              f"{r['test']}  — {m.what}", flush=True)
    if args.record:
        _write_record(Path(args.record), rows, base, not args.first_failure)
    return 1 if unexpected else 0


def _write_record(path: Path, rows: list, base: list[dict], all_failures: bool) -> None:
    """The outcome as Markdown, written by this tool (``--record``), not by hand."""
    def cell(text: str) -> str:
        return text.replace("|", "\\|").replace("\n", " ")

    lines = [
        "<!-- written by tools/mutation_check.py --record; do not edit by hand -->",
        "",
        "Baseline (every selection on an unmodified copy, run first; a failure there stops "
        "the tool before any mutation):",
        "",
    ]
    for row in base:
        lines.append(f"- `pytest {cell(' '.join(row['selection']))}`: {row['passed']} "
                     "passed, none failed")
    lines += [
        "",
        "| key | file | mutation | pytest selection | expected | result | verdict | "
        + ("failing tests" if all_failures else "first failing test") + " |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for m, r in rows:
        lines.append(f"| {m.key} | `{m.path}` | {cell(m.what)} | "
                     f"`pytest {cell(' '.join(m.selection))}` | {m.expect} | {r['result']} | "
                     f"{r['verdict']} | {cell(r['test'])} |")
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")


if __name__ == "__main__":
    import signal

    # SIGTERM unwinds like Ctrl-C: the running pytest is killed (subprocess.run does that on
    # any exception) and the temporary copies are removed.
    signal.signal(signal.SIGTERM, lambda signum, frame: sys.exit(143))
    sys.exit(main())
