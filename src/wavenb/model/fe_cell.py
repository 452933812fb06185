"""A cell from any finite-element matrices (eqs. 1–4 for ``n`` DOFs per face; beyond the paper).

The paper's eqs. (1)–(4) hold for any cell whose two faces carry ``n`` DOFs each: the
cell's impedance between its faces relates the face displacements to the face forces,

.. math:: Z \\begin{bmatrix} q_i \\\\ q_{i+1} \\end{bmatrix}
          = \\begin{bmatrix} f_i \\\\ -f_{i+1} \\end{bmatrix},

and the transfer matrix ``T`` (``[q_{i+1}; f_{i+1}] = T [q_i; f_i]``, size ``2n × 2n``)
follows from its blocks.  :class:`FECell` takes the mass, stiffness and (optionally) viscous
damping matrices of a cell from any FE code, the index arrays of its left and right faces,
and condenses every other (interior) DOF dynamically at each frequency:

.. math:: D(ω) = K + jωC − ω^2 M, \\qquad
          Z = D_{bb} − D_{bi} D_{ii}^{-1} D_{ib},

with ``b = [left, right]``.  A complex ``K`` carries a loss factor (hysteretic damping,
``K(1 + jε)`` for ``ω > 0``).  Everything is batched over a leading frequency axis.

The state at a face is ``[q; f]`` with ``q`` the face DOFs in the order of ``left`` (or
``right``) and ``f`` the work-conjugate internal forces, signed as in eq. (1).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _doubledouble as _dd
from .._validation import as_frequencies, check_instance, check_positive_int
from .assembly import assemble_chain
from .cells import _sub_element, transfer_from_impedance
from .element import mass_matrix, stiffness_matrix
from .parameters import BeamParameters, SupportParameters

__all__ = ["FECell", "beam_cell"]

_SYMMETRY_RTOL = 1e-10
"""Relative asymmetry ``max|A − Aᵀ| / max|A|`` above which a matrix counts as unsymmetric."""

DD_INTERIOR_LIMIT = 64
"""Interior DOFs up to which :meth:`FECell.impedance` condenses in double-double; a larger
interior is condensed in double (the refined solve's cost and memory grow with the interior
times the face, and a large cell's own rounding dominates by then)."""


SMALL_CELL = 8
"""DOFs per face up to which a symmetric cell is split through ``T`` and refined on the
pencil with a Newton step per eigenpair (``O(n⁴)`` per frequency, the most accurate at the
sharp resonances of long chains of small cells); larger or unsymmetric cells are split once on
the pencil (:func:`wavenb.waves.pencil.pencil_waves`, ``O(n³)``)."""


def _is_symmetric(a: NDArray | None) -> bool:
    if a is None:
        return True
    scale = np.abs(a).max()
    return not (scale > 0 and np.abs(a - a.T).max() > _SYMMETRY_RTOL * scale)


def _matrix(name: str, value: ArrayLike, size: int | None = None) -> NDArray[np.complex128]:
    try:
        a = np.asarray(value)
    except Exception as exc:  # pragma: no cover - numpy raises for ragged input
        raise ValueError(f"{name} must be a square numeric matrix ({exc})") from exc
    if a.dtype == object or not (np.issubdtype(a.dtype, np.number) or a.dtype == bool):
        raise ValueError(f"{name} must be a square numeric matrix, got dtype {a.dtype}")
    if a.ndim != 2 or a.shape[0] != a.shape[1] or a.shape[0] == 0:
        raise ValueError(f"{name} must be a non-empty square matrix, got shape {a.shape}")
    if size is not None and a.shape[0] != size:
        raise ValueError(f"{name} must have the size of K ({size} × {size}), got {a.shape}")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name} must be finite (it contains NaN or inf)")
    return a.astype(complex)


def _indices(name: str, value: ArrayLike, size: int) -> NDArray[np.intp]:
    a = np.asarray(value)
    if a.ndim != 1 or a.size == 0:
        raise ValueError(f"{name} must be a non-empty 1-D array of DOF indices, got shape "
                         f"{a.shape}")
    if a.dtype == bool or not np.issubdtype(a.dtype, np.integer):
        if not (np.issubdtype(a.dtype, np.floating) and np.all(np.isfinite(a))
                and np.all(a == np.round(a))):
            raise ValueError(f"{name} must hold integer DOF indices, got dtype {a.dtype}")
    a = a.astype(np.intp)
    if np.any(a < 0) or np.any(a >= size):
        raise ValueError(f"{name} must index DOFs 0 … {size - 1} of K, got {a.tolist()}")
    if np.unique(a).size != a.size:
        raise ValueError(f"{name} repeats a DOF: {a.tolist()}")
    return a


