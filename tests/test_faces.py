"""The face helper of FE exports (wavenb.model.faces): pairing, tolerance, errors, cost."""

from __future__ import annotations

import time

import numpy as np
import pytest

import wavenb as wn
from wavenb.model.faces import cell_from_export, pair_faces


def _grid_export(nx=3, ny=4, nz=2, fields="uvw", seed=0):
    """A box of nodes (nx along the axis) with one DOF per field per node, shuffled."""
    xs, ys, zs = np.meshgrid(np.linspace(0.0, 0.1, nx), np.linspace(-0.2, 0.3, ny),
                             np.linspace(0.0, 0.05, nz), indexing="ij")
    nodes = np.stack([xs.ravel(), ys.ravel(), zs.ravel()])
    coords = np.repeat(nodes, len(fields), axis=1)
    names = np.tile(np.array(list(fields)), nodes.shape[1])
    perm = np.random.default_rng(seed).permutation(coords.shape[1])
    return coords[:, perm], names[perm]


def test_pairs_every_left_dof_with_the_right_dof_of_its_field_and_position():
    coords, names = _grid_export()
    N = names.size
    cell = cell_from_export(np.eye(N), np.eye(N), coords, names)
    assert cell.left.size == cell.right.size == 4 * 2 * 3
    assert np.all(coords[0, cell.left] == 0.0) and np.all(coords[0, cell.right] == 0.1)
    np.testing.assert_array_equal(coords[1:, cell.left], coords[1:, cell.right])
    np.testing.assert_array_equal(names[cell.left], names[cell.right])
    np.testing.assert_array_equal(cell.fields, names[cell.left])
    assert np.all(np.diff(cell.left) > 0)  # left keeps the export's DOF order
    assert cell.length == pytest.approx(0.1, rel=1e-15)
    np.testing.assert_array_equal(cell.coords, coords)
    np.testing.assert_array_equal(cell.dof_fields, names)


def test_transposed_coords_and_other_axis_give_the_same_faces():
    coords, names = _grid_export()
    N = names.size
    a = cell_from_export(np.eye(N), np.eye(N), coords, names)
    b = cell_from_export(np.eye(N), np.eye(N), coords.T, names)
    c = cell_from_export(np.eye(N), np.eye(N), np.roll(coords, 1, axis=0), names, axis=1)
    for other in (b, c):
        np.testing.assert_array_equal(a.left, other.left)
        np.testing.assert_array_equal(a.right, other.right)


def test_coordinates_within_atol_match_and_beyond_it_do_not():
    coords, names = _grid_export()
    N = names.size
    noisy = coords + np.random.default_rng(1).uniform(-1e-10, 1e-10, coords.shape)
    ref = cell_from_export(np.eye(N), np.eye(N), coords, names)
    cell = cell_from_export(np.eye(N), np.eye(N), noisy, names)  # default atol 3e-9 here
    np.testing.assert_array_equal(cell.left, ref.left)
    np.testing.assert_array_equal(cell.right, ref.right)
    moved = coords.copy()
    moved[1, ref.right[5]] += 1e-6
    with pytest.raises(ValueError, match=r"coords/fields: the faces do not match .*1 left-face "
                       r"DOF\(s\) have no partner .*1 right-face DOF\(s\)"):
        cell_from_export(np.eye(N), np.eye(N), moved, names)


def test_result_builds_an_fecell_that_sees_the_faces():
    # a rod of two elements, numbered out of order: right and left ends must be found
    k = np.array([[1.0, -1.0], [-1.0, 1.0]]) * 1e6
    m = np.array([[2.0, 1.0], [1.0, 2.0]]) / 6
    K = np.zeros((3, 3))
    M = np.zeros((3, 3))
    for e in ([1, 0], [0, 2]):
        K[np.ix_(e, e)] += k
        M[np.ix_(e, e)] += m
    cell = cell_from_export(K, M, coords=[[0.5], [0.0], [1.0]])
    fe = wn.FECell(**cell)
    assert fe.left.tolist() == [1] and fe.right.tolist() == [2] and fe.interior.tolist() == [0]


@pytest.mark.parametrize(("change", "message"), [
    (lambda c, f: (c[:, :-1], f), r"coords must have shape \(ndim, 48\) or \(48, ndim\)"),
    (lambda c, f: (np.vstack([c, c]), f), r"coords must have 1 to 3 coordinates per DOF, got 6"),
    (lambda c, f: (c, f[:-1]), r"fields must have one name per DOF, shape \(48,\)"),
    (lambda c, f: (np.where(np.arange(48) == 3, np.nan, c), f), r"coords must be finite"),
    (lambda c, f: (c, None), r"the left face has two or more DOFs of one field at one point: "
                             r"DOF \d+ \(field '', transverse .*give fields"),
    (lambda c, f: (c, np.where(f == "w", "u", f)),
     r"the left face has two or more DOFs of one field at one point: DOF \d+ \(field 'u'"),
])
def test_bad_exports_are_refused_naming_the_parameter(change, message):
    coords, names = _grid_export(nx=2, ny=4, nz=2, fields="uvw")
    coords, names = change(coords, names)
    with pytest.raises(ValueError, match=message):
        cell_from_export(np.eye(48), np.eye(48), coords, names)


