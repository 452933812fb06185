"""The command line at its edges, second round (issue 28): stability verdicts that depend on
the structure only, supports near the float64 range, bounded ``--points``, non-regular
outputs and inputs, SIGTERM, and the beam flags with ``--cell``."""

from __future__ import annotations

import os
import signal
import stat
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

import wavenb as wn
from wavenb import MultiSpanBeam, cli, cli_cell, paper
from wavenb.analysis import (
    loss_bracketed_roots,
    modal_loss_damping,
    structure_passivity,
)
from wavenb.structures.fe import fe_receptance
from wavenb.structures.refine import refined_receptance

SRC = Path(__file__).resolve().parents[1] / "src"
HEADER = "freq_hz,receptance_re,receptance_im"
ROD = 1e6 * np.array([[1.0, -1.0], [-1.0, 1.0]])


def run(*args, timeout: float = 120, **kwargs) -> subprocess.CompletedProcess:
    env = dict(os.environ, PYTHONPATH=str(SRC))
    return subprocess.run([sys.executable, "-m", "wavenb", *map(str, args)], env=env,
                          capture_output=True, text=True, timeout=timeout, **kwargs)


def main(capsys, *args) -> tuple[int, str, str]:
    capsys.readouterr()
    code = cli.main([str(a) for a in args])
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def one_line(err: str) -> str:
    assert err.count("\n") == 1 and "Traceback" not in err, err
    return err


def rod_cell(tmp_path: Path, name: str, **entries) -> Path:
    path = tmp_path / f"{name}.npz"
    np.savez(path, left=[0], right=[1], **{"K": ROD * (1 + 1e-3j), "M": np.eye(2), **entries})
    return path


# --------------------------------------------------------------------------------------
# Item 1: passivity is checked, not assumed
# --------------------------------------------------------------------------------------


def test_structure_passivity_checks_each_premise():
    K, M = ROD + np.diag([1e6, 0.0]), np.eye(2)  # restrained: positive definite
    assert structure_passivity(M, K, 10 * np.eye(2), 1e-3 * K).passive is True
    cases = {
        "the loss": (M, K, None, -1e-3 * K),
        "C is not positive semi-definite": (M, K, -10 * np.eye(2), None),
        "M is not positive definite": (-M, K, None, None),
        "K is not positive definite": (M, -K, None, None),
    }
    for what, (m, k, c, loss) in cases.items():
        result = structure_passivity(m, k, c, loss)
        assert result.passive is False and what in result.reason, (what, result)
    free = structure_passivity(M, ROD, loss=1e-3 * ROD, definite_stiffness=False)
    assert free.passive is True  # a free cell: K only semi-definite
    assert structure_passivity(M, ROD).passive is False  # ... which a whole structure is not
    lopsided = K + np.array([[0.0, 1e5], [0.0, 0.0]])  # a u–p cell is not symmetric
    for m, k in ((M, lopsided), (M + np.array([[0.0, 0.1], [0.0, 0.0]]), K)):
        result = structure_passivity(m, k)
        assert result.passive is None and "not symmetric" in result.reason


@pytest.mark.parametrize("name, entries", [
    ("negative-loss", dict(K=ROD * (1 - 0.1j))),
    ("negative-C", dict(K=ROD, C=-10 * np.eye(2))),
    ("negative-M", dict(K=ROD, M=-np.eye(2))),
    ("negative-K", dict(K=-ROD)),
    ("negative-support", dict(support=[[-3e6]])),
])
def test_cell_gain_below_zero_is_not_stable_by_passivity_when_not_passive(
        tmp_path, capsys, name, entries):
    cell = rod_cell(tmp_path, name, **entries)
    for gain in ("-0.01", "0"):
        code, out, err = main(capsys, "frf", "--cell", cell, "--spans", 3, "--gain", gain,
                              "--points", 3, "--require-stable")
        assert code == 2 and out == "", (name, gain, err)
        assert "not passive" in one_line(err)
        assert "unstable" in err or "not decided" in err


def test_passive_cell_with_gain_below_zero_is_stable(tmp_path, capsys):
    cell = rod_cell(tmp_path, "passive", C=10 * np.eye(2), support=[[3e6]])
    code, out, err = main(capsys, "frf", "--cell", cell, "--spans", 3, "--gain", -10,
                          "--points", 3, "--require-stable")
    assert code == 0 and err == "" and out.startswith(HEADER)


