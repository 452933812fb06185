"""The command line ``python -m wavenb frf`` (issue 7) and its handling of bad input (issue 8)."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from wavenb import (
    BeamParameters,
    MultiSpanBeam,
    SupportParameters,
    cli,
    fe_receptance,
    fractional_compensator,
    paper,
)
from wavenb.io import read_csv, write_csv

HEADER = "freq_hz,receptance_re,receptance_im"


def _run(*args: str, module: bool = True) -> subprocess.CompletedProcess:
    if module:
        cmd = [sys.executable, "-m", "wavenb", *args]
    else:
        exe = shutil.which("wavenb", path=str(Path(sys.executable).parent))
        if exe is None:
            pytest.skip("console script wavenb not installed next to the interpreter")
        cmd = [exe, *args]
    env = {**os.environ, "PYTHONWARNINGS": "error::DeprecationWarning"}
    return subprocess.run(cmd, capture_output=True, text=True, timeout=120, env=env)


def _parse(text: str) -> tuple[np.ndarray, np.ndarray]:
    lines = text.splitlines()
    assert lines[0] == HEADER
    table = np.array([[float(v) for v in line.split(",")] for line in lines[1:]])
    return table[:, 0], table[:, 1] + 1j * table[:, 2]


def _library(freq: np.ndarray, spans: int = 10, gain: float | None = None,
             beam: BeamParameters | None = None, support: SupportParameters | None = None):
    structure = MultiSpanBeam(spans, beam or paper.BEAM, support or paper.SUPPORT)
    comp = None if gain is None else fractional_compensator(gain, 1.5)
    return structure.receptance(2 * np.pi * freq, comp)


# --------------------------------------------------------------------------------------
# Output equals the library call
# --------------------------------------------------------------------------------------


def test_subprocess_default_run_matches_library_and_conventions():
    proc = _run("frf")
    assert proc.returncode == 0, proc.stderr
    assert proc.stderr == ""
    freq, h = _parse(proc.stdout)
    # Conventions: 1 Hz … 10 kHz, both ends exactly, 2000 log-spaced rows, ascending.
    assert freq.size == 2000
    assert freq[0] == 1.0 and freq[-1] == 1.0e4
    assert np.all(np.diff(freq) > 0)
    np.testing.assert_allclose(np.diff(np.log(freq)), np.log(1e4) / 1999, rtol=1e-9)
    np.testing.assert_array_equal(h, _library(freq))


def test_in_process_equals_subprocess_and_library(capsys):
    args = ["frf", "--spans", "37", "--fmin", "2", "--fmax", "5000", "--points", "301",
            "--gain", "-2300"]
    assert cli.main(args) == 0
    out = capsys.readouterr()
    assert out.err == ""
    proc = _run(*args)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout == out.out
    freq, h = _parse(out.out)
    assert freq.size == 301 and freq[0] == 2.0 and freq[-1] == 5000.0
    np.testing.assert_array_equal(h, _library(freq, spans=37, gain=-2300.0))


def test_console_script():
    proc = _run("frf", "--points", "5", "--spans", "3", module=False)
    assert proc.returncode == 0, proc.stderr
    freq, h = _parse(proc.stdout)
    np.testing.assert_array_equal(h, _library(freq, spans=3))


def test_physical_parameters_are_passed_through(capsys):
    args = ["frf", "--spans", "4", "--points", "40", "--EI", "3.5e5", "--rhoA", "12.5",
            "--eps", "0.002", "--span-length", "0.3", "--k1", "7e4", "--k2", "0"]
    assert cli.main(args) == 0
    freq, h = _parse(capsys.readouterr().out)
    beam = BeamParameters(EI=3.5e5, rhoA=12.5, length=0.3, eps=0.002)
    support = SupportParameters(k1=7e4, k2=0.0)
    np.testing.assert_array_equal(h, _library(freq, 4, None, beam, support))
    # and, independently, the global FE model of the same structure
    ref = fe_receptance(MultiSpanBeam(4, beam, support), 2 * np.pi * freq)
    assert np.max(np.abs(h - ref) / np.abs(ref)) < 1e-9


def test_gain_is_the_closed_loop_of_the_open_loop(capsys):
    """``--gain g``: ``y_0/f = H / (1 − H g s^{3/2})`` with ``H`` the open-loop output."""
    base = ["frf", "--spans", "12", "--points", "200"]
    assert cli.main(base) == 0
    freq, h_open = _parse(capsys.readouterr().out)
    assert cli.main([*base, "--gain=-1.5e3"]) == 0
    _, h_closed = _parse(capsys.readouterr().out)
    s = 2j * np.pi * freq
    expected = h_open / (1 - h_open * (-1.5e3) * s**1.5)
    np.testing.assert_allclose(h_closed, expected, rtol=1e-12)
    assert not np.allclose(h_closed, h_open)


def test_out_file_format(tmp_path, capsys):
    out = tmp_path / "sub" / "frf.csv"
    args = ["frf", "--spans", "20", "--points", "123", "--fmin", "3.3", "--fmax", "9876.5"]
    assert cli.main([*args, "--out", str(out)]) == 0
    captured = capsys.readouterr()
    assert captured.out == "" and captured.err == ""
    text = out.read_text(encoding="ascii")
    # identical to stdout, and to wavenb.io.write_csv of the same columns
    assert cli.main(args) == 0
    assert capsys.readouterr().out == text
    freq, h = _parse(text)
    again = tmp_path / "again.csv"
    write_csv(again, {"freq_hz": freq, "receptance_re": h.real, "receptance_im": h.imag})
    assert again.read_bytes() == out.read_bytes()
    # one header, \n endings, ascending, both ends, %.17g round trip
    lines = text.split("\n")
    assert lines[0] == HEADER and lines[-1] == "" and "\r" not in text
    assert len(lines) == 1 + 123 + 1
    assert freq[0] == 3.3 and freq[-1] == 9876.5 and np.all(np.diff(freq) > 0)
    for line in lines[1:-1]:
        for field in line.split(","):
            assert field == f"{float(field):.17g}"  # %.17g, exact float64 round trip
    cols = read_csv(out)
    assert list(cols) == HEADER.split(",")
    np.testing.assert_array_equal(cols["freq_hz"], freq)


def test_help_documents_every_flag():
    proc = _run("frf", "--help")
    assert proc.returncode == 0
    text = " ".join(proc.stdout.split())
    for flag in ("--spans", "--fmin", "--fmax", "--points", "--gain", "--k1", "--k2", "--EI",
                 "--rhoA", "--eps", "--span-length", "--out"):
        assert flag in text
    for unit in ("Hz", "N/m", "N m/rad", "N m²", "kg/m", " m,", "default: 10", "default: 2000",
                 "open loop"):
        assert unit in text


def test_help_in_process(capsys):
    assert cli.main(["frf", "--help"]) == 0
    assert "--span-length" in capsys.readouterr().out


# --------------------------------------------------------------------------------------
# Bad input: one line on stderr, status 2, no traceback, no output file
# --------------------------------------------------------------------------------------

BAD = [
    ["--spans", "0"],
    ["--spans", "ten"],
    ["--spans", "-3"],
    ["--spans", "2.5"],
    ["--fmin", "100", "--fmax", "10"],
    ["--fmin", "10", "--fmax", "10"],
    ["--points", "0"],
    ["--points", "1"],
    ["--points", "many"],
    ["--fmin", "0"],
    ["--fmin", "-1"],
    ["--k1", "-1"],
    ["--k2", "-1e5"],
    ["--eps", "-1e-7"],
    ["--EI", "0"],
    ["--EI", "-2e6"],
    ["--rhoA", "0"],
    ["--span-length", "0"],
    ["--span-length", "-0.4"],
    ["--gain"],
    ["--bogus", "1"],
    ["--spans"],
] + [[flag, value] for flag in ("--fmin", "--fmax", "--gain", "--k1", "--k2", "--EI", "--rhoA",
                                "--eps", "--span-length")
     for value in ("nan", "inf", "-inf", "NaN", "abc")]


def _bad_id(case: list[str]) -> str:
    return " ".join(case)


@pytest.mark.parametrize("existing", [False, True], ids=["new", "existing"])
@pytest.mark.parametrize("case", BAD, ids=_bad_id)
def test_bad_input_in_process(case, existing, tmp_path, capsys):
    out = tmp_path / "frf.csv"
    if existing:
        out.write_bytes(b"old content\n")
        os.utime(out, (1_000_000, 1_000_000))
    assert cli.main(["frf", *case, "--out", str(out)]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    assert captured.err.endswith("\n") and captured.err.count("\n") == 1
    assert "Traceback" not in captured.err and "error" in captured.err
    if existing:
        assert out.read_bytes() == b"old content\n" and out.stat().st_mtime == 1_000_000
        assert [p.name for p in tmp_path.iterdir()] == ["frf.csv"]
    else:
        assert list(tmp_path.iterdir()) == []  # no output, no temporary file either


@pytest.mark.parametrize("case", [["--spans", "ten"], ["--fmin", "100", "--fmax", "10"],
                                  ["--k1", "nan"]], ids=_bad_id)
def test_bad_input_subprocess_leaves_existing_file_untouched(case, tmp_path):
    out = tmp_path / "frf.csv"
    out.write_bytes(b"old content\n")
    os.utime(out, (1_000_000, 1_000_000))
    proc = _run("frf", *case, "--out", str(out))
    assert proc.returncode == 2
    assert proc.stdout == ""
    assert proc.stderr.count("\n") == 1 and "Traceback" not in proc.stderr
    assert proc.stderr.startswith("wavenb")
    assert out.read_bytes() == b"old content\n"
    assert out.stat().st_mtime == 1_000_000
    assert sorted(p.name for p in tmp_path.iterdir()) == ["frf.csv"]


def test_messages_name_the_parameter(capsys):
    for case, word in ((["--spans", "0"], "--spans"), (["--k2", "-1"], "--k2"),
                       (["--rhoA", "nan"], "--rhoA"), (["--fmin", "9", "--fmax", "3"], "fmax")):
        assert cli.main(["frf", *case]) == 2
        assert word in capsys.readouterr().err


def test_unwritable_output_is_reported(tmp_path, capsys):
    target = tmp_path / "a_directory"
    target.mkdir()
    assert cli.main(["frf", "--points", "3", "--out", str(target)]) == 1  # the environment
    err = capsys.readouterr().err
    assert "--out" in err and "is a directory" in err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert target.is_dir() and list(target.iterdir()) == []


def test_no_command_is_an_error(capsys):
    assert cli.main([]) == 2
    assert capsys.readouterr().err.count("\n") == 1


def test_frequency_grid_rules():
    f = cli.frequency_grid(1.0, 1e4, 5)
    np.testing.assert_allclose(f, [1, 10, 100, 1000, 1e4], rtol=1e-15)
    assert f[0] == 1.0 and f[-1] == 1e4
    for bad, message in (((0.0, 10.0, 5), "fmin must be positive"),
                         ((10.0, 1.0, 5), "fmax must be greater than fmin"),
                         ((1.0, 10.0, 1), "points must be an integer"),
                         ((1.0, np.inf, 5), "fmin and fmax must be finite"),
                         ((np.nan, 10.0, 5), "fmin and fmax must be finite"),
                         ((1.0, 10.0, 2.5), "points must be an integer")):
        with pytest.raises(ValueError, match=message):
            cli.frequency_grid(*bad)
