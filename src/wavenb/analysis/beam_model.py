"""The finite-element multispan beam as a state-space model (beyond the paper).

The paper stops at frequency responses and leaves closed-loop stability open (end of
section 3).  A time-domain, finite-dimensional model is needed both for an eigenvalue proof of
stability and for time simulation.  It is built from the global FE matrices of
:func:`wavenb.model.fe_matrices` (eqs. 28–30 assembled, node ``N`` clamped):

* Hysteretic damping ``K_e (1 + jε)`` is not causal (its impulse response starts before the
  impulse), so it has no state-space realisation.  :func:`viscous_damping` returns a causal
  substitute: stiffness-proportional ``C = (ε/ω_ref) K_e``, which reproduces the hysteretic
  dissipative force exactly at ``ω = ω_ref`` (``jω C = jε K_e`` there), or Rayleigh
  ``C = a M + b K_e`` matched to the modal loss ``ε/2`` at two frequencies.
* :func:`beam_state_space` realises ``(s² M + s C + K) q = e_0 u`` with ``x = [q, q̇]``
  (python-control is imported only when it is called).
* :func:`mechanical_energy` and :func:`displacement_field` post-process simulations.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._optional import needs
from .._validation import check_positive
from ..model.element import shape_functions
from ..model.global_fe import FEMatrices, Meshed

__all__ = ["viscous_damping", "undamped_frequencies", "receptance", "beam_state_space",
           "mechanical_energy", "displacement_field"]


def viscous_damping(fe: FEMatrices, omega_ref: float | tuple[float, float],
                    kind: Literal["stiffness", "rayleigh"] = "stiffness"
                    ) -> NDArray[np.float64]:
    """Causal viscous substitute for the hysteretic damping ``jε K_e`` (eq. 29).

    Parameters
    ----------
    fe : FEMatrices
        From :func:`wavenb.model.fe_matrices`.
    omega_ref : float or (float, float)
        ``kind="stiffness"``: the frequency (rad/s) where ``jω C = jε K_e`` holds exactly, so a
        mode at ``ω_r`` gets ``ζ_r ≈ ε ω_r / (2 ω_ref)`` instead of the hysteretic ``ε/2``.
        ``kind="rayleigh"``: two frequencies ``(ω_1, ω_2)`` where ``ζ = ε/2`` exactly.
    kind : {"stiffness", "rayleigh"}
        ``C = (ε/ω_ref) K_e`` or ``C = a M + b K_e`` with ``a = ε ω_1 ω_2/(ω_1+ω_2)``,
        ``b = ε/(ω_1+ω_2)``.

    Returns
    -------
    ndarray, (2N, 2N)
        Symmetric positive semi-definite ``C``.

    Raises
    ------
    ValueError
        An unknown ``kind`` or bad reference frequencies, naming the parameter.

    Examples
    --------
    At ``ω_ref`` the viscous force equals the hysteretic one, and the damped model's end
    receptance agrees with the hysteretic FE receptance:

    >>> import wavenb as wn
    >>> from wavenb import paper
    >>> from wavenb.analysis import undamped_frequencies, viscous_damping
    >>> fe = wn.fe_matrices(paper.beam())
    >>> C = viscous_damping(fe, undamped_frequencies(fe)[0])
    >>> w1 = undamped_frequencies(fe)[0]
    >>> np.allclose(1j * w1 * C, 1j * fe.eps * fe.element_stiffness, rtol=1e-12, atol=0)
    True
    >>> from wavenb.analysis import receptance
    >>> omega = 2 * np.pi * np.array([1.0, 10.0, 100.0])
    >>> h = receptance(fe, C, 1j * omega)
    >>> h_hysteretic = wn.fe_receptance(paper.beam(), omega)
    >>> bool(np.all(np.abs(h / h_hysteretic - 1) < 1e-4))
    True
    """
    if kind == "stiffness":
        w = check_positive("omega_ref", omega_ref)  # type: ignore[arg-type]
        return (fe.eps / w) * fe.element_stiffness
    if kind == "rayleigh":
        w1, w2 = (float(w) for w in omega_ref)  # type: ignore[union-attr]
        if not (0 < w1 < w2 and np.isfinite(w2)):
            raise ValueError(f"need 0 < omega_1 < omega_2, got {omega_ref!r}")
        a = fe.eps * w1 * w2 / (w1 + w2)
        b = fe.eps / (w1 + w2)
        return a * fe.mass + b * fe.element_stiffness
    raise ValueError(f"kind must be 'stiffness' or 'rayleigh', got {kind!r}")


def undamped_frequencies(fe: FEMatrices) -> NDArray[np.float64]:
    """Undamped natural frequencies ``ω_r`` (rad/s) of ``K φ = ω² M φ``, ascending.

    Parameters
    ----------
    fe : FEMatrices
        Mass and stiffness of the FE model (eqs. 28–30 assembled).

    Returns
    -------
    ndarray, shape (2N,)
        ``ω_r`` [rad/s].

    Examples
    --------
    >>> import wavenb as wn
    >>> from wavenb import paper
    >>> from wavenb.analysis import undamped_frequencies
    >>> w = undamped_frequencies(wn.fe_matrices(paper.beam()))
    >>> print(np.round(w[:3] / (2 * np.pi), 3))  # Hz
    [10.19  35.527 93.9  ]
    """
    from scipy.linalg import eigh

    return np.sqrt(eigh(fe.stiffness, fe.mass, eigvals_only=True))


def receptance(fe: FEMatrices, damping: NDArray[np.float64], s: ArrayLike,
               node: int = 0) -> NDArray[np.complex128]:
    """``y_node/f_0`` of the viscously damped FE model at complex ``s`` (batched solve).

    ``(s² M + s C + K) q = e_0``; this is the open-loop plant ``H(s)`` of the stability
    analysis, evaluated directly (no state-space realisation involved), and it may be
    evaluated off the imaginary axis.

    Parameters
    ----------
    fe : FEMatrices
        Mass and stiffness.
    damping : ndarray, shape (2N, 2N)
        Viscous damping matrix ``C`` (:func:`viscous_damping`).
    s : array_like
        Laplace variable [rad/s], any shape.
    node : int
        Node whose displacement is returned (default 0, the driven free end).

    Returns
    -------
    ndarray
        Complex receptance [m/N], the shape of ``s``.

    Examples
    --------
    >>> import wavenb as wn
    >>> from wavenb import paper
    >>> from wavenb.analysis import undamped_frequencies, viscous_damping
    >>> fe = wn.fe_matrices(paper.beam())
    >>> C = viscous_damping(fe, undamped_frequencies(fe)[0])
    >>> from wavenb.analysis import receptance
    >>> h0 = receptance(fe, C, np.array([0.0]))[0]  # static: the flexibility at the tip
    >>> print(f"{h0.real:.4e} m/N")
    2.9528e-06 m/N
    >>> bool(np.isclose(h0, np.linalg.inv(fe.stiffness)[0, 0], rtol=1e-12, atol=0))
    True
    """
    s = np.asarray(s, dtype=complex)
    z = (s**2)[..., None, None] * fe.mass + s[..., None, None] * damping + fe.stiffness
    rhs = np.zeros(s.shape + (fe.n_dofs, 1), dtype=complex)
    rhs[..., 0, 0] = 1.0
    return np.linalg.solve(z, rhs)[..., 2 * int(node), 0]


def beam_state_space(fe: FEMatrices, damping: NDArray[np.float64],
                     full_output: bool = False):
    """State-space realisation of ``(s² M + s C + K) q = e_0 u``, ``x = [q, q̇]``.

    The FE beam of eqs. (28)–(30) as a causal, finite-dimensional plant for eigenvalue checks
    of stability and time simulation (beyond the paper; imports python-control).

    Parameters
    ----------
    fe : FEMatrices
        Mass and stiffness.
    damping : ndarray
        A causal viscous damping matrix (:func:`viscous_damping`; zeros for none).
    full_output : bool
        ``False``: one output ``y_0`` (the displacement sensor).  ``True``: outputs are all
        states, ``[y_0, θ_0, …, ẏ_0, θ̇_0, …]`` (first output still ``y_0``).

    Returns
    -------
    control.StateSpace
        Input ``u`` (force at node 0 along ``+y``), strictly proper, ``4N`` states.

    Examples
    --------
    >>> import wavenb as wn
    >>> from wavenb import paper
    >>> from wavenb.analysis import undamped_frequencies, viscous_damping
    >>> fe = wn.fe_matrices(paper.beam())
    >>> C = viscous_damping(fe, undamped_frequencies(fe)[0])
    >>> from wavenb.analysis import beam_state_space, receptance
    >>> from wavenb.control import statespace as ss
    >>> sys = beam_state_space(fe, C)
    >>> sys.nstates, sys.input_labels, sys.output_labels
    (40, ['u'], ['y0'])
    >>> omega = 2 * np.pi * np.array([1.0, 10.0, 100.0])
    >>> H = ss.frequency_response(sys, omega)[:, 0, 0]
    >>> bool(np.allclose(H, receptance(fe, C, 1j * omega), rtol=1e-8, atol=0))
    True
    """
    with needs("the state-space beam", "python-control", "control"):
        import control

    n = fe.n_dofs
    minv = np.linalg.inv(fe.mass)
    a = np.block([[np.zeros((n, n)), np.eye(n)], [-minv @ fe.stiffness, -minv @ damping]])
    b = np.zeros((2 * n, 1))
    b[n:, 0] = minv[:, 0]
    names = [f"{c}{i // 2}" for i in range(n) for c in (("y", "theta")[i % 2],)]
    states = names + [f"d{x}" for x in names]
    if full_output:
        c = np.eye(2 * n)
        outputs = states
    else:
        c = np.zeros((1, 2 * n))
        c[0, 0] = 1.0
        outputs = ["y0"]
    d = np.zeros((c.shape[0], 1))
    return control.ss(a, b, c, d, inputs=["u"], outputs=outputs, states=states,
                      name="beam")


def mechanical_energy(fe: FEMatrices, q: ArrayLike, v: ArrayLike) -> NDArray[np.float64]:
    """``½ vᵀ M v + ½ qᵀ K q`` for rows of ``q``, ``v`` (shape ``(..., 2N)``).

    Kinetic plus strain energy (supports included) of the FE beam, e.g. along a simulated
    response.

    Parameters
    ----------
    fe : FEMatrices
        Mass and stiffness.
    q : array_like, shape (..., 2N)
        Nodal displacements ``[y_0, θ_0, …]`` [m, rad].
    v : array_like, shape (..., 2N)
        Nodal velocities [m/s, rad/s].

    Returns
    -------
    ndarray, shape (...)
        Energy [J].

    Examples
    --------
    The static deflection under a unit tip force stores ``½ f y_0`` (Clapeyron):

    >>> import wavenb as wn
    >>> from wavenb import paper
    >>> from wavenb.analysis import mechanical_energy
    >>> fe = wn.fe_matrices(paper.beam())
    >>> q = np.linalg.solve(fe.stiffness, np.eye(fe.n_dofs)[0])
    >>> print(f"{mechanical_energy(fe, q, np.zeros_like(q)) / (0.5 * q[0]):.12f}")
    1.000000000000
    """
    q = np.asarray(q, dtype=float)
    v = np.asarray(v, dtype=float)
    return 0.5 * np.einsum("...i,ij,...j->...", v, fe.mass, v) + \
        0.5 * np.einsum("...i,ij,...j->...", q, fe.stiffness, q)


def displacement_field(structure: Meshed, q: ArrayLike, points_per_element: int = 8
                       ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Deflection along the beam from nodal dofs by the Hermite shape functions.

    The element's cubic interpolation (the shape functions behind eqs. 28–29).

    Parameters
    ----------
    structure : MultiSpanBeam
        Geometry (node ``N`` clamped).
    q : array_like, (..., 2N)
        Free dofs ``[y_0, θ_0, …]`` (e.g. one row per time step).
    points_per_element : int
        Evaluation points per element (the right node is added once at the end).

    Returns
    -------
    x : ndarray, (N·p + 1,)
        Positions from the free end (m).
    y : ndarray, (..., N·p + 1)
        Deflection.

    Examples
    --------
    >>> import wavenb as wn
    >>> from wavenb import paper
    >>> from wavenb.analysis import displacement_field
    >>> beam = paper.beam()
    >>> fe = wn.fe_matrices(beam)
    >>> q = np.linalg.solve(fe.stiffness, np.eye(fe.n_dofs)[0])  # unit tip force
    >>> x, y = displacement_field(beam, q, points_per_element=4)
    >>> x.shape, float(x[-1]), bool(y[0] == q[0]), float(y[-1])  # y = 0 at the clamp
    ((41,), 4.0, True, 0.0)
    """
    q = np.asarray(q, dtype=float)
    n, length = structure.n_spans, structure.beam.length
    full = np.concatenate([q, np.zeros(q.shape[:-1] + (2,))], axis=-1)  # clamped node N
    xi = np.linspace(0.0, 1.0, points_per_element, endpoint=False)
    shape = shape_functions(xi)  # (4, p), from the generated code
    scale = np.array([1.0, length, 1.0, length])[:, None]  # rotations scaled by l
    nmat = shape * scale
    pieces = [full[..., 2 * e: 2 * e + 4] @ nmat for e in range(n)]
    y = np.concatenate(pieces + [full[..., 2 * n: 2 * n + 1]], axis=-1)
    x = np.concatenate([(e + xi) * length for e in range(n)] + [np.array([n * length])])
    return x, y