@pytest.mark.parametrize("matrix", ["K", "M"])
def test_non_symmetric_cell_is_not_decided(tmp_path, capsys, monkeypatch, matrix):
    """A cell with a non-symmetric K or M (a fluid–structure u–p cell): not decided, never
    "stable by passivity".

    ``FECell`` refuses such a cell today, so a valid cell has one matrix made non-symmetric
    after its validation, where the stability test reads it."""
    cell = wn.FECell(ROD * (1 + 1e-3j), np.eye(2), [0], [1])
    lopsided = getattr(cell, matrix).copy()
    lopsided[0, 1] += 0.1 * abs(lopsided[0, 0])
    object.__setattr__(cell, matrix, lopsided)
    monkeypatch.setattr(cli_cell, "_cell", lambda path: cell)
    for gain in ("-10", "10"):
        args = cli.build_parser().parse_args(["frf", "--cell", "any.npz", "--spans", "3",
                                              "--gain", gain])
        verdict = cli.closed_loop_stability(args)
        assert verdict.stable is None and f"{matrix} is not symmetric" in verdict.method
    path = rod_cell(tmp_path, "up")
    code, _, err = main(capsys, "frf", "--cell", path, "--spans", 3, "--gain", -10,
                        "--points", 3, "--require-stable")
    assert code == 2 and "not decided" in one_line(err) and "not symmetric" in err


def test_large_passive_chain_is_decided_from_the_cell_alone(tmp_path, capsys, monkeypatch):
    """g ≤ 0 on a chain far beyond the exact test's size: passivity is checked on the cell,
    and the chain's dense global FE is never built."""
    from wavenb.structures import fe as fe_cells

    def refuse(chain):
        raise AssertionError("the global FE was built")

    monkeypatch.setattr(fe_cells, "fe_chain_matrices", refuse)
    cell = rod_cell(tmp_path, "rod", support=[[3e6]])
    args = cli.build_parser().parse_args(["frf", "--cell", str(cell), "--spans", "5000",
                                          "--gain", "-10"])
    verdict = cli.closed_loop_stability(args)
    assert verdict.stable is True and "the cell checked" in verdict.method
    args.gain = 10.0
    verdict = cli.closed_loop_stability(args)
    assert verdict.stable is None and "limited to 120 DOFs, this chain has 5000" in verdict.method


# --------------------------------------------------------------------------------------
# Item 2: the beam's verdict does not depend on the plotted band
# --------------------------------------------------------------------------------------


@pytest.mark.parametrize("gain, stable", [(1.0, False), (1e-6, True)])
def test_beam_verdict_does_not_depend_on_fmin_fmax(gain, stable):
    verdicts = set()
    for band in ((1.0, 1e4), (1e-6, 1e-5), (1e-3, 1e6)):
        args = cli.build_parser().parse_args(["frf", "--gain", str(gain), "--fmin",
                                              str(band[0]), "--fmax", str(band[1])])
        verdict = cli.closed_loop_stability(args)
        assert "every undamped mode" in verdict.method  # the damping model is stated
        verdicts.add((verdict.stable, verdict.unstable_roots))
    assert len(verdicts) == 1 and verdicts.pop()[0] is stable


def test_issue_cases_give_the_band_free_verdict(capsys):
    # the issue's two cases: g = 1 on a band far below the modes exited 0, g = 1e-6 on a
    # wide band reported 16 roots (main's status is the command's: test_cli's subprocesses)
    code, out, err = main(capsys, "frf", "--gain", 1, "--fmin", 1e-6, "--fmax", 1e-5,
                          "--points", 3, "--require-stable")
    assert code == 2 and out == "" and "unstable" in one_line(err)
    code, _, err = main(capsys, "frf", "--gain", 1e-6, "--fmin", 1e-3, "--fmax", 1e6,
                        "--points", 3, "--require-stable")
    assert code == 0 and err == ""


