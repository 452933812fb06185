"""make check-outputs: are the regenerated outputs the committed ones, within their stated bounds?

Compares every tracked file of ``data/``, ``figures/`` and ``notebooks/*.ipynb`` in the work
tree with its committed version (``git show HEAD:<path>``; ``--against REV`` for another), and
exits 0 only when every difference is within the file's tolerance.  It names each file that
moved, and by how much (the largest difference as a share of its bound), and each that failed.

The rules, by kind of file:

- **CSV data files**: value by value, within the bound the registry
  (``wavenb.paper.datafiles.DATA_FILES``, :class:`~wavenb.paper.datafiles.Tolerance`) states
  for the column: ``|new - old| <= abs + rel * scale`` (``scale`` the larger modulus of the
  two for the columns ``_re``/``_im`` of a complex quantity).  The frequency column is a grid
  (exact): it may move within its own bound (a located peak moves with round-off), and a value
  of another column may then move by its bound plus the grid's move times the column's local
  slope (twice the larger of the two one-sided difference quotients of the committed rows: a
  chord underestimates the tangent near a resonance).  The
  header and the number of rows must be the same.
- **JSON data files**: every number within the bound of the first pattern its dotted path
  matches; every other leaf (text, booleans, integers, keys) equal.  The provenance is
  compared exactly.
- **Text** (Markdown data files, the notebooks' text outputs): token by token.  A number with
  a decimal point or an exponent may differ by one unit of its last printed digit (a value
  that sits on a rounding boundary of the printed digits flips with round-off); integers,
  words and signs must be equal.  The notebooks' text first goes through the same masks as
  nbval (``notebooks/sanitize.cfg``).
- **Notebooks**: the same cells with the same sources and the same kinds of output; images
  inside a notebook are not compared (they are the figures, below), nor, as under nbval, the
  outputs of a cell marked ``# NBVAL_IGNORE_OUTPUT`` (a table of round-off whose verdict the
  cell before prints).
- **Figures** (PNG, PDF): a figure is drawn from the data its notebook computes, and the
  notebook prints a digest of what is visible (``plotting.figure_digest``: every point to
  1/1000 of its axes), which the notebook comparison holds equal.  A figure file passes when
  that digest line is unchanged in the notebook that shows it and, for a PNG, the pixel size
  is the same; which pixels changed (anti-aliasing of a line that moved by round-off) is
  reported, not judged, and a PDF's bytes are not compared.

Run as ``python tools/check_outputs.py [--against REV] [PATH ...]``.
"""

from __future__ import annotations

import argparse
import configparser
import io
import json
import math
import re
import subprocess
import sys
import tempfile
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))

from wavenb import io as wio  # noqa: E402
from wavenb.paper.datafiles import DATA_FILES  # noqa: E402

#: A number token: digits with a decimal point and/or an exponent, or an integer; not part of
#: a word (a hexadecimal digest such as ``6eeaa8917ed2`` is a word).
NUMBER = re.compile(r"(?<![\w.])[-+−]?(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+−]?\d+)?(?![\w.])")
#: The grid's move is allowed for with this multiple of the local slope: the difference
#: quotient of two grid rows (a chord) underestimates the tangent near a resonance whose width
#: is comparable with the grid step, by up to about this factor.
SLOPE_SAFETY = 2.0
#: The line a notebook prints under each figure it shows.
DIGEST_LINE = re.compile(r"figure (\S+?)\.(?:png|pdf|svg), data digest ([0-9a-f]+)")


@dataclass
class Result:
    """The outcome of comparing one file."""

    path: str
    moved: bool = False
    failures: list[str] = field(default_factory=list)
    worst: float = 0.0          # largest |difference| / bound over the file
    where: str = ""             # where the worst difference is

    @property
    def ok(self) -> bool:
        return not self.failures

    def note(self, share: float, where: str) -> None:
        if share > 0:
            self.moved = True
        if share > self.worst:
            self.worst, self.where = share, where


