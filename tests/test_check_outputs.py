"""make check-outputs (tools/check_outputs.py): the committed outputs pass against themselves,
a data value moved beyond its stated bound fails (naming the file and the column), and one
moved within it passes and is reported as moved.  The bounds are the registry's
(wavenb.paper.datafiles.DATA_FILES); a file missing from the registry fails."""

from __future__ import annotations

import importlib.util
import io
import json
import subprocess
import sys

import numpy as np
import pytest

from wavenb import io as wio
from wavenb.paper.datafiles import DATA_FILES
from wavenb.paper.paths import repo_root

ROOT = repo_root()
_spec = importlib.util.spec_from_file_location("check_outputs", ROOT / "tools" / "check_outputs.py")
co = importlib.util.module_from_spec(_spec)
sys.modules["check_outputs"] = co        # dataclasses look their module up there
_spec.loader.exec_module(co)


def _head(path: str) -> bytes:
    data = co.committed(path, "HEAD")
    assert data is not None, f"{path} is not committed"
    return data


def _csv_bytes(table: dict[str, np.ndarray]) -> bytes:
    return wio.csv_text(table, bounds={c: None for c in table}).encode("ascii")


def test_every_committed_output_passes_against_itself() -> None:
    paths = co.tracked("HEAD")
    assert any(p.startswith("data/") for p in paths) and any(p.endswith(".ipynb") for p in paths)
    results = co.check(paths, _head, _head)
    assert [r.path for r in results if not r.ok] == []
    assert not any(r.moved for r in results)


def test_every_csv_column_and_json_number_has_a_stated_bound() -> None:
    for name, entry in DATA_FILES.items():
        assert entry.tolerances, f"{name} states no tolerance"
        assert all(t.basis for t in entry.tolerances.values()), name
        if name.endswith(".csv"):
            for column in entry.units:
                entry.column_tolerance(column)
        elif name.endswith(".json"):
            for path, value in co._leaves(json.loads(_head(f"data/{name}"))):
                if isinstance(value, float):
                    entry.key_tolerance(path)


def _fig6_moved(factor: float) -> tuple[co.Result, float]:
    """fig6_frf.csv with one closed-loop value moved by ``factor`` times its stated bound."""
    old = _head("data/fig6_frf.csv")
    table = co._read_csv(old)
    row = 100
    z = abs(complex(table["closed_re"][row], table["closed_im"][row]))
    bound = DATA_FILES["fig6_frf.csv"].column_tolerance("closed_re").bound(z)
    table["closed_re"][row] += factor * bound
    return co.compare_file("data/fig6_frf.csv", old, _csv_bytes(table)), bound


def test_a_data_value_moved_beyond_its_bound_fails_and_is_named() -> None:
    result, _ = _fig6_moved(3.0)
    assert not result.ok
    assert any("column closed_re, row 101" in line and "beyond their bound" in line
               for line in result.failures), result.failures
    out = io.StringIO()
    assert co.report([result], out) == 1
    assert "BEYOND TOLERANCE: data/fig6_frf.csv" in out.getvalue()


def test_a_data_value_moved_within_its_bound_passes_and_is_reported() -> None:
    result, _ = _fig6_moved(0.5)
    assert result.ok and result.moved, result.failures
    assert 0.4 < result.worst <= 0.5 + 1e-6 and "closed_re" in result.where
    out = io.StringIO()
    assert co.report([result], out) == 0
    assert "moved, within tolerance: data/fig6_frf.csv" in out.getvalue()


def test_a_moved_grid_point_is_allowed_for_by_the_local_slope() -> None:
    """A located peak that moves within the grid's bound carries its values along."""
    old = _head("data/fig6_frf.csv")
    table = co._read_csv(old)
    f = table["freq_hz"]
    k = int(np.argmax(np.abs(np.diff(table["closed_re"]) / np.diff(f))))
    df = 0.5 * DATA_FILES["fig6_frf.csv"].column_tolerance("freq_hz").bound(f[k])
    slope = (table["closed_re"][k + 1] - table["closed_re"][k]) / (f[k + 1] - f[k])
    moved = {c: v.copy() for c, v in table.items()}
    moved["freq_hz"][k] += df
    moved["closed_re"][k] += slope * df
    assert co.compare_file("data/fig6_frf.csv", old, _csv_bytes(moved)).ok
    moved["freq_hz"][k] += 4 * df          # now 2.5 bounds: the grid itself fails
    assert not co.compare_file("data/fig6_frf.csv", old, _csv_bytes(moved)).ok


@pytest.mark.parametrize(("factor", "ok"), [(0.5, True), (3.0, False)])
def test_a_json_number_is_held_to_its_bound(factor, ok) -> None:
    old = json.loads(_head("data/model.json"))
    gain = old["controller"]["gain"]
    new = json.loads(json.dumps(old))
    new["controller"]["gain"] = gain + factor * DATA_FILES["model.json"].key_tolerance(
        "controller.gain").bound(gain)
    result = co.compare_file("data/model.json", json.dumps(old).encode(), json.dumps(new).encode())
    assert result.ok is ok, result.failures
    if not ok:
        assert any(line.startswith("controller.gain") for line in result.failures)


@pytest.mark.parametrize(("new", "ok"), [("x = 1.234 m (< 1e-9: True)", True),
                                         ("x = 1.235 m (< 1e-9: True)", True),
                                         ("x = 1.236 m (< 1e-9: True)", False),
                                         ("x = 1.234 m (< 1e-9: False)", False),
                                         ("x = 1.234 m (< 1e-8: True)", False),
                                         ("x = 1.234 m, 13 roots", False)])
def test_printed_numbers_may_move_one_unit_of_their_last_digit(new, ok) -> None:
    result = co.Result("text")
    co.compare_text("x = 1.234 m (< 1e-9: True)" if "roots" not in new else
                    "x = 1.234 m, 12 roots", new, result, "text")
    assert result.ok is ok, result.failures


def test_the_command_runs_and_names_what_it_compared() -> None:
    run = subprocess.run([sys.executable, str(ROOT / "tools" / "check_outputs.py"), "--against",
                          "HEAD", "data/model.json"], capture_output=True, text=True, cwd=ROOT,
                         timeout=120)
    assert "check-outputs: 1 files compared" in run.stdout, run.stdout + run.stderr
