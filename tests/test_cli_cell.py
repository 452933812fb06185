"""`wavenb waves --cell` and `wavenb frf --cell`, each run once as a subprocess (a file in, a
file out, a bad file refused without a traceback), and otherwise through ``cli.main`` in this
process."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import wavenb as wn
from wavenb import cli, cli_cell
from wavenb.structures.fe import fe_receptance

SRC = Path(__file__).resolve().parents[1] / "src"
FRAME = wn.FrameParameters(EA=2.4e9, EI=2.0e6, rhoA=89.0, length=0.2, eps=1e-3)
CELL = wn.zigzag_cell(FRAME, np.deg2rad(20.0), support=np.diag([1.0e6, 1.0e5, 1.0e5]))


def run(*args):
    env = dict(os.environ, PYTHONPATH=str(SRC))
    return subprocess.run([sys.executable, "-m", "wavenb", *map(str, args)], env=env,
                          capture_output=True, text=True, timeout=120)


def run_here(capsys, *args):
    """``run`` through :func:`wavenb.cli.main` in this process (0.3 s less a call)."""
    capsys.readouterr()
    code = cli.main([str(a) for a in args])
    out = capsys.readouterr()
    return subprocess.CompletedProcess(args, code, out.out, out.err)


@pytest.fixture(scope="module")
def cell_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("cell") / "zigzag.npz"
    CELL.save_npz(path)
    return path


def test_waves_writes_n_eigenvalues_by_decreasing_modulus(cell_file, tmp_path, capsys):
    out = tmp_path / "w.csv"
    res = run("waves", "--cell", cell_file, "--fmin", 10, "--fmax", 1000, "--points", 5,
              "--out", out)
    assert res.returncode == 0, res.stderr
    header = out.read_text().splitlines()[0]
    assert header == ("freq_hz,lambda1_re,lambda1_im,lambda2_re,lambda2_im,"
                      "lambda3_re,lambda3_im")
    data = np.loadtxt(out, delimiter=",", skiprows=1)
    assert data.shape == (5, 7)
    lam = data[:, 1::2] + 1j * data[:, 2::2]
    assert np.all(np.diff(np.abs(lam), axis=1) <= 1e-12)
    expect = wn.fe_cell_waves(CELL, 2 * np.pi * data[:, 0]).right_eigenvalues
    assert np.allclose(lam, expect, rtol=1e-15, atol=1e-15)
    stdout = run_here(capsys, "waves", "--cell", cell_file, "--points", 2, "--out", "-")
    assert stdout.returncode == 0 and stdout.stdout.startswith("freq_hz,lambda1_re")


def test_frf_cell_is_the_chain_receptance(cell_file, tmp_path, capsys):
    out = tmp_path / "h.csv"
    res = run("frf", "--cell", cell_file, "--spans", 7, "--points", 50, "--out", out)
    assert res.returncode == 0, res.stderr
    assert out.read_text().splitlines()[0] == "freq_hz,receptance_re,receptance_im"
    data = np.loadtxt(out, delimiter=",", skiprows=1)
    h = data[:, 1] + 1j * data[:, 2]
    h_fe = fe_receptance(wn.FECellChain(CELL, 7), 2 * np.pi * data[:, 0])
    assert np.allclose(h, h_fe, rtol=1e-8, atol=0)
    closed = run_here(capsys, "frf", "--cell", cell_file, "--spans", 7, "--points", 50,
                      "--gain", -2e3, "--out", tmp_path / "c.csv")
    assert closed.returncode == 0, closed.stderr
    hc = np.loadtxt(tmp_path / "c.csv", delimiter=",", skiprows=1)
    P = lambda s: -2e3 * s**1.5  # noqa: E731
    h_cl = fe_receptance(wn.FECellChain(CELL, 7), 2 * np.pi * hc[:, 0], P)
    assert np.allclose(hc[:, 1] + 1j * hc[:, 2], h_cl, rtol=1e-8, atol=0)


def test_without_cell_the_beam_is_unchanged(capsys):
    a = run_here(capsys, "frf", "--points", 3, "--spans", 2)
    assert a.returncode == 0 and a.stdout.count("\n") == 4


@pytest.mark.parametrize("content, match", [
    (None, "does not exist"),
    ("junk", "not a readable .npz"),
    (dict(K=np.eye(2), M=np.eye(2), left=[0]), "lacks the key"),
    (dict(K=np.eye(2), M=np.eye(3), left=[0], right=[1]), "M must have the size of K"),
    (dict(K=np.array([[1.0, 2.0], [0.0, 1.0]]), M=np.eye(2), left=[0], right=[1]),
     "not reciprocal pairs"),
    (dict(K=np.eye(2), M=np.eye(2), left=[0], right=[5]), "right must index DOFs"),
])
@pytest.mark.parametrize("command", ["waves", "frf"])
def test_bad_cell_files_give_one_line_and_exit_2(tmp_path, capsys, content, match, command):
    path = tmp_path / "bad.npz"
    if isinstance(content, str):
        path.write_text(content)
    elif isinstance(content, dict):
        np.savez(path, **content)
    out = tmp_path / "out.csv"
    res = run_here(capsys, command, "--cell", path, "--points", 3, "--out", out)
    assert res.returncode == 2
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and f"wavenb {command}: error:" in lines[0]
    assert re.search(match, lines[0])
    assert not out.exists()


def test_a_bad_cell_file_gives_one_line_and_exit_2_from_the_command(tmp_path):
    # the cases above in a real process once: no traceback reaches the terminal
    path = tmp_path / "bad.npz"
    path.write_text("junk")
    res = run("frf", "--cell", path, "--points", 3, "--out", tmp_path / "out.csv")
    assert res.returncode == 2 and res.stdout == ""
    assert res.stderr.count("\n") == 1 and "not a readable .npz" in res.stderr


@pytest.mark.parametrize("gain", [2.0e3, 30.0, 1e-3])
def test_cell_stability_verdict_agrees_with_nyquist(cell_file, gain):
    """The exact-root verdict for g > 0 against an independent Nyquist count of the same
    viscous twin (Im K as the viscous damping equal to it at every mode of the chain)."""
    from wavenb.analysis import modal_loss_damping, nyquist_count, return_difference
    from wavenb.structures.fe import fe_chain_matrices

    args = cli.build_parser().parse_args(["frf", "--cell", str(cell_file), "--spans", "4",
                                          "--gain", str(gain)])
    verdict = cli.closed_loop_stability(args)
    assert "Matignon" in verdict.method
    K, M, C = fe_chain_matrices(wn.FECellChain(CELL, 4))
    damping = C.real + modal_loss_damping(M.real, K.real, K.imag)
    fe = wn.FEMatrices(M.real, K.real, np.zeros_like(K.real), 0.0)
    n = fe.n_dofs
    poles = np.linalg.eigvals(np.block([[np.zeros((n, n)), np.eye(n)],
                                        [-np.linalg.solve(fe.mass, fe.stiffness),
                                         -np.linalg.solve(fe.mass, damping)]]))
    nyq = nyquist_count(return_difference(fe, damping, wn.fractional_compensator(gain, 1.5)),
                        1e-2, 1e9, poles=poles)
    assert nyq.valid
    assert verdict.unstable_roots == nyq.count
    if verdict.stable is not None:
        assert verdict.stable == (nyq.count == 0)


def test_cell_stability_is_reported_in_one_line(cell_file, tmp_path, capsys):
    out = tmp_path / "h.csv"
    res = run_here(capsys, "frf", "--cell", cell_file, "--spans", 4, "--points", 5, "--gain",
                   2e3, "--out", out)
    assert res.returncode == 0 and res.stderr.count("\n") == 1
    assert "is unstable" in res.stderr and "Matignon" in res.stderr
    res = run_here(capsys, "frf", "--cell", cell_file, "--spans", 4, "--points", 5, "--gain",
                   2e3, "--require-stable", "--out", out)
    assert res.returncode == 2 and res.stderr.count("\n") == 1
    # beyond the size limit the reason is said, in one line
    spans = cli_cell.STABILITY_MAX_DOFS // 6 + 1
    res = run_here(capsys, "frf", "--cell", cell_file, "--spans", spans, "--points", 5, "--gain",
                   2e3, "--out", out)
    assert res.returncode == 0 and res.stderr.count("\n") == 1
    assert re.search(r"not decided \(the exact root test is limited to 120 DOFs, this chain "
                     rf"has {6 * spans}\)", res.stderr)