# ------------------------------------------------------------------------------------------
# git
# ------------------------------------------------------------------------------------------


def git(*args: str) -> bytes:
    return subprocess.run(["git", *args], cwd=ROOT, check=True, capture_output=True).stdout


def committed(path: str, rev: str) -> bytes | None:
    run = subprocess.run(["git", "show", f"{rev}:{path}"], cwd=ROOT, capture_output=True)
    return run.stdout if run.returncode == 0 else None


def tracked(rev: str) -> list[str]:
    names = git("ls-tree", "-r", "--name-only", rev, "--", "data", "figures", "notebooks")
    return [n for n in names.decode().splitlines()
            if n.startswith(("data/", "figures/")) or re.fullmatch(r"notebooks/\d\d\w*\.ipynb", n)]


# ------------------------------------------------------------------------------------------
# text
# ------------------------------------------------------------------------------------------


def _unit(token: str) -> float | None:
    """One unit of the last printed digit of a decimal token; ``None`` for an integer or a
    claim such as ``1e-9`` (no decimal point), which must be equal."""
    t = token.replace("−", "-").lstrip("+-")
    mant, _, exp = t.lower().partition("e")
    if "." not in mant:
        return None
    decimals = len(mant.partition(".")[2])
    return 10.0 ** (int(exp or 0) - decimals)


def _value(token: str) -> float:
    return float(token.replace("−", "-"))


def compare_text(old: str, new: str, result: Result, where: str) -> None:
    """Token by token; decimal numbers within one unit of their last printed digit."""
    if old == new:
        return
    old_nums, new_nums = NUMBER.findall(old), NUMBER.findall(new)
    if NUMBER.sub("#", old) != NUMBER.sub("#", new) or len(old_nums) != len(new_nums):
        line = next((f"{a!r} -> {b!r}" for a, b in zip(old.splitlines(), new.splitlines(),
                                                       strict=False) if a != b), "")
        result.failures.append(f"{where}: the text changed beyond its numbers: {line[:300]}")
        return
    for a, b in zip(old_nums, new_nums, strict=True):
        if a == b:
            continue
        ua, ub = _unit(a), _unit(b)
        if ua is None or ub is None:
            result.failures.append(f"{where}: {a} -> {b} (an integer or a claim: exact)")
            continue
        bound = max(ua, ub) * (1 + 1e-9)
        diff = abs(_value(a) - _value(b))
        if diff > bound:
            result.failures.append(f"{where}: {a} -> {b}, more than one unit of the last "
                                   f"printed digit")
        else:
            result.note(diff / bound, f"{where}: {a} -> {b}")


# ------------------------------------------------------------------------------------------
# data files
# ------------------------------------------------------------------------------------------


def _scales(table: dict[str, np.ndarray], column: str) -> np.ndarray:
    if column.endswith(("_re", "_im")) and f"{column[:-3]}_re" in table \
            and f"{column[:-3]}_im" in table:
        return np.hypot(table[f"{column[:-3]}_re"], table[f"{column[:-3]}_im"])
    return np.abs(table[column])


