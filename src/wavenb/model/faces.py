"""The two faces of a cell from an FE export: node coordinates and field names per DOF.

An FE code exports a cell as its matrices ``K``, ``M`` (and perhaps ``C``) together with, for
every DOF, the coordinates of its node and the name of its field (``'u'``, ``'v'``, ``'w'``
for displacements, ``'p'`` for a pressure, …) — the layout pywfe reads as a ``dof`` dict with
``'coord'`` and ``'fieldvar'``.  :func:`cell_from_export` finds the left face (the DOFs at the
smallest coordinate along the waveguide axis) and the right face (the largest), and pairs
each left DOF with the right DOF of the same field at the same transverse coordinates, so
that ``right[k]`` is the image of ``left[k]`` in the next cell.

Coordinates are compared within a tolerance ``atol``: along each transverse direction the
face coordinates are sorted and cut into clusters wherever two neighbours differ by more than
``atol``, and DOFs match when their field and their clusters agree.  Sorting costs
``O(N log N)``; no pair of DOFs is compared directly.  The module needs numpy only.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["ExportCell", "FacePairs", "cell_from_export", "pair_faces"]

_ATOL_RELATIVE = 1e-8
"""Default ``atol``: this fraction of the largest extent of the coordinates."""

_SHOWN = 5
"""How many offending DOFs an error message lists."""


@dataclass(frozen=True, eq=False)
class FacePairs:
    """The two faces of a cell, found and paired (:func:`pair_faces`).

    Parameters
    ----------
    left, right : ndarray of int, shape (n,)
        The face DOFs; ``left`` in the export's DOF order, ``right[k]`` the partner of
        ``left[k]`` (same field, same transverse coordinates).
    length : float
        The cell's length along the axis (right face coordinate minus left).
    fields : ndarray, shape (n,)
        The field name of each face DOF, in face order (the empty string without ``fields``).

    Examples
    --------
    >>> faces = pair_faces([[0.0, 0.0, 0.5, 0.5], [0.0, 1.0, 1.0, 0.0]])
    >>> faces.left.tolist(), faces.right.tolist(), faces.length
    ([0, 1], [3, 2], 0.5)
    """

    left: NDArray[np.intp]
    right: NDArray[np.intp]
    length: float
    fields: NDArray


@dataclass(frozen=True, eq=False)
class ExportCell:
    """A cell read from an FE export, with its faces found and paired.

    It is a mapping of the six keyword arguments of :class:`wavenb.FECell` (``K``, ``M``,
    ``left``, ``right``, ``C``, ``support``), so ``wavenb.FECell(**cell)`` builds the cell.
    Returned by :func:`cell_from_export`.

    Parameters
    ----------
    K, M : ndarray, shape (N, N)
        The matrices as given (dense).
    left, right : ndarray of int, shape (n,)
        The face DOFs; ``left`` in the export's DOF order, ``right[k]`` the partner of
        ``left[k]`` (same field, same transverse coordinates).
    C : ndarray, shape (N, N), or None
        Viscous damping, as given.
    support : array_like, shape (n, n), or None
        Junction stiffness in face order, as given.
    length : float
        The cell's length along the axis (right face coordinate minus left).
    fields : ndarray, shape (n,)
        The field name of each face DOF, in face order (the empty string without ``fields``).
    coords : ndarray, shape (ndim, N)
        Every DOF's coordinates, as ``(ndim, N)``.
    dof_fields : ndarray, shape (N,)
        Every DOF's field name.

    Examples
    --------
    >>> import numpy as np
    >>> cell = cell_from_export(np.eye(2), np.eye(2), coords=[[0.0, 0.5]])
    >>> sorted(cell.keys()), cell.left.tolist(), cell.right.tolist(), cell.length
    (['C', 'K', 'M', 'left', 'right', 'support'], [0], [1], 0.5)
    """

    K: NDArray
    M: NDArray
    left: NDArray[np.intp]
    right: NDArray[np.intp]
    C: NDArray | None
    support: ArrayLike | None
    length: float
    fields: NDArray
    coords: NDArray[np.float64]
    dof_fields: NDArray

    _KEYS = ("K", "M", "left", "right", "C", "support")

    def keys(self) -> tuple[str, ...]:
        """The keyword arguments of :class:`wavenb.FECell` this cell supplies.

        Returns
        -------
        tuple of str
            ``('K', 'M', 'left', 'right', 'C', 'support')``.

        Examples
        --------
        >>> import numpy as np
        >>> cell_from_export(np.eye(2), np.eye(2), coords=[[0.0, 1.0]]).keys()[:2]
        ('K', 'M')
        """
        return self._KEYS

    def __getitem__(self, key: str):
        if key not in self._KEYS:
            raise KeyError(key)
        return getattr(self, key)


def _matrix(name: str, value, size: int | None) -> NDArray:
    if hasattr(value, "toarray"):  # a scipy.sparse matrix, read without importing scipy
        value = value.toarray()
    a = np.asarray(value)
    if a.ndim != 2 or a.shape[0] != a.shape[1] or a.shape[0] == 0:
        raise ValueError(f"{name} must be a non-empty square matrix, got shape {a.shape}")
    if size is not None and a.shape[0] != size:
        raise ValueError(f"{name} must have the size of K ({size} × {size}), got {a.shape}")
    if not np.issubdtype(a.dtype, np.number):
        raise ValueError(f"{name} must be numeric, got dtype {a.dtype}")
    return a


def _coordinates(coords: ArrayLike, size: int | None) -> NDArray[np.float64]:
    """The coordinates as ``(ndim, N)``, from ``(ndim, N)`` or ``(N, ndim)`` (``(ndim, N)`` when
    square)."""
    x = np.asarray(coords, dtype=float)
    if x.ndim == 1 and (size is None or x.size == size):
        x = x[None, :]
    if size is None and x.ndim == 2:
        if x.shape[0] <= 3 < x.shape[1]:
            size = x.shape[1]
        elif x.shape[1] <= 3 < x.shape[0]:
            size = x.shape[0]
        else:
            raise ValueError(f"coords of shape {x.shape} is ambiguous ((ndim, N) or (N, ndim)); "
                             "pass fields (one per DOF) to fix N")
    expected = f"(ndim, {size}) or ({size}, ndim)" if size is not None else "(ndim, N)"
    if x.ndim != 2 or size not in x.shape:
        raise ValueError(f"coords must have shape {expected}, got {x.shape}")
    if x.shape[1] != size:  # a square shape is read as (ndim, N), pywfe's layout
        x = x.T
    if not 1 <= x.shape[0] <= 3:
        raise ValueError(f"coords must have 1 to 3 coordinates per DOF, got {x.shape[0]}")
    if not np.all(np.isfinite(x)):
        raise ValueError("coords must be finite (it contains NaN or inf)")
    return x


def _clusters(values: NDArray[np.float64], atol: float, what: str) -> NDArray[np.intp]:
    """Integer labels that are equal exactly for values within ``atol`` of a neighbour."""
    order = np.argsort(values, kind="stable")
    s = values[order]
    starts = np.concatenate([[True], np.diff(s) > atol])
    labels_sorted = np.cumsum(starts) - 1
    first = s[starts]
    last = s[np.concatenate([starts[1:], [True]])]
    wide = np.flatnonzero(last - first > atol)
    if wide.size:
        k = wide[0]
        raise ValueError(f"atol: the {what} coordinates {first[k]:.9g} … {last[k]:.9g} form one "
                         f"chain of neighbours closer than atol = {atol:.3g} but span more than "
                         "atol; give a smaller atol")
    labels = np.empty_like(labels_sorted)
    labels[order] = labels_sorted
    return labels


def _multiplicity(keys: NDArray[np.intp]) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    """How many rows of ``keys`` equal each row, and the lexicographic order of the rows."""
    order = np.lexsort(keys.T[::-1])
    s = keys[order]
    starts = np.concatenate([[True], np.any(s[1:] != s[:-1], axis=1)])
    run = np.cumsum(starts) - 1
    counts = np.empty(keys.shape[0], dtype=np.intp)
    counts[order] = np.bincount(run)[run]
    return counts, order


def _describe(dofs: NDArray[np.intp], x: NDArray, names: NDArray, axis: int) -> str:
    shown = []
    for d in dofs[:_SHOWN]:
        transverse = ", ".join(f"{c:.9g}" for i, c in enumerate(x[:, d]) if i != axis)
        shown.append(f"DOF {d} (field {names[d].tolist()!r}, transverse ({transverse}))")
    more = f" and {dofs.size - _SHOWN} more" if dofs.size > _SHOWN else ""
    return "; ".join(shown) + more


def pair_faces(coords: ArrayLike, fields: ArrayLike | None = None, axis: int = 0,
               atol: float | None = None) -> FacePairs:
    """Find the two faces of a cell from its DOFs' coordinates and fields, and pair them.

    Only the coordinates are needed, so it serves an export with sparse matrices of any size;
    :func:`cell_from_export` adds the matrices.

    Parameters
    ----------
    coords : array_like, shape (ndim, N) or (N, ndim)
        The coordinates of each DOF's node (``ndim`` of 1 to 3); pywfe's ``dof['coord']``
        (a square array is read as ``(ndim, N)``).
    fields : array_like, shape (N,), optional
        The field of each DOF (``'u'``, ``'v'``, ``'w'``, ``'p'``, or integers); pywfe's
        ``dof['fieldvar']``.  Needed when a node carries more than one DOF.
    axis : int, optional
        The waveguide axis: the row of ``coords`` (after the transpose to ``(ndim, N)``)
        along which the cell repeats.  Default 0.
    atol : float, optional
        Coordinates closer than this are the same; DOFs within ``atol`` of the smallest
        (largest) axial coordinate are the left (right) face.  Default ``1e-8`` times the
        largest extent of ``coords``.

    Returns
    -------
    FacePairs
        ``left`` (in the export's DOF order), ``right`` (``right[k]`` the partner of
        ``left[k]``), the cell's ``length`` and the face ``fields``.

    Raises
    ------
    ValueError
        If ``coords`` or ``fields`` has the wrong shape, ``axis`` is out of range, the
        coordinates have no extent along ``axis``, a face has two DOFs of one field at one
        point (duplicates), or a face DOF has no partner on the other face (the message names
        the DOF, its field and its transverse coordinates).

    Examples
    --------
    A 2-D slice with two fields per node pairs the faces node by node and field by field:

    >>> coords = [[0, 0, 0, 0, 1, 1, 1, 1], [0, 0, 1, 1, 1, 1, 0, 0]]
    >>> fields = ['u', 'v', 'u', 'v', 'v', 'u', 'v', 'u']
    >>> faces = pair_faces(coords, fields)
    >>> faces.left.tolist(), faces.right.tolist(), faces.fields.tolist()
    ([0, 1, 2, 3], [7, 6, 5, 4], ['u', 'v', 'u', 'v'])
    >>> pair_faces(coords)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: coords/fields: the left face has two or more DOFs of one field at one point: ...
    """
    size = None if fields is None or np.ndim(fields) != 1 else len(fields)
    return _pair(_coordinates(coords, size), fields, axis, atol)


def _pair(x: NDArray[np.float64], fields: ArrayLike | None, axis: int,
          atol: float | None) -> FacePairs:
    ndim = x.shape[0]
    if isinstance(axis, bool) or not isinstance(axis, (int, np.integer)) or \
            not 0 <= axis < ndim:
        raise ValueError(f"axis must be an integer in 0 … {ndim - 1} (coords has {ndim} "
                         f"coordinates per DOF), got {axis!r}")
    size = x.shape[1]
    if fields is None:
        names = np.full(size, "")
    else:
        names = np.asarray(fields)
        if names.shape != (size,):
            raise ValueError(f"fields must have one name per DOF, shape ({size},), got "
                             f"{names.shape}")
    extent = float(np.ptp(x, axis=1).max())
    if atol is None:
        atol = _ATOL_RELATIVE * extent
    elif not (np.isfinite(atol) and atol > 0):
        raise ValueError(f"atol must be a positive finite number, got {atol!r}")
    along = x[axis]
    lo, hi = along.min(), along.max()
    if hi - lo <= atol:
        raise ValueError(f"coords has no extent along axis {axis} ({lo:.9g} … {hi:.9g}, atol "
                         f"{atol:.3g}): the cell needs two faces")
    left = np.flatnonzero(along <= lo + atol)
    right = np.flatnonzero(along >= hi - atol)
    faces = np.concatenate([left, right])

    _, field_ids = np.unique(names[faces], return_inverse=True)
    keys = [field_ids.reshape(-1)]
    for d in range(ndim):
        if d != axis:
            keys.append(_clusters(x[d, faces], atol, f"axis-{d}"))
    keys = np.stack(keys, axis=1)
    n_left = left.size

    for side, dofs, face_keys in (("left", left, keys[:n_left]), ("right", right, keys[n_left:])):
        repeated = dofs[_multiplicity(face_keys)[0] > 1]
        if repeated.size:
            hint = "" if fields is not None else " (give fields when a node carries several DOFs)"
            raise ValueError(f"coords/fields: the {side} face has two or more DOFs of one field "
                             f"at one point: {_describe(repeated, x, names, axis)}{hint}")

    alone = _multiplicity(keys)[0] == 1
    if alone.any():
        parts = []
        for side, other, mask in (("left", "right", alone[:n_left]),
                                  ("right", "left", alone[n_left:])):
            dofs = (left if side == "left" else right)[mask]
            if dofs.size:
                parts.append(f"{dofs.size} {side}-face DOF(s) have no partner on the {other} "
                             f"face: {_describe(dofs, x, names, axis)}")
        raise ValueError(f"coords/fields: the faces do not match ({n_left} left and "
                         f"{right.size} right DOFs at axis {axis} = {lo:.9g} and {hi:.9g}); "
                         + "; ".join(parts))

    left_order = _multiplicity(keys[:n_left])[1]
    right_order = _multiplicity(keys[n_left:])[1]
    partner = np.empty(n_left, dtype=np.intp)
    partner[left_order] = right[right_order]
    return FacePairs(left=left.astype(np.intp), right=partner, length=float(hi - lo),
                     fields=names[left])


def cell_from_export(K: ArrayLike, M: ArrayLike, coords: ArrayLike,
                     fields: ArrayLike | None = None, axis: int = 0, C: ArrayLike | None = None,
                     support: ArrayLike | None = None, atol: float | None = None) -> ExportCell:
    """Find and pair the two faces of an FE cell from its DOFs' coordinates and field names.

    Parameters
    ----------
    K, M : array_like, shape (N, N)
        Stiffness and mass matrices (dense, or anything with ``toarray()``); not checked for
        symmetry, so a u–p fluid–structure cell passes.
    coords, fields, axis
        As for :func:`pair_faces`: every DOF's coordinates, its field names (optional) and
        the waveguide axis (default 0).
    C : array_like, shape (N, N), optional
        Viscous damping matrix, passed on.
    support : array_like, shape (n, n), optional
        Junction stiffness in face order, passed on.
    atol : float, optional
        The coordinate tolerance of :func:`pair_faces` (default ``1e-8`` times the largest
        extent of ``coords``).

    Returns
    -------
    ExportCell
        ``K``, ``M``, ``left``, ``right``, ``C``, ``support`` (a mapping for
        ``wavenb.FECell(**cell)``), with the cell's ``length``, the face ``fields``, and
        every DOF's ``coords`` and ``dof_fields``.

    Raises
    ------
    ValueError
        If a matrix has the wrong shape or is not numeric, or for any reason
        :func:`pair_faces` gives (the message names the parameter and the DOFs).

    Examples
    --------
    A rod of two linear elements, DOFs numbered out of order; one field, one coordinate:

    >>> import numpy as np
    >>> k = np.array([[1.0, -1.0], [-1.0, 1.0]])
    >>> K = np.zeros((3, 3))
    >>> for e in ([2, 0], [0, 1]):
    ...     K[np.ix_(e, e)] += k
    >>> cell = cell_from_export(K, np.eye(3), coords=[0.5, 1.0, 0.0])
    >>> cell.left.tolist(), cell.right.tolist(), cell.length
    ([2], [1], 1.0)

    The result is the keyword arguments of :class:`wavenb.FECell`:

    >>> import wavenb as wn
    >>> wn.FECell(**cell).interior.tolist()
    [0]
    """
    K = _matrix("K", K, None)
    size = K.shape[0]
    M = _matrix("M", M, size)
    C = None if C is None else _matrix("C", C, size)
    x = _coordinates(coords, size)
    faces = _pair(x, fields, axis, atol)
    dof_fields = np.full(size, "") if fields is None else np.asarray(fields)
    return ExportCell(K=K, M=M, left=faces.left, right=faces.right, C=C, support=support,
                      length=faces.length, fields=faces.fields, coords=x, dof_fields=dof_fields)