def test_damping_is_what_makes_a_small_positive_gain_stable(capsys):
    """The loss matters: g = 1e-6 is stable with it, and every mode is unstable without it."""
    code, _, err = main(capsys, "frf", "--gain", 1e-6, "--points", 3, "--require-stable")
    assert code == 0 and err == ""
    code, _, err = main(capsys, "frf", "--gain", 1e-6, "--eps", 0, "--points", 3,
                        "--require-stable")
    assert code == 2 and "40 closed-loop roots" in one_line(err)


def test_a_verdict_that_depends_on_the_damping_model_is_not_decided(capsys):
    fe = wn.fe_matrices(MultiSpanBeam(10, paper.BEAM, paper.SUPPORT))
    roots = loss_bracketed_roots(fe, np.zeros_like(fe.mass), fe.eps * fe.element_stiffness,
                                 2e-5, 1.5)
    assert roots.stable is None and dict(roots.counts) == {0.5: 2, 1.0: 0, 2.0: 0}
    code, _, err = main(capsys, "frf", "--gain", 2e-5, "--points", 3, "--require-stable")
    assert code == 2 and "not decided" in one_line(err)
    assert "depends on the damping model" in err and "×0.5: 2" in err


def test_modal_loss_damping_matches_the_hysteretic_loss_at_every_mode():
    from scipy.linalg import eigh

    fe = wn.fe_matrices(MultiSpanBeam(4, paper.BEAM, paper.SUPPORT))
    loss = fe.eps * fe.element_stiffness
    C = modal_loss_damping(fe.mass, fe.stiffness, loss)
    w2, phi = eigh(fe.stiffness, fe.mass)
    viscous = np.sqrt(w2) * np.einsum("ir,ij,jr->r", phi, C, phi)
    hysteretic = np.einsum("ir,ij,jr->r", phi, loss, phi)
    assert np.allclose(viscous, hysteretic, rtol=1e-9, atol=1e-12 * hysteretic.max())
    with pytest.raises(ValueError, match="stiffness must be positive definite"):
        modal_loss_damping(fe.mass, -fe.stiffness, loss)


# --------------------------------------------------------------------------------------
# Item 5: supports near the float64 range
# --------------------------------------------------------------------------------------


@pytest.mark.parametrize("flag", ["--k1", "--k2"])
def test_supports_that_overflow_are_refused_by_name(tmp_path, capsys, flag):
    out = tmp_path / "frf.csv"
    code, _, err = main(capsys, "frf", flag, "1e300", "--points", 3, "--out", out)
    assert code == 2 and f"argument {flag}" in one_line(err) and "too stiff" in err
    assert not out.exists()


def test_a_support_just_below_the_upfront_bound_is_computed_right(tmp_path, capsys):
    """k2 = 9.5e295 passes the up-front bound; near the spans' resonances the junction's
    wave scattering once overflowed there (about 922 Hz) and the run was refused.  Such a
    support sends the chain to the condensation by faces (the stiff-support switch), which
    inverts no determinant and so stays finite: the rows agree with the global FE."""
    out = tmp_path / "frf.csv"
    code, _, err = main(capsys, "frf", "--k2", "9.5e295", "--fmin", "1e-3", "--points", 400,
                        "--out", out)
    assert code == 0, err
    data = np.loadtxt(out, delimiter=",", skiprows=1)[::40]
    structure = wn.MultiSpanBeam(10, paper.BEAM, wn.SupportParameters(paper.SUPPORT.k1, 9.5e295))
    h_fe = fe_receptance(structure.chain, 2 * np.pi * data[:, 0])
    np.testing.assert_allclose(data[:, 1] + 1j * data[:, 2], h_fe, rtol=1e-10, atol=0)


def test_stiff_supports_in_range_are_computed_without_warning(capsys):
    for flags in (["--k2", "1e295"], ["--k1", "1e295"]):
        code, out, err = main(capsys, "frf", *flags, "--points", 5)
        assert code == 0 and err == "", (flags, err)
        rows = np.array([[float(v) for v in line.split(",")]
                         for line in out.splitlines()[1:]])
        support = wn.SupportParameters(k1=float(flags[1]) if flags[0] == "--k1" else 1e5,
                                       k2=float(flags[1]) if flags[0] == "--k2" else 1e5)
        with np.errstate(over="raise", invalid="raise"):
            structure = MultiSpanBeam(10, paper.BEAM, support)
            h = structure.receptance(2 * np.pi * rows[:, 0])
            refined = refined_receptance(structure, 2 * np.pi * rows[:, 0]).receptance
        # the printed rows are the refined ones (issue 28 items 3-4), near the wave model's
        np.testing.assert_array_equal(rows[:, 1] + 1j * rows[:, 2], refined)
        np.testing.assert_allclose(refined, h, rtol=1e-13, atol=0)


