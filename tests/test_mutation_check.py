"""``tools/mutation_check.py`` can fail (issue 28, item 11): the baseline runs first and stops
the report when it fails, a change that is none survives, and a kill lists what broke."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import pytest

TOOL = Path(__file__).resolve().parents[1] / "tools" / "mutation_check.py"


@pytest.fixture()
def tool(monkeypatch):
    spec = importlib.util.spec_from_file_location("mutation_check_under_test", TOOL)
    module = importlib.util.module_from_spec(spec)
    monkeypatch.setitem(sys.modules, spec.name, module)
    spec.loader.exec_module(module)
    return module


def test_a_failing_baseline_reports_no_mutation(tool, monkeypatch, tmp_path, capsys):
    checked = []
    monkeypatch.setattr(tool, "_copy_tree", lambda dest: None)
    monkeypatch.setattr(tool, "_run", lambda *a, **k: (
        1, "FAILED tests/test_workbook_runner.py::test_order - make -n exited 2\n1 failed"))
    monkeypatch.setattr(tool, "check", lambda *a, **k: checked.append(a))
    record = tmp_path / "results.md"
    assert tool.main(["--only", "z,g", "--record", str(record)]) == 2
    captured = capsys.readouterr()
    assert "baseline fails" in captured.err and "no mutation is reported" in captured.err
    assert "tests/test_workbook_runner.py::test_order" in captured.out
    assert checked == [] and not record.exists()


def test_every_mutation_states_its_expected_outcome(tool):
    keys = [m.key for m in tool.MUTATIONS]
    assert len(keys) == len(set(keys))
    assert {m.key for m in tool.MUTATIONS if m.expect == "survived"} == {"z"}
    assert {"l", "m", "n", "o", "z"} <= set(keys)  # the five of issue 28
    assert all(m.expect in ("killed", "survived") for m in tool.MUTATIONS)


def test_no_op_survives_in_a_real_copy(tool, monkeypatch, tmp_path, capsys):
    """End to end in real copies, on a small selection: the copy's baseline passes (it did
    not before the copy had .venv) and the comment edit survives, as expected."""
    selection = ("tests/test_cli.py", "-k", "out_dash", "-p", "no:nbval")
    noop = next(m for m in tool.MUTATIONS if m.key == "z")
    monkeypatch.setattr(tool, "MUTATIONS", [tool.Mutation(**{**noop.__dict__,
                                                             "selection": selection})])
    record = tmp_path / "results.md"
    assert tool.main(["--record", str(record), "--timeout", "300"]) == 0
    out = capsys.readouterr().out
    assert "1 passed; passes" in out
    row = next(line for line in record.read_text().splitlines() if line.startswith("| z |"))
    assert "| survived | survived | as expected |" in row


def test_a_kill_lists_every_test_it_broke_and_an_error_is_no_kill(tool, monkeypatch):
    fault = next(m for m in tool.MUTATIONS if m.key == "g")
    monkeypatch.setattr(tool, "_copy_tree", lambda dest: None)
    monkeypatch.setattr(tool, "_apply", lambda tree, m: True)
    output = ("FAILED tests/test_cli.py::test_a - AssertionError\n"
              "FAILED tests/test_cli.py::test_b[x y] - assert 0\n2 failed, 5 passed")
    monkeypatch.setattr(tool, "_run", lambda *a, **k: (1, output))
    result = tool.check(fault, 60.0, keep=False)
    assert result["result"] == "killed"
    assert result["test"] == "2 failed: tests/test_cli.py::test_a; tests/test_cli.py::test_b[x y]"
    monkeypatch.setattr(tool, "_run", lambda *a, **k: (4, "ERROR: usage"))
    assert tool.check(fault, 60.0, keep=False)["result"] == "error (pytest exit 4)"
    monkeypatch.setattr(tool, "_run", lambda *a, **k: (1, "no summary"))
    assert tool.check(fault, 60.0, keep=False)["result"] == "error (pytest exit 1)"
    monkeypatch.setattr(tool, "_apply", lambda tree, m: False)
    assert tool.check(fault, 60.0, keep=False)["result"] == "stale"