def _slope(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Per row, the larger of the two one-sided difference quotients |dy/dx|."""
    if x.size < 2:
        return np.zeros_like(y)
    q = np.abs(np.diff(y)) / np.maximum(np.abs(np.diff(x)), np.finfo(float).tiny)
    return np.maximum(np.concatenate([q[:1], q]), np.concatenate([q, q[-1:]]))


def _read_csv(data: bytes) -> dict[str, np.ndarray]:
    """The columns of a CSV data file's bytes (wavenb.io.read_csv reads from a path)."""
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "data.csv"
        path.write_bytes(data)
        return wio.read_csv(path)


def compare_csv(name: str, old: bytes, new: bytes, result: Result) -> None:
    entry = DATA_FILES[name]
    a, b = _read_csv(old), _read_csv(new)
    if list(a) != list(b):
        result.failures.append(f"columns {list(a)} -> {list(b)}")
        return
    rows = {len(v) for v in a.values()} | {len(v) for v in b.values()}
    if len(rows) != 1:
        result.failures.append(f"rows {len(next(iter(a.values())))} -> "
                               f"{len(next(iter(b.values())))}")
        return
    grid = next((c for c in a if entry.column_tolerance(c).exact), None)
    moves = np.zeros(next(iter(rows)))
    if grid is not None:
        tol = entry.column_tolerance(grid)
        moves = np.abs(b[grid] - a[grid])
        bound = tol.bound(np.maximum(np.abs(a[grid]), np.abs(b[grid])))
        _judge(result, grid, moves, bound, a[grid])
    for column in a:
        if column == grid:
            continue
        tol = entry.column_tolerance(column)
        diff = np.abs(b[column] - a[column])
        bound = tol.bound(np.maximum(_scales(a, column), _scales(b, column)))
        if grid is not None:
            bound = bound + SLOPE_SAFETY * moves * _slope(a[grid], a[column])
        _judge(result, column, diff, bound, a[grid] if grid is not None else None)


def _judge(result: Result, column: str, diff: np.ndarray, bound: np.ndarray,
           grid: np.ndarray | None) -> None:
    share = np.where(bound > 0, diff / np.where(bound > 0, bound, 1.0),
                     np.where(diff > 0, np.inf, 0.0))
    i = int(np.argmax(share))
    at = f"column {column}, row {i + 1}" + (f" ({grid[i]:.6g} Hz)" if grid is not None else "")
    if share[i] > 1:
        result.failures.append(f"{at}: |difference| {diff[i]:.2e} > bound {bound[i]:.2e} "
                               f"({int(np.sum(share > 1))} values beyond their bound)")
    result.note(float(share[i]), at)


def _leaves(obj: object, path: str = "") -> Iterable[tuple[str, object]]:
    if isinstance(obj, dict):
        yield path + "{}", sorted(obj)
        for k, v in obj.items():
            yield from _leaves(v, f"{path}.{k}" if path else str(k))
    elif isinstance(obj, list):
        yield path + "[]", len(obj)
        for i, v in enumerate(obj):
            yield from _leaves(v, f"{path}.{i}" if path else str(i))
    else:
        yield path, obj


def compare_json(name: str | None, old: bytes, new: bytes, result: Result) -> None:
    a, b = dict(_leaves(json.loads(old))), dict(_leaves(json.loads(new)))
    if a.keys() != b.keys():
        result.failures.append(f"keys differ: {sorted(a.keys() ^ b.keys())[:5]}")
        return
    entry = DATA_FILES.get(name) if name else None
    for path, va in a.items():
        vb = b[path]
        if va == vb and type(va) is type(vb):
            continue
        floats = all(isinstance(v, float | int) and not isinstance(v, bool) for v in (va, vb))
        if entry is None or path.startswith("provenance") or not floats \
                or not (isinstance(va, float) or isinstance(vb, float)):
            result.failures.append(f"{path}: {va!r} -> {vb!r}")
            continue
        tol = entry.key_tolerance(path)
        bound = tol.bound(max(abs(va), abs(vb)))
        diff = abs(vb - va)
        if diff > bound:
            result.failures.append(f"{path}: {va!r} -> {vb!r}, |difference| {diff:.2e} > "
                                   f"bound {bound:.2e}")
        result.note(diff / bound if bound > 0 else math.inf, path)


# ------------------------------------------------------------------------------------------
# notebooks and figures
# ------------------------------------------------------------------------------------------


def _sanitizers() -> list[tuple[re.Pattern[str], str]]:
    cfg = configparser.ConfigParser(interpolation=None)
    cfg.read(ROOT / "notebooks" / "sanitize.cfg", encoding="utf-8")
    return [(re.compile(cfg[s]["regex"]), cfg[s]["replace"]) for s in cfg.sections()]


SANITIZE = _sanitizers()


def _sanitize(text: str) -> str:
    for pattern, replace in SANITIZE:
        text = pattern.sub(replace, text)
    return text


def _texts(output: dict) -> list[tuple[str, str]]:
    """The text parts of one output, by kind (images left out)."""
    if output.get("output_type") == "stream":
        text = output["text"]
        return [(output.get("name", "stream"), "".join(text) if isinstance(text, list) else text)]
    if output.get("output_type") == "error":
        return [("error", output.get("ename", "") + ": " + output.get("evalue", ""))]
    parts = []
    for kind, value in sorted(output.get("data", {}).items()):
        if kind.startswith("text/") or kind.endswith("json"):
            parts.append((kind, "".join(value) if isinstance(value, list) else str(value)))
        else:
            parts.append((kind, ""))       # an image: its presence, not its bytes
    return parts


def _ignored(cell: dict) -> bool:
    source = "".join(cell.get("source", ""))
    tags = cell.get("metadata", {}).get("tags", [])
    return "NBVAL_IGNORE_OUTPUT" in source or "nbval-ignore-output" in tags


def compare_notebook(old: bytes, new: bytes, result: Result) -> None:
    a, b = json.loads(old), json.loads(new)
    if len(a["cells"]) != len(b["cells"]):
        result.failures.append(f"cells {len(a['cells'])} -> {len(b['cells'])}")
        return
    for k, (ca, cb) in enumerate(zip(a["cells"], b["cells"], strict=True)):
        if "".join(ca.get("source", "")) != "".join(cb.get("source", "")):
            result.failures.append(f"cell {k}: the source changed")
            continue
        if _ignored(ca):
            continue        # as nbval: its content is checked by a compared verdict
        oa, ob = ca.get("outputs", []), cb.get("outputs", [])
        ta = [p for o in oa for p in _texts(o)]
        tb = [p for o in ob for p in _texts(o)]
        if [kind for kind, _ in ta] != [kind for kind, _ in tb]:
            result.failures.append(f"cell {k}: kinds of output "
                                   f"{[kind for kind, _ in ta]} -> {[kind for kind, _ in tb]}")
            continue
        for (kind, x), (_, y) in zip(ta, tb, strict=True):
            compare_text(_sanitize(x), _sanitize(y), result, f"cell {k} {kind}")


def digests(notebook: bytes) -> dict[str, str]:
    """Figure stem -> the data digest the notebook printed under it."""
    found = {}
    for cell in json.loads(notebook)["cells"]:
        for output in cell.get("outputs", []):
            for _, text in _texts(output):
                for stem, digest in DIGEST_LINE.findall(text):
                    found[stem] = digest
    return found


def _png_size(data: bytes) -> tuple[int, int] | None:
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        return None
    return int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")


def _pixel_share(old: bytes, new: bytes) -> float | None:
    """Share of the pixels that differ (None if the images cannot be read)."""
    try:
        import matplotlib.image as mpimg
        pa, pb = mpimg.imread(io.BytesIO(old)), mpimg.imread(io.BytesIO(new))
    except Exception:  # noqa: BLE001 - reported as unreadable, not judged
        return None
    if pa.shape != pb.shape:
        return None
    return float(np.mean(np.any(pa != pb, axis=-1) if pa.ndim == 3 else pa != pb))


def compare_figure(path: str, old: bytes, new: bytes, result: Result,
                   old_digests: dict[str, str], new_digests: dict[str, str]) -> None:
    stem = Path(path).stem
    if stem not in old_digests:
        result.failures.append("no notebook prints a data digest for this figure")
        return
    if new_digests.get(stem) != old_digests[stem]:
        result.failures.append(f"its data digest changed: {old_digests[stem]} -> "
                               f"{new_digests.get(stem)}")
        return
    if path.endswith(".png"):
        if _png_size(old) != _png_size(new):
            result.failures.append(f"pixel size {_png_size(old)} -> {_png_size(new)}")
            return
        share = _pixel_share(old, new)
        result.moved = True
        result.where = (f"{100 * share:.2f} % of the pixels differ" if share is not None
                        else "pixels not readable")
    else:
        result.moved = True
        result.where = "PDF bytes differ (not compared)"


# ------------------------------------------------------------------------------------------
# driver
# ------------------------------------------------------------------------------------------


def compare_file(path: str, old: bytes | None, new: bytes | None,
                 old_digests: dict[str, str] | None = None,
                 new_digests: dict[str, str] | None = None) -> Result:
    """Compare one output file's committed bytes ``old`` with the regenerated ``new``."""
    result = Result(path)
    if old is None or new is None:
        result.failures.append("missing in the work tree" if new is None else "not committed")
        return result
    if old == new:
        return result
    name = Path(path).name
    try:
        if path.startswith("data/") and name.endswith(".csv"):
            compare_csv(name, old, new, result)
        elif path.startswith("data/") and name.endswith(".json"):
            compare_json(name if name in DATA_FILES else None, old, new, result)
        elif path.startswith("data/"):
            compare_text(old.decode("utf-8"), new.decode("utf-8"), result, "text")
        elif path.endswith(".ipynb"):
            compare_notebook(old, new, result)
        elif path.startswith("figures/"):
            compare_figure(path, old, new, result, old_digests or {}, new_digests or {})
        else:
            result.failures.append("bytes differ")
    except (ValueError, KeyError, json.JSONDecodeError) as err:
        result.failures.append(f"cannot be compared: {err}")
    result.moved = True
    return result


def check(paths: list[str], read_old, read_new) -> list[Result]:
    """Compare every path; ``read_old``/``read_new`` give a path's bytes or None."""
    notebooks = [p for p in paths if p.endswith(".ipynb")]
    old_d: dict[str, str] = {}
    new_d: dict[str, str] = {}
    for nb in notebooks:
        for store, read in ((old_d, read_old), (new_d, read_new)):
            data = read(nb)
            if data is not None:
                store.update(digests(data))
    return [compare_file(p, read_old(p), read_new(p), old_d, new_d) for p in paths]


def report(results: list[Result], out=sys.stdout) -> int:
    moved = [r for r in results if r.moved]
    failed = [r for r in results if not r.ok]
    for r in moved:
        if r.ok:
            how = (f"largest difference {r.worst:.2g} of its bound, at {r.where}"
                   if r.worst > 0 else r.where or "only masked round-off (notebooks/"
                   "sanitize.cfg), cells nbval ignores or metadata differ")
            print(f"moved, within tolerance: {r.path}: {how}", file=out)
    for r in failed:
        print(f"BEYOND TOLERANCE: {r.path}:", file=out)
        for line in r.failures[:10]:
            print(f"    {line}", file=out)
        if len(r.failures) > 10:
            print(f"    ... and {len(r.failures) - 10} more", file=out)
    print(f"check-outputs: {len(results)} files compared, {len(moved)} moved, "
          f"{len(failed)} beyond their tolerance", file=out)
    return 1 if failed else 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="tools/check_outputs.py", description=__doc__.split(
        "\n")[0])
    parser.add_argument("--against", default="HEAD", help="the committed revision (HEAD)")
    parser.add_argument("paths", nargs="*", help="files to compare (default: every tracked "
                        "file of data/, figures/ and the notebooks)")
    args = parser.parse_args(argv)
    paths = args.paths or tracked(args.against)

    def read_new(p: str) -> bytes | None:
        f = ROOT / p
        return f.read_bytes() if f.is_file() else None

    def read_old(p: str) -> bytes | None:
        return committed(p, args.against)

    extra = sorted(str(p.relative_to(ROOT)) for d in ("data", "figures")
                   for p in (ROOT / d).iterdir() if p.is_file()) if not args.paths else []
    untracked = [p for p in extra if p not in paths]
    results = check(paths + untracked, read_old, read_new)
    return report(results)


if __name__ == "__main__":
    raise SystemExit(main())
