"""The command line ``python -m wavenb frf`` (issue 7) and its handling of bad input (issue 8)."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import wavenb as wn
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
from wavenb.structures.refine import refined_receptance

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
    # the wave model, refined where its condition asks for it (issue 28 items 3-4)
    return refined_receptance(structure, 2 * np.pi * freq, compensator=comp).receptance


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


def test_in_process_equals_library(capsys):
    # (the command in a process of its own is test_subprocess_default_run_matches_library_...:
    # the same main, whose output is the library's there too)
    args = ["frf", "--spans", "37", "--fmin", "2", "--fmax", "5000", "--points", "301",
            "--gain", "-2300"]
    assert cli.main(args) == 0
    out = capsys.readouterr()
    assert out.err == ""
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
    np.testing.assert_allclose(h_closed, expected, rtol=1e-12, atol=0)  # m/N: no atol
    assert np.max(np.abs(h_closed / h_open - 1)) > 1e-3  # the loop really changes it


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


def test_help_documents_every_flag(capsys):
    assert cli.main(["frf", "--help"]) == 0
    text = " ".join(capsys.readouterr().out.split())
    for flag in ("--spans", "--fmin", "--fmax", "--points", "--gain", "--k1", "--k2", "--EI",
                 "--rhoA", "--eps", "--span-length", "--out"):
        assert flag in text
    for unit in ("Hz", "N/m", "N m/rad", "N m²", "kg/m", " m,", "default: 10", "default: 2000",
                 "open loop"):
        assert unit in text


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
    _one_line_error(captured.err)
    assert "error" in captured.err
    if existing:
        assert out.read_bytes() == b"old content\n" and out.stat().st_mtime == 1_000_000
        assert [p.name for p in tmp_path.iterdir()] == ["frf.csv"]
    else:
        assert list(tmp_path.iterdir()) == []  # no output, no temporary file either


# Every case of BAD runs in-process above, both ways out of main with status 2 (refused by the
# argument parser, refused by the checks after it); as a command, one of them: main's status
# is the process's.
@pytest.mark.parametrize("case", [["--spans", "ten"]], ids=_bad_id)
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


# --------------------------------------------------------------------------------------
# Issue 13: edges of the command line
# --------------------------------------------------------------------------------------


def _one_line_error(err: str) -> None:
    assert err.endswith("\n") and err.count("\n") == 1, err
    assert "Traceback" not in err and err.startswith("wavenb")


@pytest.mark.parametrize("length", ["1e-160", "1e80", "1e-76", "1e77"])
def test_extreme_span_length_is_bad_input_naming_the_flag(length, tmp_path, capsys):
    out = tmp_path / "frf.csv"
    assert cli.main(["frf", "--span-length", length, "--out", str(out)]) == 2
    # (1e-160 and 1e80 raised ZeroDivisionError and OverflowError before issue 13)
    captured = capsys.readouterr()
    assert captured.out == ""
    _one_line_error(captured.err)
    assert "--span-length" in captured.err and "outside" in captured.err
    assert list(tmp_path.iterdir()) == []


MODEL_FAILURES = [
    (["--EI", "1e300"], "--EI"),             # the certification's double-double overflows
    (["--EI", "1e308"], "--EI"),              # no length is representable
    (["--rhoA", "1e300"], "--rhoA"),          # was "T must be finite"
    (["--eps", "1e300"], "--eps"),            # was "could not split the waves … (first index)"
    (["--fmax", "1e300"], "--fmax"),
    (["--k1", "1e308"], "--k1"),
]


@pytest.mark.parametrize("case, flag", MODEL_FAILURES,
                         ids=[_bad_id(case) for case, _ in MODEL_FAILURES])
def test_every_model_failure_names_a_flag(case, flag, tmp_path, capsys):
    out = tmp_path / "frf.csv"
    assert cli.main(["frf", "--points", "50", *case, "--out", str(out)]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    err = captured.err
    _one_line_error(err)
    assert flag in err
    assert "first index" not in err
    assert list(tmp_path.iterdir()) == []


def test_a_very_stiff_span_is_computed_by_the_library():
    """EI = 1e300 once failed in the library ("Singular matrix"); the chain's condensation by
    faces inverts the end stiffness without forming its determinant, so the static compliance
    ``L³/(3 EI)`` of the cantilever comes out right.  The command line still refuses the
    span (MODEL_FAILURES): its certified rows need the global FE in double-double, whose
    products of such entries overflow."""
    beam = wn.BeamParameters(EI=1e300, rhoA=89.0, length=0.4, eps=0.0)
    structure = wn.MultiSpanBeam(10, beam, wn.SupportParameters(1e5, 1e5))
    h = structure.receptance(2 * np.pi * np.array([1.0, 100.0, 1e4]))
    np.testing.assert_allclose(h, 4.0**3 / (3 * 1e300), rtol=1e-9, atol=0)


def test_non_finite_guard(monkeypatch, tmp_path, capsys):
    """A receptance with a NaN or an inf is refused, whatever the library lets through."""
    original = cli._refined   # the printed receptance (the wave model, refined)

    def poisoned(structure, omega, *rest):
        h = original(structure, omega, *rest)
        h[omega.size // 2] = np.nan if omega.size % 2 else np.inf
        return h

    monkeypatch.setattr(cli, "_refined", poisoned)
    for points in ("31", "40"):
        out = tmp_path / "frf.csv"
        assert cli.main(["frf", "--points", points, "--out", str(out)]) == 2
        err = capsys.readouterr().err
        _one_line_error(err)
        assert "not finite" in err and "--fmin/--fmax" in err
        assert list(tmp_path.iterdir()) == []
        assert cli.main(["frf", "--points", points]) == 2
        captured = capsys.readouterr()
        assert captured.out == ""  # nothing reaches standard output either
        _one_line_error(captured.err)


def test_out_dash_is_standard_output(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert cli.main(["frf", "--points", "7", "--out", "-"]) == 0
    text = capsys.readouterr().out
    assert list(tmp_path.iterdir()) == []  # no file named "-"
    assert cli.main(["frf", "--points", "7"]) == 0
    assert capsys.readouterr().out == text
    assert text.startswith(HEADER + "\n") and text.count("\n") == 8


def test_out_symlink_is_written_through(tmp_path, capsys):
    real = tmp_path / "data" / "real.csv"
    real.parent.mkdir()
    real.write_text("old\n")
    link = tmp_path / "link.csv"
    link.symlink_to(real)
    dangling = tmp_path / "dangling.csv"
    dangling.symlink_to(tmp_path / "data" / "new.csv")
    assert cli.main(["frf", "--points", "4", "--out", str(link)]) == 0
    assert cli.main(["frf", "--points", "4", "--out", str(dangling)]) == 0
    assert cli.main(["frf", "--points", "4"]) == 0
    expected = capsys.readouterr().out
    assert link.is_symlink() and dangling.is_symlink()
    assert real.read_text() == expected == (tmp_path / "data" / "new.csv").read_text()
    assert sorted(p.name for p in real.parent.iterdir()) == ["new.csv", "real.csv"]


@pytest.mark.skipif(not os.path.exists("/dev/full"), reason="needs Linux /dev/full")
def test_disk_full_is_an_environment_failure(capsys):
    assert cli.main(["frf", "--points", "3", "--out", "/dev/full"]) == 1
    err = capsys.readouterr().err
    _one_line_error(err)
    assert "--out '/dev/full'" in err and "No space left on device" in err


def test_file_size_limit_leaves_nothing(tmp_path):
    """A write that the system refuses half way (RLIMIT_FSIZE, like a full disk): status 1."""
    import resource
    import signal

    def limit() -> None:
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (4096, 4096))

    out = tmp_path / "frf.csv"
    # 200 rows are about 12 kB, three times the limit
    proc = subprocess.run([sys.executable, "-m", "wavenb", "frf", "--points", "200",
                           "--out", str(out)], capture_output=True, text=True, timeout=120,
                          preexec_fn=limit)
    assert proc.returncode == 1, proc.stderr
    _one_line_error(proc.stderr)
    assert "--out" in proc.stderr and "too large" in proc.stderr
    assert list(tmp_path.iterdir()) == []  # neither the file nor its temporary


def test_closed_stdout_is_an_environment_failure():
    proc = subprocess.run([sys.executable, "-m", "wavenb", "frf", "--points", "3"],
                          stdout=None, stderr=subprocess.PIPE, text=True, timeout=120,
                          preexec_fn=lambda: os.close(1))
    assert proc.returncode == 1
    _one_line_error(proc.stderr)
    assert "standard output" in proc.stderr and "closed" in proc.stderr


def test_memory_error_is_one_line():
    """Out of memory (an address-space limit below one oversized chunk): status 1, one line.

    The limit leaves 16 MiB above what the process holds once its modules are imported and
    BLAS has made its buffers, so the first array of the single 10**6-point chunk (8 MB of
    frequencies) cannot be had.  A looser limit lets the engine, which bounds its own working
    memory, compute most of the grid before something fails (a minute, not a second).
    """
    code = (
        "import resource, sys\n"
        "import numpy as np\n"
        "from wavenb import cli\n"
        "import wavenb.structures.chain, wavenb.control.compensators, wavenb.io\n"
        "import wavenb.structures.cell_chain, wavenb.structures.refine\n"
        "np.linalg.solve(np.eye(8) + 0j, np.ones((3, 8, 8)))\n"
        "cli.CHUNK = 10**9\n"
        "with open('/proc/self/status') as f:\n"
        "    vm = [int(l.split()[1]) for l in f if l.startswith('VmSize')][0] * 1024\n"
        "resource.setrlimit(resource.RLIMIT_AS, (vm + 2**24, vm + 2**24))\n"
        f"sys.exit(cli.main(['frf', '--points', '{cli.MAX_POINTS}']))\n")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=30)
    assert proc.returncode == 1, proc.stderr
    _one_line_error(proc.stderr)
    assert "out of memory" in proc.stderr and proc.stdout == ""


def test_points_in_exponent_notation(capsys):
    assert cli.main(["frf", "--points", "1e1"]) == 0
    assert capsys.readouterr().out.count("\n") == 11
    assert cli.main(["frf", "--points", "1.55e1"]) == 2
    assert "--points" in capsys.readouterr().err


# --------------------------------------------------------------------------------------
# Streaming: memory bounded by the chunk
# --------------------------------------------------------------------------------------


def test_frequency_chunks_are_geomspace_bit_for_bit():
    for fmin, fmax, points in ((1.0, 1e4, 2000), (3.3, 9876.5, 123), (1e-8, 1e5, 10_001)):
        whole = np.geomspace(fmin, fmax, points)
        whole[0], whole[-1] = fmin, fmax
        np.testing.assert_array_equal(cli.frequency_grid(fmin, fmax, points), whole)
        edges = list(range(0, points, 97)) + [points]
        parts = [cli.frequency_chunk(fmin, fmax, points, a, b)
                 for a, b in zip(edges, edges[1:], strict=False)]
        np.testing.assert_array_equal(np.concatenate(parts), whole)


def test_rows_are_computed_and_written_chunk_by_chunk(monkeypatch, tmp_path, capsys):
    sizes: list[int] = []
    original = MultiSpanBeam.receptance

    def recording(self, omega, compensator=None):
        sizes.append(omega.size)
        return original(self, omega, compensator)

    assert cli.main(["frf", "--points", "30", "--spans", "3"]) == 0
    whole = capsys.readouterr().out
    monkeypatch.setattr(MultiSpanBeam, "receptance", recording)
    monkeypatch.setattr(cli, "CHUNK", 7)
    out = tmp_path / "frf.csv"
    assert cli.main(["frf", "--points", "30", "--spans", "3", "--out", str(out)]) == 0
    assert sizes == [7, 7, 7, 7, 2]
    assert out.read_text() == whole  # the same bytes as one batch


def test_memory_does_not_grow_with_points(tmp_path, monkeypatch):
    """Peak Python allocation of a 50-chunk run is that of a 4-chunk run: it grows by less
    than a quarter of the 50-chunk output (210 kB), which would sit in memory whole if the
    rows were not written chunk by chunk (measured: the two peaks within 64 kB of 1.06 MB).

    The chunk is made smaller than the default for the test (the claim is about chunks, and
    100 default chunks of 1024 rows took a quarter of a minute under tracemalloc).
    """
    import tracemalloc

    monkeypatch.setattr(cli, "CHUNK", 256)

    def peak(points: int) -> tuple[int, int]:
        out = tmp_path / f"frf{points}.csv"
        tracemalloc.start()
        try:
            assert cli.main(["frf", "--points", str(points), "--spans", "2",
                             "--out", str(out)]) == 0
            return tracemalloc.get_traced_memory()[1], out.stat().st_size
        finally:
            tracemalloc.stop()

    peak(100)  # imports and caches outside the measurement
    small, small_size = peak(4 * cli.CHUNK)
    large, large_size = peak(50 * cli.CHUNK)
    assert large_size > 10 * small_size
    assert large < small + large_size / 4, (small, large)  # the output never sits in memory


# --------------------------------------------------------------------------------------
# Stability of the closed loop
# --------------------------------------------------------------------------------------


def test_unstable_gain_is_reported(tmp_path, capsys):
    out = tmp_path / "frf.csv"
    assert cli.main(["frf", "--points", "20", "--gain", "2300", "--out", str(out)]) == 0
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "unstable" in err and "--gain 2300" in err
    assert out.read_text().startswith(HEADER)


def test_require_stable_makes_it_an_error(tmp_path, capsys):
    out = tmp_path / "frf.csv"
    out.write_bytes(b"old content\n")
    assert cli.main(["frf", "--gain", "2300", "--require-stable", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    _one_line_error(err)
    assert "unstable" in err and "--require-stable" in err
    assert out.read_bytes() == b"old content\n"
    assert cli.main(["frf", "--gain", "2300", "--require-stable"]) == 2
    assert capsys.readouterr().out == ""


def test_stable_gains_are_silent(capsys):
    for gain in ("-2300", "-23", "0"):
        assert cli.main(["frf", "--points", "5", "--gain", gain, "--require-stable"]) == 0
        assert capsys.readouterr().err == ""


def test_undecided_stability_is_reported(capsys):
    spans = str(cli.STABILITY_MAX_SPANS + 1)
    assert cli.main(["frf", "--points", "5", "--spans", spans, "--gain", "2300"]) == 0
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "not decided" in err
    assert cli.main(["frf", "--points", "5", "--spans", spans, "--gain", "2300",
                     "--require-stable"]) == 2
    assert "not decided" in capsys.readouterr().err


def test_unstable_subprocess():
    # (the warning alone, status 0: test_unstable_gain_is_reported)
    proc = _run("frf", "--points", "5", "--gain", "2300", "--require-stable")
    assert proc.returncode == 2 and proc.stdout == ""
    _one_line_error(proc.stderr)


@pytest.mark.parametrize("spans, gain", [(3, 23.0), (3, 1e-3), (2, -2300.0), (4, 2300.0)])
def test_stability_verdict_agrees_with_nyquist(spans, gain):
    """The CLI's verdict (exact roots) against an independent Nyquist count of the same model:
    the hysteretic loss as the viscous damping equal to it at every mode (issue 28)."""
    import wavenb as wn
    from wavenb.analysis import modal_loss_damping

    args = cli.build_parser().parse_args(["frf", "--spans", str(spans), "--gain", str(gain)])
    verdict = cli.closed_loop_stability(args)
    fe = wn.fe_matrices(MultiSpanBeam(spans, paper.BEAM, paper.SUPPORT))
    damping = modal_loss_damping(fe.mass, fe.stiffness, fe.eps * fe.element_stiffness)
    lam = np.linalg.eigvals(np.block([[np.zeros_like(fe.mass), np.eye(fe.n_dofs)],
                                      [-np.linalg.solve(fe.mass, fe.stiffness),
                                       -np.linalg.solve(fe.mass, damping)]]))
    nyq = wn.nyquist_count(wn.return_difference(fe, damping, fractional_compensator(gain, 1.5)),
                           1e-4, 1e14, poles=lam)
    assert nyq.valid
    assert verdict.stable is not None
    assert verdict.stable == (nyq.count == 0)
    if verdict.unstable_roots is not None:
        assert verdict.unstable_roots == nyq.count
