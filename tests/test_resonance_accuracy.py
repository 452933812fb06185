"""Issue 28 items 3–4: the beam's receptance at resonances of extreme configurations, and its
dissipative part, against an extended-precision solve of the same FE data.

The reference solves the global FE of every DOF, ``D = K − ω²M + jεK_e`` with ``K``, ``M``,
``K_e`` and ``ε`` the doubles of :func:`wavenb.fe_matrices` and ``ω`` the double the model
gets, all taken exactly, in 50-digit mpmath arithmetic by Gaussian elimination with partial
pivoting on the nonzero entries (:func:`wavenb.reference.extended.mp_solve`).  It shares
nothing with :mod:`wavenb.structures.refine` (no double-double, no block LU, no wave model);
the FE data themselves are checked here against the exact rational element matrices.

Every case is checked through the command line's ``frf`` path (:func:`wavenb.cli.compute_frf`),
where the rows are printed.  Tolerance: ``1e-8`` relative, of ``y/f`` and of each of its parts
(the part must be at least ``1e-6 |y/f|`` for its own test, as in the issue).
"""

from __future__ import annotations

import warnings
from fractions import Fraction

import mpmath
import numpy as np
import pytest

import wavenb as wn
from wavenb import paper
from wavenb.cli import build_parser, compute_frf
from wavenb.reference.extended import mp_solve
from wavenb.structures.refine import ResonanceAccuracyWarning, refined_receptance

DPS = 50
RTOL = 1e-8


def mp_receptance(structure: wn.MultiSpanBeam, freq_hz: np.ndarray, compensator=None
                  ) -> np.ndarray:
    """``y_0/f`` of the FE data of :func:`wavenb.fe_matrices`, solved in ``DPS`` digits;
    a compensator's ``P(jω)`` (its double) enters as ``−P`` at ``y_0``."""
    fe = wn.fe_matrices(structure)
    n = fe.n_dofs
    out = []
    with mpmath.workdps(DPS):
        eps = mpmath.mpf(float(fe.eps))
        for f in np.atleast_1d(freq_hz):
            w2 = mpmath.mpf(float(2.0 * np.pi * float(f))) ** 2   # the double ω, exactly
            rows = []
            for i in range(n):
                row = [0] * n
                for j in range(max(0, i - 3), min(n, i + 4)):
                    k, m, ke = fe.stiffness[i, j], fe.mass[i, j], fe.element_stiffness[i, j]
                    row[j] = mpmath.mpc(mpmath.mpf(k) - w2 * mpmath.mpf(m), eps * mpmath.mpf(ke))
                rows.append(row)
            if compensator is not None:
                p = complex(compensator(np.array([2j * np.pi * float(f)]))[0])
                rows[0][0] -= mpmath.mpc(p.real, p.imag)
            out.append(complex(mp_solve(rows, [1] + [0] * (n - 1))[0]))
    return np.array(out)


def _beam(n=10, length=0.4, k1=1e5, k2=1e5, eps=1e-7) -> wn.MultiSpanBeam:
    return wn.MultiSpanBeam(n, wn.BeamParameters(2.0e6, 89.0, length, eps),
                            wn.SupportParameters(k1, k2))


def _cli(structure: wn.MultiSpanBeam, fmin: float, fmax: float, points: int = 2,
         extra: tuple[str, ...] = ()):
    b, s = structure.beam, structure.support
    args = build_parser().parse_args(
        ["frf", "--spans", str(structure.n_spans), "--span-length", repr(b.length),
         "--EI", repr(b.EI), "--rhoA", repr(b.rhoA), "--eps", repr(b.eps),
         "--k1", repr(s.k1), "--k2", repr(s.k2), "--fmin", repr(float(fmin)),
         "--fmax", repr(float(fmax)), "--points", str(points), *extra])
    with warnings.catch_warnings():
        warnings.simplefilter("error", ResonanceAccuracyWarning)  # nothing may be flagged
        return compute_frf(args)