def _fits(what: str, size: int) -> None:
    """Raise ``MemoryError`` naming ``what`` when ``size`` bytes would not fit."""
    from .._memory import available_memory

    free = available_memory()
    if size > free // 2:
        raise MemoryError(f"{what}: {size / 2**30:.3g} GiB as complex numbers, and this "
                          f"process can have {free / 2**30:.3g} GiB")


def _check_declared_sizes(path: Path) -> None:
    """Read the shapes an ``.npz`` declares (its ``.npy`` headers) and refuse, before
    decompressing anything, a file whose arrays would not fit in memory (a few MB of
    zeros can declare GB)."""
    import zipfile

    total = 0
    with zipfile.ZipFile(path) as archive:
        for info in archive.infolist():
            with archive.open(info) as member:
                version = np.lib.format.read_magic(member)
                read = (np.lib.format.read_array_header_1_0 if version == (1, 0)
                        else np.lib.format.read_array_header_2_0)
                shape, _, dtype = read(member, max_header_size=2**20)
            count = int(np.prod(shape, dtype=object))
            total += count * max(np.dtype(dtype).itemsize, 16)
    _fits(f"cell file {str(path)!r} declares arrays of", total)


@dataclass(frozen=True, eq=False)
class FECell:
    """One cell given by FE matrices, with ``n`` DOFs on each face (eqs. 1–4, general ``n``).

    Parameters
    ----------
    K : array_like, shape (N, N)
        Stiffness matrix, real or complex (a complex ``K`` carries the loss factor).
    M : array_like, shape (N, N)
        Mass matrix.  ``K`` and ``M`` need not be symmetric: a fluid–structure cell in
        u–p form has its coupling block in ``K`` and the transpose (times the fluid density)
        in ``M``.
    left : array_like of int, shape (n,)
        DOFs of the left face, in face order.
    right : array_like of int, shape (n,)
        DOFs of the right face, in the same face order (``right[k]`` is the image of
        ``left[k]`` in the next cell).
    C : array_like, shape (N, N), optional
        Viscous damping matrix (adds ``jωC``); default none.
    support : array_like, shape (n, n), optional
        Stiffness added at every interior junction of a chain, in face order.
    beam : BeamParameters, optional
        The beam span this cell discretises, when it was built by :func:`beam_cell`: its
        waves then come from the element's closed-form split (one element), and a chain of
        it condenses where the span is short against the wavelength.  ``None`` for any
        other cell.

    Attributes
    ----------
    n : int
        DOFs per face (the number of wave pairs).
    interior : ndarray of int
        The condensed DOFs (all but ``left`` and ``right``).
    symmetric : bool
        Whether ``K``, ``M``, ``C`` and ``support`` are all symmetric (``A = Aᵀ`` within
        ``1e-10`` of the largest entry).  The wave split does not need it; the power flow of
        :func:`wavenb.conventions.time_averaged_power` is defined only for a symmetric cell,
        whose face forces are work-conjugate to its face DOFs.

    Raises
    ------
    ValueError
        If a matrix is not square, not of ``K``'s size or not finite, or the faces are not
        a consistent partition (equal length, integer, in range, disjoint).

    Examples
    --------
    Two Hermite beam elements form a cell with one interior node; its transfer matrix is
    the product of the two elements' (eq. 3 twice):

    >>> import numpy as np
    >>> import wavenb as wn
    >>> half = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.2)
    >>> K = np.zeros((6, 6)); M = np.zeros((6, 6))
    >>> for e in (0, 2):
    ...     K[e:e + 4, e:e + 4] += wn.stiffness_matrix(half).real
    ...     M[e:e + 4, e:e + 4] += wn.mass_matrix(half)
    >>> cell = wn.FECell(K, M, left=[0, 1], right=[4, 5])
    >>> cell.n, cell.interior.tolist()
    (2, [2, 3])
    >>> omega = 2 * np.pi * np.array([10.0, 500.0])
    >>> T2 = np.linalg.matrix_power(wn.transfer_matrix(omega, half), 2)
    >>> bool(np.allclose(cell.transfer_matrix(omega), T2, rtol=1e-8, atol=1e-8 * abs(T2).max()))
    True
    """

    K: NDArray[np.complex128]
    M: NDArray[np.complex128]
    left: NDArray[np.intp]
    right: NDArray[np.intp]
    C: NDArray[np.complex128] | None = None
    support: NDArray[np.complex128] | None = None
    beam: BeamParameters | None = None

    def __post_init__(self) -> None:
        K = _matrix("K", self.K)
        size = K.shape[0]
        M = _matrix("M", self.M, size)
        C = None if self.C is None else _matrix("C", self.C, size)
        left = _indices("left", self.left, size)
        right = _indices("right", self.right, size)
        if left.size != right.size:
            raise ValueError(f"left and right must have equal length, got {left.size} and "
                             f"{right.size}")
        common = np.intersect1d(left, right)
        if common.size:
            raise ValueError(f"left and right must be disjoint; both contain {common.tolist()}")
        support = None
        if self.support is not None:
            support = _matrix("support", self.support)
            if support.shape != (left.size, left.size):
                raise ValueError(f"support must be {left.size} × {left.size} (face order), got "
                                 f"{support.shape}")
        for name, value in (("K", K), ("M", M), ("C", C), ("left", left), ("right", right),
                            ("support", support)):
            object.__setattr__(self, name, value)
        object.__setattr__(self, "_symmetric", all(_is_symmetric(a) for a in (K, M, C, support)))
        if self.beam is not None:
            check_instance("beam", self.beam, BeamParameters)
            if left.size != 2 or size % 2:
                raise ValueError(f"beam: a beam cell has the two DOFs [y, θ] per face and two "
                                 f"per node, got {left.size} per face and {size} in all")

    @property
    def elements(self) -> int:
        """Elements of a beam cell (:func:`beam_cell`), from its node count; 0 otherwise."""
        return self.K.shape[0] // 2 - 1 if self.beam is not None else 0

    # -- constructors ---------------------------------------------------------------------

    @classmethod
    def from_npz(cls, path: str | Path) -> FECell:
        """Read a cell from an ``.npz`` file with keys ``K``, ``M``, ``left``, ``right`` and
        optional ``C``, ``support``.

        An FE export without ``left``/``right`` may give ``coords`` (each DOF's node
        coordinates, ``(ndim, N)``), optional ``fields`` (each DOF's field name) and ``axis``
        (default 0): the faces are then found and paired by
        :func:`wavenb.model.faces.cell_from_export`.  The arrays' declared sizes are
        checked against the memory this process can have before anything is read.

        Parameters
        ----------
        path : str or Path
            The file.

        Returns
        -------
        FECell
            The validated cell.

        Raises
        ------
        ValueError
            If the file is missing, unreadable, lacks a required key, has an unknown key, or
            the cell is invalid (the message names the key).
        MemoryError
            If the arrays it declares would not fit in memory (the message says how large).

        Examples
        --------
        >>> import numpy as np, tempfile, os
        >>> import wavenb as wn
        >>> path = os.path.join(tempfile.mkdtemp(), "rod.npz")
        >>> K = np.array([[1.0, -1.0], [-1.0, 1.0]]) * 1e6
        >>> M = np.array([[2.0, 1.0], [1.0, 2.0]]) / 6
        >>> np.savez(path, K=K, M=M, left=[0], right=[1])
        >>> wn.FECell.from_npz(path).n
        1
        """
        path = Path(path)
        try:
            _check_declared_sizes(path)
            with np.load(path, allow_pickle=False) as data:
                arrays = {key: np.array(data[key]) for key in data.files}
        except FileNotFoundError:
            raise ValueError(f"cell file {str(path)!r} does not exist") from None
        except MemoryError:
            raise
        except Exception as exc:
            raise ValueError(f"cell file {str(path)!r} is not a readable .npz file "
                             f"({type(exc).__name__})") from None
        known = {"K", "M", "C", "left", "right", "support", "coords", "fields", "axis"}
        unknown = sorted(set(arrays) - known)
        if unknown:
            raise ValueError(f"cell file {str(path)!r} has unknown key(s) {', '.join(unknown)}")
        if "left" not in arrays and "right" not in arrays and "coords" in arrays:
            from .faces import cell_from_export

            axis = int(arrays.pop("axis", 0))
            export = cell_from_export(arrays.pop("K", None), arrays.pop("M", None),
                                      arrays.pop("coords"), arrays.pop("fields", None), axis,
                                      arrays.pop("C", None), arrays.pop("support", None))
            return cls(**export)
        missing = [k for k in ("K", "M", "left", "right") if k not in arrays]
        if missing:
            raise ValueError(f"cell file {str(path)!r} lacks the key(s) {', '.join(missing)} "
                             f"(or give 'coords', and 'fields', for the faces to be found)")
        for key in ("coords", "fields", "axis"):
            arrays.pop(key, None)
        return cls(**arrays)

    @classmethod
    def from_matrix_market(cls, K: str | Path, M: str | Path, left: ArrayLike,
                           right: ArrayLike, C: str | Path | None = None,
                           support: ArrayLike | None = None) -> FECell:
        """Read ``K``, ``M`` (and ``C``) from Matrix Market files (``scipy.io.mmread``).

        Parameters
        ----------
        K, M : str or Path
            Matrix Market files of the stiffness and mass matrices (dense or sparse).
        left, right : array_like of int
            Face DOFs, as for :class:`FECell`.
        C : str or Path, optional
            Matrix Market file of the viscous damping matrix.
        support : array_like, shape (n, n), optional
            Junction stiffness, as for :class:`FECell`.

        Returns
        -------
        FECell
            The validated cell.

        Raises
        ------
        ValueError
            If a file cannot be read, or the cell is invalid.
        MemoryError
            If a declared matrix would not fit in memory as a dense complex array.

        Examples
        --------
        >>> import numpy as np, scipy.io, tempfile, os
        >>> import wavenb as wn
        >>> folder = tempfile.mkdtemp()
        >>> scipy.io.mmwrite(os.path.join(folder, "K.mtx"), np.array([[1e6, -1e6], [-1e6, 1e6]]))
        >>> scipy.io.mmwrite(os.path.join(folder, "M.mtx"), np.array([[2.0, 1.0], [1.0, 2.0]]))
        >>> cell = wn.FECell.from_matrix_market(os.path.join(folder, "K.mtx"),
        ...                                     os.path.join(folder, "M.mtx"), [0], [1])
        >>> cell.K.shape
        (2, 2)
        """
        import scipy.io

        def read(name: str, file: str | Path) -> NDArray:
            try:
                rows, cols, *_ = scipy.io.mminfo(str(file))
            except Exception as exc:
                raise ValueError(f"{name}: cannot read Matrix Market file {str(file)!r} "
                                 f"({type(exc).__name__})") from None
            _fits(f"{name} ({str(file)!r}) declares {rows} × {cols}", 16 * rows * cols)
            try:
                a = scipy.io.mmread(str(file))
            except Exception as exc:
                raise ValueError(f"{name}: cannot read Matrix Market file {str(file)!r} "
                                 f"({type(exc).__name__})") from None
            return a.toarray() if hasattr(a, "toarray") else np.asarray(a)

        return cls(read("K", K), read("M", M), left, right,
                   None if C is None else read("C", C), support)

    # -- properties -----------------------------------------------------------------------

    @property
    def n(self) -> int:
        """DOFs per face (the number of wave pairs)."""
        return int(self.left.size)

    @property
    def symmetric(self) -> bool:
        """Whether every matrix of the cell is symmetric (see the class docstring)."""
        return self._symmetric

    @property
    def small(self) -> bool:
        """Whether the wave split takes the small route: a symmetric cell with at most
        :data:`SMALL_CELL` DOFs per face, split through ``T`` and refined by a Newton step
        per eigenpair (every other cell is split once on the pencil)."""
        return self.symmetric and self.n <= SMALL_CELL

    @property
    def interior(self) -> NDArray[np.intp]:
        """The condensed DOFs (all but ``left`` and ``right``), ascending."""
        return np.setdiff1d(np.arange(self.K.shape[0]), np.r_[self.left, self.right])

    def support_matrix(self) -> NDArray[np.complex128]:
        """The junction stiffness (``n × n`` zeros without a support).

        Returns
        -------
        ndarray, shape (n, n)
            Complex junction stiffness in face order.
        """
        return np.zeros((self.n, self.n), complex) if self.support is None else self.support

    def dynamic_stiffness(self, omega: ArrayLike) -> NDArray[np.complex128]:
        """``D(ω) = K + jωC − ω²M`` on all DOFs, batched.

        Parameters
        ----------
        omega : array_like
            Angular frequencies in rad/s, any shape, ``ω ≥ 0``.

        Returns
        -------
        ndarray, shape (*omega.shape, N, N)
            Complex dynamic stiffness (symmetric for a symmetric cell).
        """
        om = as_frequencies(omega, allow_zero=True)[..., None, None]
        d = self.K - om**2 * self.M
        if self.C is not None:
            d = d + 1j * om * self.C
        return d

    def impedance(self, omega: ArrayLike, exact: bool = True) -> NDArray[np.complex128]:
        """Cell impedance on ``[left; right]`` by dynamic condensation (eq. 1), batched.

        ``Z = D_bb − D_bi D_ii⁻¹ D_ib`` with ``b = [left, right]`` and ``i`` the interior;
        singular at the natural frequencies of the cell with both faces clamped.

        Parameters
        ----------
        omega : array_like
            Angular frequencies in rad/s, any shape, ``ω ≥ 0``.
        exact : bool, optional
            Condense in double-double and round once (default; up to
            :data:`DD_INTERIOR_LIMIT` interior DOFs), or in double (``False``: for a wave
            split that is not refined to that accuracy anyway, at a fraction of the cost).

        Returns
        -------
        ndarray, shape (*omega.shape, 2n, 2n)
            Complex impedance (symmetric for a symmetric cell).
        """
        om = as_frequencies(omega, allow_zero=True)
        b = np.r_[self.left, self.right]
        i = self.interior
        if i.size > DD_INTERIOR_LIMIT or (i.size and not exact):
            d = self.dynamic_stiffness(om)
            return d[..., b[:, None], b] - d[..., b[:, None], i] @ self._interior_solve(d)
        d = _dd.dynamic_stiffness(self.K, self.M, self.C, om)

        def block(rows: NDArray, cols: NDArray) -> tuple[NDArray, NDArray]:
            return d[0][..., rows[:, None], cols], d[1][..., rows[:, None], cols]

        if not i.size:
            return block(b, b)[0]
        # In double-double, rounded once at the end: the small entries of Z are differences
        # of large ones (a stiff member seen through a soft mode), and a condensation in
        # double loses their digits (2e-11 relative at a lightly damped zigzag-frame
        # resonance, 1.5e-9 in the chain's receptance; notebook 12).
        x, _ = _dd.refined_solve(block(i, i), block(i, b))
        return _dd.residual(block(b, b), block(b, i), x)[0]

    def impedance_derivative(self, omega: ArrayLike) -> NDArray[np.complex128]:
        """``dZ/dω`` of the condensed impedance, batched (in double).

        With ``D' = jC − 2ωM``, ``X = D_ii⁻¹ D_ib`` and ``X̄ = D_bi D_ii⁻¹``:
        ``Z' = D'_bb − D'_bi X − X̄ D'_ib + X̄ D'_ii X``.  It decides the direction of an
        undamped wave by causality (:func:`wavenb.fe_cell_waves`).

        Parameters
        ----------
        omega : array_like
            Angular frequencies in rad/s, any shape, ``ω ≥ 0``.

        Returns
        -------
        ndarray, shape (*omega.shape, 2n, 2n)
            The derivative in the units of ``Z`` per rad/s.
        """
        om = as_frequencies(omega, allow_zero=True)[..., None, None]
        dd = -2 * om * self.M
        if self.C is not None:
            dd = dd + 1j * self.C
        b = np.r_[self.left, self.right]
        i = self.interior
        dd = np.broadcast_to(dd, om.shape[:-2] + self.K.shape)
        if not i.size:
            return dd[..., b[:, None], b].copy()
        d = self.dynamic_stiffness(om[..., 0, 0])
        x = self._interior_solve(d)
        xbar = np.linalg.solve(np.swapaxes(d[..., i[:, None], i], -1, -2),
                               np.swapaxes(d[..., b[:, None], i], -1, -2)).swapaxes(-1, -2)
        return (dd[..., b[:, None], b] - dd[..., b[:, None], i] @ x
                - xbar @ dd[..., i[:, None], b] + xbar @ (dd[..., i[:, None], i] @ x))

    def _interior_solve(self, d: NDArray[np.complex128]) -> NDArray[np.complex128]:
        """``X = D_ii⁻¹ D_ib`` (in double) from the dynamic stiffness ``d`` on all DOFs."""
        b, i = np.r_[self.left, self.right], self.interior
        return np.linalg.solve(d[..., i[:, None], i], d[..., i[:, None], b])

    def bytes_per_frequency(self) -> int:
        """Working memory of one frequency of the wave split, in bytes (an estimate).

        Ten complex ``2n × 2n`` matrices for the pencil and its eigenvectors, and three
        complex ``N × N`` ones for the dynamic stiffness and its condensation when the cell
        has interior DOFs (``N`` all DOFs); for a small symmetric cell, whose eigenpairs
        take a Newton step each, eight ``2n × (2n + 1)²`` bordered systems more (1.4 GB
        for 2000 frequencies at 8 DOFs per face in one chunk without them).  Measured peaks,
        the interpreter included: 286 MB
        at 500 DOFs per face with 500 interior (1.07 of this), 3.4 GB at 2000 with 2000
        (0.79).

        Returns
        -------
        int
            Bytes.
        """
        m = 2 * self.n
        size = self.K.shape[0]
        newton = 8 * m * (m + 1) ** 2 if self.small else 0
        return 16 * (10 * m * m + newton + (3 * size * size if self.interior.size else 0))

    def transfer_matrix(self, omega: ArrayLike) -> NDArray[np.complex128]:
        """Cell transfer matrix ``T`` (eq. 3) from the condensed impedance.

        Parameters
        ----------
        omega : array_like
            Angular frequencies in rad/s, any shape, ``ω ≥ 0``.

        Returns
        -------
        ndarray, shape (*omega.shape, 2n, 2n)
            ``[q; f]_{i+1} = T [q; f]_i``.
        """
        return transfer_from_impedance(self.impedance(omega))

    def save_npz(self, path: str | Path) -> None:
        """Write the cell to an ``.npz`` file readable by :meth:`from_npz`.

        Parameters
        ----------
        path : str or Path
            Target file.

        Examples
        --------
        >>> import numpy as np, tempfile, os
        >>> import wavenb as wn
        >>> cell = wn.FECell(np.array([[2.0, -2.0], [-2.0, 2.0]]), np.eye(2), [0], [1])
        >>> path = os.path.join(tempfile.mkdtemp(), "c.npz")
        >>> cell.save_npz(path)
        >>> bool(np.array_equal(wn.FECell.from_npz(path).K, cell.K))
        True
        """
        arrays = {"K": self.K, "M": self.M, "left": self.left, "right": self.right}
        if self.C is not None:
            arrays["C"] = self.C
        if self.support is not None:
            arrays["support"] = self.support
        np.savez(Path(path), **arrays)


