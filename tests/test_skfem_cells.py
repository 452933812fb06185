"""FE cells built with scikit-fem (wavenb.model.skfem_cells), checked against closed forms.

The wavenumbers here come from the cells' own matrices through an eigensolve written in this
file, independent of wavenb's wave code: the cell is condensed to its faces,
``Z [q_l; q_r] = [f_l; −f_r]``, and a wave ``q_r = λ q_l``, ``f_r = λ f_l`` solves the pencil

    [[−Z_ll, I], [−Z_rl, 0]] x = λ [[Z_lr, 0], [Z_rr, I]] x,   λ = e^{−jkL},

by QZ (``scipy.linalg.eig``).  Before condensing, ``D = K − ω²M`` is scaled by a diagonal
``d_i = |D_ii|^{-1/2}`` on both sides (the same on paired face DOFs, so λ is unchanged); for
the u–p pipe the pressure rows are first divided by ``−ω²ρ_f``, which makes ``D`` symmetric.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg as sl

from wavenb.model.faces import cell_from_export
from wavenb.reference.solids import korteweg_speeds, rectangle_torsion_constant

pytest.importorskip("skfem", reason="the FE cells need scikit-fem (pip install wavenb[fe])")

from wavenb.model.skfem_cells import solid_bar_cell, water_pipe_cell  # noqa: E402

STEEL = {"E": 2.1e11, "nu": 0.3, "rho": 7850.0}
BAR = {"width": 0.05, "height": 0.05, "length": 0.01, "nx": 5, "ny": 5}
# pywfe's published water-filled pipe (database/AXISYM_thin_0pt1pc_damping/description.txt)
PIPE = {"inner_radius": 0.2, "outer_radius": 0.21, "length": 0.01, "n_fluid": 20, "n_wall": 1,
        "E": 19.2e10, "nu": 0.3, "rho": 7850.0, "bulk_modulus": 2.1e9, "fluid_density": 1000.0,
        "eta": 0.001}
PYWFE_PIPE = Path("/tmp/pywfe/pywfe/database/AXISYM_thin_0pt1pc_damping")


def cell_eigenvalues(cell, frequency, pressure_rows=None, fluid_density=1.0):
    """Every λ of the cell at one frequency (Hz), by QZ on the condensed, scaled pencil."""
    omega = 2 * np.pi * frequency
    D = cell.K - omega ** 2 * cell.M
    if pressure_rows is not None:
        D = D.copy()
        D[pressure_rows] /= -(omega ** 2 * fluid_density)
    if not np.any(D.imag):
        D = D.real  # a real pencil: real QZ, several times faster
    d = 1 / np.sqrt(np.abs(np.diag(D)))
    d[cell.right] = d[cell.left]
    D = d[:, None] * D * d[None, :]
    n = cell.left.size
    b = np.concatenate([cell.left, cell.right])
    i = np.setdiff1d(np.arange(D.shape[0]), b)
    Z = D[np.ix_(b, b)] - D[np.ix_(b, i)] @ np.linalg.solve(D[np.ix_(i, i)], D[np.ix_(i, b)])
    eye, zero = np.eye(n), np.zeros((n, n))
    return sl.eig(np.block([[-Z[:n, :n], eye], [-Z[n:, :n], zero]]),
                  np.block([[Z[:n, n:], zero], [Z[n:, n:], eye]]), right=False)


def propagating_wavenumbers(cell, frequency, count, **kwargs):
    """The ``count`` right-going wavenumbers nearest the real axis, by increasing Re k."""
    lam = cell_eigenvalues(cell, frequency, **kwargs)
    k = 1j * np.log(lam[np.isfinite(lam)]) / cell.length
    k = k[np.argsort(np.abs(k.imag))][:2 * count]
    return np.sort_complex(k[k.real > 0])


def _counts(fields):
    names, counts = np.unique(fields, return_counts=True)
    return {str(n): int(c) for n, c in zip(names, counts, strict=True)}


# --- the bar ---------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def bar():
    return solid_bar_cell(**BAR, **STEEL)


def test_bar_cell_has_108_dofs_per_face_and_the_library_matrices(bar):
    assert bar.K.shape == (216, 216) and bar.left.size == bar.right.size == 108
    assert _counts(bar.fields) == {"u": 36, "v": 36, "w": 36}
    K = bar.K.real
    assert np.abs(bar.K.imag).max() == 0.0
    assert np.abs(K - K.T).max() <= 1e-12 * np.abs(K).max()
    volume = BAR["width"] * BAR["height"] * BAR["length"]
    np.testing.assert_allclose(bar.M.sum(), 3 * STEEL["rho"] * volume, rtol=1e-12)
    rigid = np.zeros((3, 216))
    for c, name in enumerate("uvw"):
        rigid[c, bar.dof_fields == name] = 1.0
    assert np.abs(K @ rigid.T).max() <= 1e-9 * np.abs(K).max()


def test_bar_longitudinal_speed_is_sqrt_e_over_rho(bar):
    f = 100.0
    k = propagating_wavenumbers(bar, f, 4)
    c = 2 * np.pi * f / k.real.min()
    # Love's lateral-inertia correction is -(nu k r_p)^2 / 2 = -2.8e-7 here
    assert c / np.sqrt(STEEL["E"] / STEEL["rho"]) - 1 == pytest.approx(-2.8e-7, abs=2e-7)


def test_bar_torsion_speed_converges_to_saint_venant():
    """5 × 5 trilinear hexahedra are 1.7 % stiff in torsion (the warping of the section);
    10 × 10 are 0.43 %: the error falls as h², to the closed form."""
    w, h = BAR["width"], BAR["height"]
    G = STEEL["E"] / (2 * (1 + STEEL["nu"]))
    polar = w * h * (w * w + h * h) / 12
    c_T = np.sqrt(G * rectangle_torsion_constant(w, h) / (STEEL["rho"] * polar))
    errors = []
    for n in (5, 10):
        cell = solid_bar_cell(w, h, BAR["length"], n, n, **STEEL)
        k = propagating_wavenumbers(cell, 100.0, 4).real
        errors.append(2 * np.pi * 100.0 / np.sort(k)[1] / c_T - 1)
    assert 0 < errors[0] < 0.02 and 0 < errors[1] < 0.005
    assert errors[0] / errors[1] == pytest.approx(4.0, rel=0.05)


def test_bar_bending_follows_euler_bernoulli_up_to_the_hexahedra_shear_locking():
    """Both bending waves have k⁴ = ω²ρA/EI; a trilinear hexahedron adds parasitic shear, a
    stiffening by (L/h)²/(2(1+ν)) with L the element length along the axis: predicted -0.38 %
    in k at L = 1 cm, -0.10 % at L = 5 mm; measured -0.37 % and -0.08 %."""
    w, h = BAR["width"], BAR["height"]
    f = 100.0
    omega = 2 * np.pi * f
    k_eb = (omega ** 2 * STEEL["rho"] * w * h / (STEEL["E"] * w * h ** 3 / 12)) ** 0.25
    errors = []
    for length in (0.01, 0.005):
        cell = solid_bar_cell(w, h, length, 5, 5, **STEEL)
        k = np.sort(propagating_wavenumbers(cell, f, 4).real)[2:]
        np.testing.assert_allclose(k[0], k[1], rtol=1e-8)  # the square section: y and z alike
        errors.append(k[0] / k_eb - 1)
        locking = (1 + (length / h) ** 2 / (2 * (1 + STEEL["nu"]))) ** -0.25 - 1
        assert errors[-1] == pytest.approx(locking, abs=2e-4)
    assert -0.005 < errors[0] < errors[1] < 0


def test_bar_loss_factor_makes_waves_decay_by_half_its_angle():
    cell = solid_bar_cell(**BAR, **STEEL, eta=0.01)
    k = propagating_wavenumbers(cell, 100.0, 4)
    longitudinal = k[np.argmin(k.real)]
    # k ∝ (1 + jη)^(-1/2): right-going waves decay (Im k < 0)
    assert np.angle(longitudinal) == pytest.approx(-np.arctan(0.01) / 2, abs=1e-7)


def test_bar_cell_is_an_fecell():
    import wavenb as wn

    cell = wn.FECell(**solid_bar_cell(0.02, 0.01, 0.01, 2, 1, **STEEL))
    assert cell.n == 3 * 3 * 2 and cell.interior.size == 0


# --- the pipe --------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def pipe():
    return water_pipe_cell(**PIPE)


def _blocks(cell):
    wall = int(np.sum(cell.dof_fields != "p"))
    assert np.all(cell.dof_fields[:wall] != "p")  # the wall's DOFs come first
    U, P = slice(0, wall), slice(wall, cell.K.shape[0])
    return U, P


def test_pipe_cell_has_the_u_p_blocks_and_their_integrals(pipe):
    a, b, L = PIPE["inner_radius"], PIPE["outer_radius"], PIPE["length"]
    U, P = _blocks(pipe)
    assert pipe.K.shape == (139, 139)
    assert _counts(pipe.fields) == {"p": 41, "u_r": 3, "u_z": 3}
    assert np.all(pipe.K[P, U] == 0) and np.all(pipe.M[U, P] == 0)
    C = -pipe.K[U, P]
    np.testing.assert_array_equal(pipe.M[P, U], PIPE["fluid_density"] * C.T)
    # ∫ 2πa dz over the wet surface: the shape functions sum to one
    np.testing.assert_allclose(C.sum(), 2 * np.pi * a * L, rtol=1e-12)
    np.testing.assert_allclose(pipe.M[P, P].sum() * PIPE["bulk_modulus"]
                               / PIPE["fluid_density"], np.pi * a ** 2 * L, rtol=1e-12)
    np.testing.assert_allclose(pipe.M[U, U].sum() / 2, PIPE["rho"] * np.pi * (b * b - a * a) * L,
                               rtol=1e-12)
    H = pipe.K[P, P]
    assert np.abs(H.sum(axis=1)).max() <= 1e-12 * np.abs(H).max()  # uniform p: no flux
    Ks = pipe.K[U, U]
    np.testing.assert_allclose(Ks.imag, PIPE["eta"] * Ks.real, rtol=1e-15, atol=0)
    assert np.abs(Ks - Ks.T).max() <= 1e-12 * np.abs(Ks).max()


def test_pipe_fluid_wave_has_the_korteweg_speed():
    """The least attenuated fluid-type wave at 20 Hz against the water-hammer speed.

    Thin wall, ``c_f / sqrt(1 + 2 R K_f / (E h))``: with the inner radius ``R = a`` it is
    0.70 % above the FE, with the mean radius ``(a + b)/2`` 0.32 %; the thin-wall formula
    is good to O(h/a) = 5 % of its correction.  The thick-wall compliance of a free tube
    (Lamé: ``Δa/a = p ((b² + a²)/(b² − a²) + ν) / E``) gives 0.08 %.
    """
    a, b = PIPE["inner_radius"], PIPE["outer_radius"]
    E, nu, K_f, rho_f = PIPE["E"], PIPE["nu"], PIPE["bulk_modulus"], PIPE["fluid_density"]
    cell = water_pipe_cell(**{**PIPE, "eta": 0.0})
    f = 20.0
    k = propagating_wavenumbers(cell, f, 2, pressure_rows=_blocks(cell)[1],
                                fluid_density=rho_f)
    assert np.abs(k.imag).max() <= 1e-9 * np.abs(k).max()
    c = 2 * np.pi * f / k.real.max()  # the slower of the two: the fluid wave
    speeds = korteweg_speeds(a, b, E, nu, K_f, rho_f)
    assert speeds.thin_inner / c - 1 == pytest.approx(0.0070, abs=0.0005)
    assert speeds.thin_mean / c - 1 == pytest.approx(0.0032, abs=0.0005)
    assert abs(speeds.thick / c - 1) < 0.0015


needs_pywfe = pytest.mark.skipif(not PYWFE_PIPE.is_dir(),
                                 reason="pywfe's pipe data is not at /tmp/pywfe")


def _pywfe_pipe():
    dof = np.load(PYWFE_PIPE / "dof.npz")
    cell = cell_from_export(np.load(PYWFE_PIPE / "K.npy"), np.load(PYWFE_PIPE / "M.npy"),
                            dof["coord"], dof["fieldvar"])
    return cell, dof


@needs_pywfe
def test_face_helper_finds_the_faces_pywfe_labels():
    cell, dof = _pywfe_pipe()
    np.testing.assert_array_equal(np.sort(cell.left), np.flatnonzero(dof["face"] == "L"))
    np.testing.assert_array_equal(np.sort(cell.right), np.flatnonzero(dof["face"] == "R"))


@needs_pywfe
def test_pipe_matrices_are_pywfes_published_ones(pipe):
    """The same mesh and elements as pywfe's COMSOL export, whose fields 'u' and 'w' are u_r
    and u_z and whose pressure rows are divided by ρ_f: every block agrees to round-off."""
    ref, dof = _pywfe_pipe()
    ours = {(round(z, 9), round(r, 9), f): i for i, (z, r, f)
            in enumerate(zip(*pipe.coords, pipe.dof_fields, strict=True))}
    name = {"u": "u_r", "w": "u_z", "p": "p"}
    order = np.array([ours[(round(z, 9), round(r, 9), name[f])] for z, r, f
                      in zip(*dof["coord"], dof["fieldvar"], strict=True)])
    pressure = dof["fieldvar"] == "p"
    for ours_, theirs in ((pipe.K, ref.K), (pipe.M, ref.M)):
        a = ours_[np.ix_(order, order)]
        a[pressure] /= PIPE["fluid_density"]
        for rows in (pressure, ~pressure):
            for cols in (pressure, ~pressure):
                block, expected = a[np.ix_(rows, cols)], theirs[np.ix_(rows, cols)]
                assert np.abs(block - expected).max() <= 1e-13 * np.abs(expected).max()


@needs_pywfe
@pytest.mark.parametrize("frequency", [20.0, 200.0, 2000.0, 5000.0])
def test_pipe_waves_agree_with_pywfes_published_pipe(pipe, frequency):
    """The six least attenuated right-going waves agree far inside 1e-10 (a few 1e-11 at 20 Hz,
    where λ is near 1, 1e-13 at kHz)."""
    ref, dof = _pywfe_pipe()
    ours = cell_eigenvalues(pipe, frequency, pressure_rows=_blocks(pipe)[1],
                            fluid_density=PIPE["fluid_density"])
    theirs = cell_eigenvalues(ref, frequency, pressure_rows=np.flatnonzero(dof["fieldvar"] == "p"))
    ours, theirs = (lam[np.abs(lam) < 1] for lam in (ours, theirs))
    ours, theirs = (lam[np.argsort(-np.abs(lam))][:6] for lam in (ours, theirs))
    np.testing.assert_allclose(ours, theirs, rtol=1e-10)


# --- bad input -------------------------------------------------------------------------------

@pytest.mark.parametrize(("builder", "kwargs", "message"), [
    (solid_bar_cell, {**BAR, **STEEL, "width": 0.0}, r"width must be a positive finite number"),
    (solid_bar_cell, {**BAR, **STEEL, "nx": 0}, r"nx must be a positive integer"),
    (solid_bar_cell, {**BAR, **STEEL, "nu": 0.5}, r"nu must be a number in \(-1, 0.5\)"),
    (solid_bar_cell, {**BAR, **STEEL, "eta": -0.1}, r"eta must be a finite number ≥ 0"),
    (water_pipe_cell, {**PIPE, "outer_radius": 0.2}, r"outer_radius must exceed inner_radius"),
    (water_pipe_cell, {**PIPE, "n_wall": 1.5}, r"n_wall must be a positive integer"),
    (water_pipe_cell, {**PIPE, "bulk_modulus": float("nan")}, r"bulk_modulus must be a positive"),
])
def test_bad_parameters_are_refused_by_name(builder, kwargs, message):
    with pytest.raises(ValueError, match=message):
        builder(**kwargs)


def test_missing_scikit_fem_says_how_to_install_it(monkeypatch):
    monkeypatch.setitem(sys.modules, "skfem", None)
    message = r"^a scikit-fem cell needs scikit-fem: pip install wavenb\[fe\]$"
    with pytest.raises(ImportError, match=message):
        solid_bar_cell(**BAR, **STEEL)


def test_make_cells_writes_a_cell_file_and_pywfes_dof_layout(tmp_path):
    import importlib.util

    import wavenb as wn

    path = Path(__file__).resolve().parents[1] / "benchmarks" / "make_cells.py"
    spec = importlib.util.spec_from_file_location("make_cells", path)
    make_cells = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(make_cells)
    cell = solid_bar_cell(0.02, 0.01, 0.01, 2, 1, **STEEL, eta=0.001)
    cell_file, dof_file = make_cells.write("bar", cell, tmp_path)
    read = wn.FECell.from_npz(cell_file)
    np.testing.assert_array_equal(read.K, cell.K)
    np.testing.assert_array_equal(read.left, cell.left)
    np.testing.assert_array_equal(read.right, cell.right)
    with np.load(dof_file) as dof:
        np.testing.assert_array_equal(dof["coord"], cell.coords)
        np.testing.assert_array_equal(dof["fieldvar"], cell.dof_fields)
        node = dof["node"]
    assert node.max() + 1 == 2 * 3 * 2  # the nodes of the 1 × 2 × 1 mesh, each with u, v, w
    for k in range(node.max() + 1):
        at = node == k
        assert sorted(cell.dof_fields[at]) == ["u", "v", "w"]
        assert np.ptp(cell.coords[:, at], axis=1).max() == 0.0
