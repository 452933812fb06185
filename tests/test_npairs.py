"""The paper's steps for n wave pairs: the real-Jordan form from pairs found on the real s
axis (eqs. 9–13) and the p-actuator design of eqs. (24)–(27) from several starts."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import linear_sum_assignment

import wavenb as wn
from wavenb import paper
from wavenb.control import FittedModel, analytic_design

FRAME = wn.FrameParameters(EA=2.4e9, EI=2.0e6, rhoA=89.0, length=0.2, eps=1e-3)
CELL = wn.zigzag_cell(FRAME, np.deg2rad(20.0), support=np.diag([1.0e6, 1.0e5, 1.0e5]))
OMEGA = 2 * np.pi * np.array([10.0, 300.0, 1500.0, 3000.0, 8000.0, 9800.0])


@pytest.fixture(scope="module")
def form():
    return wn.waves.cell_real_jordan(CELL, OMEGA)


def _hand_partner(omega: float, steps: int = 500) -> list[tuple[int, int]]:
    """Plain numpy: split the undamped T on the real axis, find the conjugate pair, follow
    the eigenvalues along s = ω e^{jφ} by nearest assignment, name the pair at jω (500 steps
    of the quarter circle: 100 already name the same pairs at every ω of the tests)."""
    K, M = CELL.K.real, CELL.M.real
    b, i = np.r_[CELL.left, CELL.right], CELL.interior
    n = CELL.n

    def right_going(s):
        # at every s of the array at once (the continuation's steps are independent solves)
        D = K + np.asarray(s)[..., None, None] ** 2 * M
        Z = (D[..., b[:, None], b] - D[..., b[:, None], i]
             @ np.linalg.solve(D[..., i[:, None], i], D[..., i[:, None], b]))
        inv = np.linalg.inv(Z[..., :n, n:])
        T = np.block([[-inv @ Z[..., :n, :n], inv],
                      [Z[..., n:, n:] @ inv @ Z[..., :n, :n] - Z[..., n:, :n],
                       -Z[..., n:, n:] @ inv]])
        lam = np.linalg.eigvals(T)
        return np.take_along_axis(lam, np.argsort(np.abs(lam), axis=-1), axis=-1)[..., :n]

    lam = right_going(omega)
    dist = np.abs(lam[:, None] - np.conj(lam[None, :])) + np.diag(np.full(n, np.inf))
    j, k = np.unravel_index(np.argmin(dist), dist.shape)
    assert dist[j, k] < 1e-10 * abs(lam[j])
    path = right_going(omega * np.exp(1j * np.linspace(0, np.pi / 2, steps)[1:-1]))
    for new in path:
        lam = new[linear_sum_assignment(np.abs(lam[:, None] - new[None, :]))[1]]
    end = wn.fe_cell_waves(CELL, np.array([omega])).right_eigenvalues[0]
    to = linear_sum_assignment(np.abs(lam[:, None] - end[None, :]))[1]
    return [tuple(sorted((int(to[j]), int(to[k]))))]


def test_pairs_found_on_the_real_axis_match_a_hand_continuation(form):
    for f, omega in enumerate(OMEGA):
        assert form.pairs(f) == _hand_partner(omega)
    # one wave stays alone (real on the real axis), the other two are a conjugate pair there
    alone = form.partner == np.arange(3)
    assert np.all(alone.sum(axis=-1) == 1)
    single = form.axis_eigenvalues[alone]
    top = np.abs(form.axis_eigenvalues).max(axis=-1)
    assert np.all(np.abs(single.imag) <= 1e-12 * top)
    assert np.all(np.abs(form.axis_eigenvalues[~alone].imag)
                  >= 1e-3 * np.abs(form.axis_eigenvalues[~alone]))
    assert np.all(form.axis_conjugacy <= 1e-12)
    assert np.all(form.tracking >= wn.waves.TRACKING_MARGIN)


def test_real_axis_basis_is_real_and_jw_form_diagonalises_T(form):
    # eq. (9) on the real axis: Ỹ(σ) = [2 Re y, −2 Im y] for the pair, real to round-off
    assert np.all(form.axis_imaginary <= 1e-11)
    n = CELL.n
    lam = form.waves.right_eigenvalues
    Q = form.Q[:, :n, :n]
    assert np.allclose(Q @ form.E_tilde @ np.linalg.inv(Q), lam[..., None] * np.eye(n),
                       rtol=0, atol=1e-14)
    # eq. (31): T Ỹ = Ỹ diag(Ẽ, Ẽ⁻¹), T formed independently from the cell's impedance
    T = CELL.transfer_matrix(OMEGA)
    L = np.zeros((OMEGA.size, 2 * n, 2 * n), complex)
    L[:, :n, :n] = form.E_tilde
    L[:, n:, n:] = np.linalg.inv(form.E_tilde)
    Yt = form.Y_tilde
    scale = np.abs(T).max((-2, -1)) * np.abs(Yt).max((-2, -1)) * np.abs(L).max((-2, -1))
    err = np.abs(T @ Yt - Yt @ L).max((-2, -1)) / scale
    assert np.all(err <= 1e-11)


def test_beam_cell_reproduces_the_beam_route():
    # One Hermite beam element as an FE cell: the pairs found must be (λ1, λ2) and Ỹ the
    # beam route's real_jordan_columns (element_waves().Y_tilde).
    beam = paper.BEAM
    cell = wn.FECell(wn.stiffness_matrix(beam), wn.mass_matrix(beam), [0, 1], [2, 3])
    omega = 2 * np.pi * np.array([20.0, 200.0, 900.0])
    form = wn.waves.cell_real_jordan(cell, omega)
    assert all(form.pairs(k) == [(0, 1)] for k in range(omega.size))
    ref = wn.element_waves(omega, beam)
    rows = np.abs(ref.Y_tilde).max(axis=-1, keepdims=True)
    assert np.allclose(form.Y_tilde / rows, ref.Y_tilde / rows, rtol=0, atol=1e-8)
    assert np.allclose(form.E_tilde, ref.E_tilde, rtol=0, atol=1e-10)


def test_real_jordan_bad_input():
    with pytest.raises(ValueError, match="omega must be 1-D"):
        wn.waves.cell_real_jordan(CELL, OMEGA.reshape(2, 3))
    with pytest.raises(ValueError, match="waves must hold 2 frequencies"):
        wn.waves.cell_real_jordan(CELL, OMEGA[:2], waves=wn.fe_cell_waves(CELL, OMEGA))
    with pytest.raises(ValueError, match="points"):
        wn.waves.cell_real_jordan(CELL, OMEGA, points=0)
    with pytest.raises(ValueError, match="ambiguous"):
        wn.waves.cell_real_jordan(CELL, 2 * np.pi * np.array([2620.0]), points=1, refinements=1)


def test_weights_make_the_reflection_basis_independent():
    chain = wn.FECellChain(CELL, 10)
    omega = 2 * np.pi * np.geomspace(10.0, 2000.0, 12)
    cw = chain.waves(omega)
    form = wn.waves.cell_real_jordan(CELL, omega, waves=cw.decomposition)
    W_out, W_in = cw.power_weights()
    P = wn.control.diagonal_fractional([-4e5, -2e5, -1.6e4], [0.9, 0.95, 1.05])(1j * omega)
    rc = cw.boundary(np.eye(3), np.eye(3))
    rj = cw.boundary(np.eye(3), np.eye(3), basis=form.Q)
    plain = wn.control.reflection_norm(rc.S_tilde, rc.V, rc.J, rc.G, P, W_out, W_in)
    jordan = wn.control.reflection_norm(rj.S_tilde, rj.V, rj.J, rj.G, P, *form.weights(W_out, W_in))
    assert np.allclose(jordan, plain, rtol=0, atol=1e-12)
    assert np.all(plain < 1.0)


def _decoupled(nf: int = 5):
    s = 1j * np.geomspace(1.0, 10.0, nf)
    eye = np.ones((nf, 1, 1)) * np.eye(2)
    return s, 0.9 * eye, eye / s[:, None, None], eye, 0 * eye


def test_multistart_keeps_every_local_optimum_with_its_start():
    starts = wn.control.design_starts([-0.1, -0.2], [0.5, 1.5], count=4, seed=0)
    res = wn.control.design_diagonal_multistart(*_decoupled(), starts)
    assert [o.label for o in res.optima] == ["given"] + [f"random {k}" for k in range(1, 5)]
    for opt, (_, g0, a0) in zip(res.optima, starts, strict=True):
        assert np.array_equal(opt.start_gains, g0) and np.array_equal(opt.start_exponents, a0)
    assert np.allclose(res.best.gains, -0.9, rtol=0, atol=1e-4)
    assert np.allclose(res.best.exponents, 1.0, rtol=0, atol=1e-4)
    assert res.best.hinf <= 1e-6
    assert res.spread == (min(o.hinf for o in res.optima), max(o.hinf for o in res.optima))
    assert 1 <= res.reaching_best <= len(res.optima)
    assert "not shown to be global" in res.claim
    assert len(res.table().splitlines()) == len(res.optima) + 1


def test_multistart_reaches_the_analytic_optimum_of_one_channel():
    # The beam's power-law model makes D constant for P = g s^{3/2}: the analytic route
    # (eq. 39) gives the optimum; every start of the search must reach it.
    omega = 2 * np.pi * np.logspace(0, 3, 61)
    rel = wn.free_end_relations(omega, paper.BEAM)
    cm = FittedModel.fit(omega, rel.S, rel.V, rel.J, rel.G, (1.0, 1.0e3)).frequency_independent()
    W1 = np.diag([1.0, 0.1])
    exact = analytic_design(cm, "hinf", W1=W1)
    assert exact.attained
    s = 1j * 2 * np.pi * np.geomspace(1.0, 1.0e3, 30)
    a = cm.exponent
    S = np.broadcast_to(cm.S0, (s.size, 2, 2))
    V = (cm.v[None, :] * s[:, None] ** -a)[:, :, None]
    J = np.broadcast_to(cm.j0[None, None, :], (s.size, 1, 2))
    G = (cm.gamma * s**-a)[:, None, None]
    starts = wn.control.design_starts([-1e3], [1.0], 3, 3)
    res = wn.control.design_diagonal_multistart(s, S, V, J, G, starts,
                                                np.broadcast_to(W1, (s.size, 2, 2)))
    for opt in res.optima:
        assert abs(opt.hinf - exact.value) <= 1e-9
        assert abs(opt.gains[0] / exact.gain - 1) <= 1e-5
        assert abs(opt.exponents[0] - a) <= 1e-6


def test_effort_weight_of_eq_24_moves_the_optimum_as_derived():
    # D = [0.9 + g s^{α−1}; w g s^{α−1}] with W2 = w/s: at α = 1 constant, and
    # σ̄ = √((0.9 + g)² + w² g²) is least at g = −0.9/(1 + w²), where it is 0.9 w/√(1 + w²).
    w = 0.5
    s, *blocks = _decoupled()
    S, V, J, G = (x[:, :1, :1] for x in blocks)
    W2 = (w / s)[:, None, None]
    starts = wn.control.design_starts([-0.1], [0.5], 3, 2)
    res = wn.control.design_diagonal_multistart(s, S, V, J, G, starts, W2=W2)
    assert abs(res.best.gains[0] + 0.9 / (1 + w**2)) <= 1e-4
    assert abs(res.best.exponents[0] - 1.0) <= 1e-4
    assert abs(res.best.hinf - 0.9 * w / np.sqrt(1 + w**2)) <= 1e-8
    assert res.open_loop == pytest.approx(0.9, abs=1e-12)


def test_multistart_bad_input():
    with pytest.raises(ValueError, match="starts must hold at least one"):
        wn.control.design_diagonal_multistart(*_decoupled(), [])
    with pytest.raises(ValueError, match="each start must be"):
        wn.control.design_diagonal_multistart(*_decoupled(), [("a", [-1.0, -1.0])])
    with pytest.raises(ValueError, match="gains0 must be negative"):
        wn.control.design_diagonal_multistart(*_decoupled(), [("a", [1.0, -1.0], [1.0, 1.0])])
    with pytest.raises(ValueError, match="exponent_range must lie inside"):
        wn.control.design_starts([-1.0], [1.0], exponent_range=(0.0, 1.0))
    with pytest.raises(ValueError, match="count must be a non-negative integer"):
        wn.control.design_starts([-1.0], [1.0], count=-1)


def test_matched_start_is_the_rod_and_beam_laws():
    # Straight members: rod and beam decouple, and each channel's own law -1/G_ii is the
    # continuous one (force: (EI ρA³)^¼/√2 s^{3/2}; moment: (EI³ ρA)^¼/√2 s^{1/2}).
    straight = wn.zigzag_cell(wn.FrameParameters(FRAME.EA, FRAME.EI, FRAME.rhoA,
                                                 FRAME.length), 0.0)
    omega = 2 * np.pi * np.geomspace(1.0, 100.0, 21)
    G = wn.FECellChain(straight, 1).waves(omega).boundary(np.eye(3), np.eye(3)).G
    start = wn.control.matched_start(omega, G, (1.0, 100.0))
    EA, EI, rhoA = FRAME.EA, FRAME.EI, FRAME.rhoA
    closed = -np.array([np.sqrt(EA * rhoA), (EI * rhoA**3) ** 0.25 / np.sqrt(2),
                        (EI**3 * rhoA) ** 0.25 / np.sqrt(2)])
    assert np.allclose(start.gains / closed, 1.0, rtol=0, atol=1e-4)
    assert start.exponents.tolist() == [1.0, 1.5, 0.5]
    with pytest.raises(ValueError, match="G must have shape"):
        wn.control.matched_start(omega, G[:, 0], (1.0, 100.0))