# --------------------------------------------------------------------------------------
# Item 7: --points is bounded
# --------------------------------------------------------------------------------------


@pytest.mark.parametrize("command", ["frf", "waves"])
@pytest.mark.parametrize("points", ["1e22", str(10**6 + 1)])
def test_points_has_an_upper_bound(tmp_path, capsys, command, points):
    extra = ["--cell", rod_cell(tmp_path, "rod")] if command == "waves" else []
    code, out, err = main(capsys, command, *extra, "--points", points)
    assert code == 2 and out == ""
    assert "--points" in one_line(err) and f"≤ {cli.MAX_POINTS}" in err


# --------------------------------------------------------------------------------------
# Item 8: non-regular outputs and inputs
# --------------------------------------------------------------------------------------


def test_bad_input_to_a_fifo_fails_at_once(tmp_path):
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    proc = run("frf", "--fmin", 100, "--fmax", 10, "--out", fifo, timeout=60)
    assert proc.returncode == 2 and "fmax must be greater" in one_line(proc.stderr)


def test_a_fifo_gets_nothing_from_a_failed_run(tmp_path, monkeypatch, capsys):
    """The rows go to a non-regular target only once all of them are known."""
    original = MultiSpanBeam.receptance
    calls = []

    def failing_late(self, omega, compensator=None):
        calls.append(omega.size)
        h = original(self, omega, compensator)
        if len(calls) == 3:
            h[0] = np.nan
        return h

    monkeypatch.setattr(MultiSpanBeam, "receptance", failing_late)
    monkeypatch.setattr(cli, "CHUNK", 8)
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    reader = os.open(fifo, os.O_RDONLY | os.O_NONBLOCK)  # a reader is there all along
    try:
        code, _, err = main(capsys, "frf", "--points", 40, "--out", fifo)
        assert code == 2 and "not finite" in one_line(err) and len(calls) == 3
        try:
            data = os.read(reader, 2**20)
        except BlockingIOError:
            data = b""
        assert data == b""
    finally:
        os.close(reader)


def test_a_fifo_gets_the_whole_result(tmp_path, capsys):
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    chunks: list[bytes] = []

    def read() -> None:
        with open(fifo, "rb") as handle:
            chunks.append(handle.read())

    thread = threading.Thread(target=read, daemon=True)
    thread.start()
    code, _, err = main(capsys, "frf", "--points", 50, "--spans", 2, "--out", fifo)
    thread.join(30)
    assert code == 0 and err == ""
    code, whole, _ = main(capsys, "frf", "--points", 50, "--spans", 2)
    assert chunks == [whole.encode("ascii")]


def test_dev_stdout_into_a_pipe_is_standard_output():
    proc = run("frf", "--points", 3, "--spans", 2, "--out", "/dev/stdout")
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.startswith(HEADER) and proc.stdout.count("\n") == 4


@pytest.mark.parametrize("command", ["waves", "frf"])
def test_a_fifo_as_cell_is_refused_at_once(tmp_path, command):
    fifo = tmp_path / "cell.npz"
    os.mkfifo(fifo)
    proc = run(command, "--cell", fifo, "--points", 3, timeout=60)
    assert proc.returncode == 2 and "not a regular file" in one_line(proc.stderr)
    assert "--cell" in proc.stderr


@pytest.mark.parametrize("command", ["waves", "frf"])
def test_out_equal_to_the_cell_input_is_refused(tmp_path, capsys, command):
    cell = rod_cell(tmp_path, "rod")
    before = cell.read_bytes()
    link = tmp_path / "link.npz"
    link.symlink_to(cell)
    for out in (cell, link):
        code, _, err = main(capsys, command, "--cell", cell, "--points", 3, "--out", out)
        assert code == 2 and "argument --out" in one_line(err) and "--cell" in err
    assert cell.read_bytes() == before