def _check(h: np.ndarray, ref: np.ndarray, parts: bool = True) -> None:
    rel = np.abs(h - ref) / np.abs(ref)
    assert np.all(rel <= RTOL), f"relative error {rel.max():.2e} > {RTOL:.0e}"
    if not parts:
        return
    for name, got, want in (("Re", h.real, ref.real), ("Im", h.imag, ref.imag)):
        sized = np.abs(want) >= 1e-6 * np.abs(ref)
        err = np.abs(got - want)[sized] / np.abs(want)[sized]
        assert np.all(err <= RTOL), f"{name}: relative error {err.max():.2e} of itself"


def test_fe_data_are_the_exact_element_matrices_rounded():
    """The reference takes fe_matrices' doubles: check them against exact rationals (2 ulp)."""
    structure = _beam(n=3, length=1000.0)
    fe = wn.fe_matrices(structure)
    el = structure.beam
    span, ei, rho = Fraction(el.length), Fraction(el.EI), Fraction(el.rhoA)
    k_hat = [[12, 6, -12, 6], [6, 4, -6, 2], [-12, -6, 12, -6], [6, 2, -6, 4]]
    m_hat = [[156, 22, 54, -13], [22, 4, 13, -3], [54, 13, 156, -22], [-13, -3, -22, 4]]
    d = [1, span, 1, span]
    n = fe.n_dofs
    k, m = [[Fraction(0)] * n for _ in range(n)], [[Fraction(0)] * n for _ in range(n)]
    for e in range(structure.n_spans):
        for a in range(4):
            for b in range(4):
                i, j = 2 * e + a, 2 * e + b
                if i < n and j < n:
                    k[i][j] += ei / span**3 * k_hat[a][b] * d[a] * d[b]
                    m[i][j] += rho * span / 420 * m_hat[a][b] * d[a] * d[b]
    exact_ke = np.array([[float(v) for v in r] for r in k])   # the elements only
    for node in range(1, structure.n_spans):
        k[2 * node][2 * node] += Fraction(structure.support.k1)
        k[2 * node + 1][2 * node + 1] += Fraction(structure.support.k2)
    exact_k = np.array([[float(v) for v in r] for r in k])
    exact_m = np.array([[float(v) for v in r] for r in m])
    np.testing.assert_allclose(fe.stiffness, exact_k, rtol=4.5e-16, atol=0)
    np.testing.assert_allclose(fe.element_stiffness, exact_ke, rtol=4.5e-16, atol=0)
    np.testing.assert_allclose(fe.mass, exact_m, rtol=4.5e-16, atol=0)
    assert fe.eps == structure.beam.eps


F_TOP_1000 = 0.24181085997750446


def test_top_mode_of_1000_m_spans():
    """Issue: wave model off by 0.148 (plain double FE 3e-4); two ulp-adjacent rows."""
    structure = _beam(length=1000.0)
    freq, h = _cli(structure, F_TOP_1000, np.nextafter(F_TOP_1000, 1.0))
    _check(h, mp_receptance(structure, freq))


def test_mode_of_stiff_supports_k_1e12():
    structure = _beam(k1=1e12, k2=1e12)
    freq, h = _cli(structure, 943667.7759698545, 943667.78)
    _check(h, mp_receptance(structure, freq))


@pytest.mark.parametrize("n_spans", [30, 10, 60])
def test_first_mode_of_the_paper_beam_and_of_30_spans(n_spans):
    """Issue: 30 spans first mode 9.6e-7, the paper's beam first mode 5.5e-8 (60 spans: the
    LAPACK band LU of long chains, ``LAPACK_SPANS``)."""
    structure = paper.beam(n_spans)
    f1 = wn.natural_frequencies(structure, count=1)[0]
    freq, h = _cli(structure, f1 * (1 - 1e-9), f1, points=2)
    _check(h, mp_receptance(structure, freq))