def beam_cell(span: BeamParameters, elements: int = 1,
              support: SupportParameters | None = None) -> FECell:
    """The beam span as an :class:`FECell`: ``elements`` Hermite elements (eqs. 28–29).

    The element matrices come from the generated code (:mod:`wavenb.model._generated`);
    the span's nodes ``0 … m`` carry ``[y, θ]``, node 0 is the left face, node ``m`` the
    right one and the ``m − 1`` nodes between them are condensed.  ``support`` puts the
    springs ``diag(k1, k2)`` at every interior junction of a chain.

    Parameters
    ----------
    span : BeamParameters
        Material and length of the whole span, which the elements share equally.
    elements : int, optional
        Elements per span ``m ≥ 1`` (default 1, the paper's element).
    support : SupportParameters, optional
        Springs at the junctions; default none.

    Returns
    -------
    FECell
        Two DOFs per face, ``2(m + 1)`` in all, with :attr:`FECell.beam` set to ``span``.

    Raises
    ------
    ValueError
        If ``span`` or ``support`` has the wrong type, or ``elements`` is not a positive
        integer.

    Examples
    --------
    A span of three elements is the product of the three elements' transfer matrices:

    >>> import numpy as np
    >>> import wavenb as wn
    >>> span = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4, eps=1e-7)
    >>> cell = wn.beam_cell(span, elements=3)
    >>> cell.n, cell.elements, cell.interior.tolist()
    (2, 3, [2, 3, 4, 5])
    >>> omega = 2 * np.pi * np.array([10.0, 500.0])
    >>> element = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4 / 3, eps=1e-7)
    >>> T3 = np.linalg.matrix_power(wn.transfer_matrix(omega, element), 3)
    >>> bool(np.allclose(cell.transfer_matrix(omega), T3, rtol=1e-8, atol=1e-8 * abs(T3).max()))
    True
    """
    check_instance("span", span, BeamParameters)
    m = check_positive_int("elements", elements)
    element = _sub_element(span, m)
    K = assemble_chain(stiffness_matrix(element), m, clamp_end=False)
    M = assemble_chain(mass_matrix(element).astype(complex), m, clamp_end=False)
    springs = None
    if support is not None:
        check_instance("support", support, SupportParameters)
        springs = np.diag([support.k1, support.k2]).astype(complex)
    return FECell(K, M, [0, 1], [2 * m, 2 * m + 1], support=springs, beam=span)