def test_read_only_target_is_refused_and_kept(tmp_path, capsys):
    out = tmp_path / "frf.csv"
    out.write_bytes(b"keep me\n")
    out.chmod(0o444)
    code, _, err = main(capsys, "frf", "--points", 3, "--out", out)
    assert code == 1 and "read-only" in one_line(err) and "0444" in err
    assert out.read_bytes() == b"keep me\n"
    assert stat.S_IMODE(out.stat().st_mode) == 0o444
    assert sorted(p.name for p in tmp_path.iterdir()) == ["frf.csv"]


def test_a_failed_run_leaves_no_parent_folders(tmp_path, monkeypatch, capsys):
    original = cli._refined   # the printed receptance (the wave model, refined)

    def poisoned(*args):
        h = original(*args)
        h[-1] = np.inf
        return h

    monkeypatch.setattr(cli, "_refined", poisoned)
    (tmp_path / "kept").mkdir()
    out = tmp_path / "kept" / "new" / "deeper" / "frf.csv"
    code, _, err = main(capsys, "frf", "--points", 5, "--out", out)
    assert code == 2 and "not finite" in one_line(err)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["kept"]
    assert list((tmp_path / "kept").iterdir()) == []


# --------------------------------------------------------------------------------------
# Item 9: SIGTERM during --out
# --------------------------------------------------------------------------------------


def test_sigterm_during_out_leaves_no_temporary_file(tmp_path):
    out = tmp_path / "frf.csv"
    env = dict(os.environ, PYTHONPATH=str(SRC))
    proc = subprocess.Popen([sys.executable, "-m", "wavenb", "frf", "--points",
                             str(cli.MAX_POINTS), "--spans", "30", "--out", str(out)],
                            env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 60
        while not [p for p in tmp_path.iterdir() if p.name.endswith(".tmp")
                   and p.stat().st_size > 0]:
            assert proc.poll() is None, proc.communicate()
            assert time.monotonic() < deadline, "no temporary file appeared"
            time.sleep(0.05)
        proc.send_signal(signal.SIGTERM)
        _, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.communicate()
    assert proc.returncode == 1 and "terminated" in one_line(err)
    assert list(tmp_path.iterdir()) == []


def test_sigterm_handler_is_restored_after_main(capsys):
    before = signal.getsignal(signal.SIGTERM)
    assert cli.main(["frf", "--points", "3", "--spans", "1"]) == 0
    assert signal.getsignal(signal.SIGTERM) is before


# --------------------------------------------------------------------------------------
# Item 10: the cell flags
# --------------------------------------------------------------------------------------


@pytest.mark.parametrize("flag, value", [("--k1", "1e5"), ("--k2", "0"), ("--EI", "2e6"),
                                         ("--rhoA", "89"), ("--eps", "1e-3"),
                                         ("--span-length", "0.4"), ("--k1=1e5", None)])
def test_beam_flags_are_refused_with_cell(tmp_path, capsys, flag, value):
    cell = rod_cell(tmp_path, "rod")
    out = tmp_path / "h.csv"
    code, _, err = main(capsys, "frf", "--cell", cell, *([flag] if value is None
                                                          else [flag, value]),
                        "--points", 3, "--out", out)
    name = flag.split("=")[0]
    assert code == 2 and f"argument {name}: not allowed with --cell" in one_line(err)
    assert not out.exists()


def test_spans_and_gain_are_allowed_with_cell(tmp_path, capsys):
    cell = rod_cell(tmp_path, "rod")
    code, out, err = main(capsys, "frf", "--cell", cell, "--spans", 2, "--gain", -1,
                          "--points", 3)
    assert code == 0 and err == "" and out.startswith(HEADER)


@pytest.mark.parametrize("command", ["waves", "frf"])
def test_singular_coupling_names_z_lr(tmp_path, capsys, command):
    cell = tmp_path / "uncoupled.npz"
    np.savez(cell, K=np.diag([1e6, 1e6]), M=np.eye(2), left=[0], right=[1])
    code, _, err = main(capsys, command, "--cell", cell, "--points", 3)
    assert code == 2
    assert "Z_lr" in one_line(err) and "left and right faces" in err and "Check that" in err
    assert cli_cell.singular_cell_message(ValueError("other")) == "other"