def test_missing_partner_names_its_coordinates_and_field():
    coords, names = _grid_export(nx=2, ny=2, nz=1, fields="up")
    right_p = np.flatnonzero((coords[0] == 0.1) & (names == "p"))[0]
    names = names.copy()
    names[right_p] = "q"
    y = coords[1, right_p]
    with pytest.raises(ValueError, match=rf"left-face DOF\(s\) have no partner on the right face: "
                       rf"DOF \d+ \(field 'p', transverse \({y:.9g}, 0\)\).*right-face DOF\(s\) "
                       rf"have no partner on the left face: DOF {right_p} \(field 'q'"):
        cell_from_export(np.eye(8), np.eye(8), coords, names)


def test_faces_of_different_size_are_refused():
    coords = np.array([[0.0, 0.0, 1.0, 0.5], [0.0, 1.0, 0.0, 0.5]])
    with pytest.raises(ValueError, match=r"2 left and 1 right DOFs .*left-face DOF\(s\) have no "
                       r"partner on the right face: DOF 1 \(field '', transverse \(1\)\)"):
        cell_from_export(np.eye(4), np.eye(4), coords)


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"axis": 2}, r"axis must be an integer in 0 … 1 .*got 2"),
    ({"axis": True}, r"axis must be an integer"),
    ({"atol": -1.0}, r"atol must be a positive finite number, got -1.0"),
    ({"K": np.eye(3)}, r"M must have the size of K \(3 × 3\), got \(4, 4\)"),
    ({"K": np.ones((4, 3))}, r"K must be a non-empty square matrix, got shape \(4, 3\)"),
    ({"C": np.eye(2)}, r"C must have the size of K \(4 × 4\), got \(2, 2\)"),
])
def test_bad_arguments_are_refused_naming_the_parameter(kwargs, message):
    args = {"K": np.eye(4), "M": np.eye(4), "coords": [[0, 0, 1, 1], [0, 1, 0, 1]]}
    args.update(kwargs)
    with pytest.raises(ValueError, match=message):
        cell_from_export(**args)


def test_coordinates_without_extent_along_the_axis_are_refused():
    with pytest.raises(ValueError, match=r"coords has no extent along axis 1"):
        cell_from_export(np.eye(4), np.eye(4), [[0, 0, 1, 1], [0, 0, 0, 0]], axis=1)


def test_a_chain_of_close_coordinates_wider_than_atol_is_refused():
    y = np.array([0.0, 0.6, 1.2, 0.0, 0.6, 1.2]) * 1e-3
    coords = np.array([[0, 0, 0, 1, 1, 1], y])
    with pytest.raises(ValueError, match=r"atol: the axis-1 coordinates 0 … 0.0012 form one "
                       r"chain"):
        cell_from_export(np.eye(6), np.eye(6), coords, atol=1e-3)


def test_sparse_like_matrices_are_read_densely():
    class Sparse:
        shape = (4, 4)

        def toarray(self):
            return np.eye(4)

    cell = cell_from_export(Sparse(), Sparse(), [[0, 0, 1, 1], [0, 1, 0, 1]])
    assert isinstance(cell.K, np.ndarray) and cell.right.tolist() == [2, 3]


def test_pair_faces_reads_the_number_of_dofs_from_fields():
    with pytest.raises(ValueError, match=r"coords of shape \(2, 3\) is ambiguous"):
        pair_faces([[0.0, 1.0, 0.5], [0.0, 0.0, 0.0]])
    faces = pair_faces([[0.0, 1.0], [0.0, 0.0]], fields=["u", "u"])
    assert faces.left.tolist() == [0] and faces.right.tolist() == [1]


def test_pairing_cost_grows_like_n_log_n():
    """320 000 face DOFs pair by sorting; all pairs would be 2.6e10 comparisons."""
    times = {}
    for n_side in (100, 400):
        y, z = np.meshgrid(np.arange(n_side), np.arange(n_side), indexing="ij")
        face = np.stack([y.ravel(), z.ravel()]).astype(float)
        coords = np.concatenate([np.vstack([np.zeros(face.shape[1]), face]),
                                 np.vstack([np.ones(face.shape[1]), face[:, ::-1]])], axis=1)
        start = time.perf_counter()
        faces = pair_faces(coords)
        times[n_side] = time.perf_counter() - start
        assert faces.left.size == n_side ** 2
        np.testing.assert_array_equal(coords[1:, faces.left], coords[1:, faces.right])
    # 16x the DOFs: n log n predicts about 20x, all pairs 256x
    assert times[400] < 60 * times[100] + 0.5, times