def test_dissipative_part_at_low_frequency():
    """Issue item 4: span 10 m at 0.0192 Hz, Im = −2.73673e-11 against −2.73686e-11."""
    structure = _beam(length=10.0)
    freq, h = _cli(structure, 0.0192, 0.0193)
    ref = mp_receptance(structure, freq)
    _check(h, ref)
    err = np.abs(h.imag - ref.imag) / np.abs(ref.imag)
    assert np.all(err <= RTOL), f"Im(y/f): relative error {err.max():.2e} of itself"


def test_an_undamped_beam_gives_a_real_receptance_at_its_mode():
    """Issue: with --eps 0 at 1803.338482679635 Hz the output had Im = 2.4e5."""
    structure = _beam(eps=0.0)
    freq, h = _cli(structure, 1803.338482679635, 1803.3384826796355)
    assert np.all(h.imag == 0.0)
    _check(h, mp_receptance(structure, freq), parts=False)


def test_a_band_across_a_mode_is_right_on_every_row():
    """Every row of a fine band across the paper's beam's first peak, both parts."""
    structure = paper.beam()
    f1 = wn.natural_frequencies(structure, count=1)[0]
    freq, h = _cli(structure, f1 * (1 - 2e-7), f1 * (1 + 2e-7), points=5)
    _check(h, mp_receptance(structure, freq))


def test_rows_beyond_the_refinement_limit_are_flagged(monkeypatch):
    """Too many spans to refine: the rows that need it are named, with the estimate."""
    import wavenb.structures.refine as refine

    monkeypatch.setattr(refine, "REFINE_MAX_SPANS", 5)
    structure = paper.beam()
    out = refined_receptance(structure, 2 * np.pi * np.array([10.19, 50.0]))
    assert out.flagged.all() and not out.refined.any()
    lines = out.warnings(np.array([10.19, 50.0]))
    assert len(lines) == 1
    assert "not refined: the refinement is limited to 5 spans" in lines[0]
    assert "f = 10.19, 50 Hz" in lines[0] and "estimated relative error up to" in lines[0]


def test_the_refinement_is_bounded_and_says_so():
    """Beyond the allowance of frequencies × spans the rows are flagged, not refined."""
    structure = paper.beam()
    freq = np.array([10.19, 50.0, 90.0])
    out = refined_receptance(structure, 2 * np.pi * freq, max_node_rows=2 * structure.n_spans)
    assert out.refined.tolist() == [True, True, False]
    assert out.flagged.tolist() == [False, False, True]
    (line,) = out.warnings(freq)
    assert "f = 90 Hz" in line and "not refined" in line
    assert "of the imaginary part up to" in line   # the wave model's Im: ~u/ε of itself
    assert out.error[2] > 1e3 * out.error[:2].max()


def test_a_row_at_an_exact_pole_is_said_to_be_one(monkeypatch):
    """D singular to working precision (the LU breaks down): flagged as a pole, by name."""
    import wavenb.structures.refine as refine

    original = refine._Chain.solve

    def breaks_down(self, r):   # the LU of the first row meets an exactly singular pivot
        x = original(self, r)
        x[:1] = np.inf
        return x

    monkeypatch.setattr(refine._Chain, "solve", breaks_down)
    freq = np.array([1803.338482679635])
    out = refined_receptance(_beam(eps=0.0), 2 * np.pi * freq)
    assert out.pole.tolist() == [True] and out.flagged[0] and np.isinf(out.error[0])
    (line,) = out.warnings(freq)
    assert "at a pole of the undamped beam" in line and "f = 1803.338482679635 Hz" in line
    assert np.all(out.receptance.imag == 0.0)


def test_the_closed_loop_is_closed_on_the_refined_open_loop():
    """``--gain``: ``y/f = H / (1 − H P)`` from the refined ``H``, against the FE with ``−P``
    in the dynamic stiffness, across the open loop's first peak."""
    from wavenb.control import fractional_compensator

    structure = paper.beam()
    f1 = wn.natural_frequencies(structure, count=1)[0]
    freq, h = _cli(structure, f1 * (1 - 1e-6), f1 * (1 + 1e-6), points=3,
                   extra=("--gain", "-2300"))
    _check(h, mp_receptance(structure, freq, fractional_compensator(-2300.0, 1.5)))
