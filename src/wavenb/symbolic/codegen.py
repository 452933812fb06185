"""Write the closed-form numeric element from the symbolic derivation (``make generate``).

The sympy derivation of :mod:`wavenb.symbolic.derivation` is the single source of truth for
every matrix of one beam element and one support.  This module prints those expressions as
plain NumPy code into :mod:`wavenb.model._generated`, which the package ships and imports, so
that no process needs sympy to evaluate the model.  A test regenerates the module and requires
it to be byte-identical to the committed file.

Run ``python -m wavenb.symbolic.codegen`` (or ``make generate``) after changing the derivation.
"""

from __future__ import annotations

import sys
from pathlib import Path

import sympy as sp
from sympy.printing.numpy import NumPyPrinter

from . import derivation as d
from . import frame as fr

__all__ = ["TARGET", "generated_source", "main"]

TARGET = Path(__file__).resolve().parents[1] / "model" / "_generated.py"
"""The generated module, ``src/wavenb/model/_generated.py``."""

_HEADER = '''"""Closed-form numeric element, support and shape functions (GENERATED — do not edit).

Written by :mod:`wavenb.symbolic.codegen` from the sympy derivation in
:mod:`wavenb.symbolic.derivation`; regenerate with ``make generate``.  A test checks that this
file is byte-identical to a fresh generation.  Every function is batched: its arguments are
NumPy arrays (or scalars) that broadcast together, and a matrix result has shape
``(*broadcast_shape, rows, cols)``.

State ordering ``[y, θ, V, M]``; dimensionless forms as described in
:mod:`wavenb.symbolic.derivation` (``M = ρA l D M̂ D``, ``K = EI(1 + jε)/l³ D K̂ D``,
``T = S T̂(μ) S⁻¹``).
"""

import numpy as np

__all__ = [
    "dimensionless_mass_matrix",
    "dimensionless_stiffness_matrix",
    "mass_matrix",
    "stiffness_matrix",
    "dimensionless_transfer_entries",
    "element_split_quadratics",
    "element_split_eigenvectors",
    "support_transfer_matrix",
    "transfer_from_impedance",
    "shape_functions",
    "frame_stiffness_matrix",
    "frame_mass_matrix",
]
'''


class _Printer(NumPyPrinter):
    """NumPy printer with ``np.`` as the module prefix."""

    def __init__(self) -> None:
        super().__init__({"fully_qualified_modules": False, "inline": True})
        self.module_imports.clear()

    def _module_format(self, fqn: str, register: bool = True) -> str:
        return "np." + fqn.split(".")[-1] if fqn.startswith("numpy") else fqn


def _matrix_function(name: str, matrix: sp.Matrix, args: list[sp.Symbol], doc: str,
                     dtype: str = "complex", as_entries: bool = False) -> str:
    """Source of ``def name(*args)`` returning ``matrix`` batched over its arguments: shape
    ``(*batch, rows, cols)``, or with ``as_entries`` its entries as nested lists (rows of
    arrays of the batch shape; equal entries may be one object)."""
    printer = _Printer()
    rows, cols = matrix.shape
    entries = list(matrix)
    subs, reduced = sp.cse(entries, symbols=sp.numbered_symbols("_x"), order="canonical")
    arg_names = [str(a) for a in args]
    lines = [f"def {name}({', '.join(arg_names)}):", f'    """{doc}"""']
    for a in arg_names:
        lines.append(f"    {a} = np.asarray({a})")
    shape = (f"np.broadcast_shapes({', '.join(f'np.shape({a})' for a in arg_names)})"
             if arg_names else "()")
    if not as_entries:
        lines.append(f"    out = np.zeros({shape} + ({rows}, {cols}), dtype={dtype})")
    for sym, expr in subs:
        lines.append(f"    {sym} = {printer.doprint(expr)}")
    if as_entries:
        zero = f"np.zeros({shape}, dtype={dtype})"
        text = [printer.doprint(e) if e != 0 else zero for e in reduced]
        lines.append("    return [")
        for i in range(rows):
            lines.append(f"        [{', '.join(text[i * cols:(i + 1) * cols])}],")
        lines.append("    ]")
        return "\n".join(lines)
    for k, expr in enumerate(reduced):
        if expr != 0:
            i, j = divmod(k, cols)
            lines.append(f"    out[..., {i}, {j}] = {printer.doprint(expr)}")
    lines.append("    return out")
    return "\n".join(lines)


def _vector_function(name: str, exprs: list[sp.Expr], arg: sp.Symbol, doc: str) -> str:
    """Source of ``def name(arg)`` returning the stacked ``exprs``, shape ``(len, *arg.shape)``."""
    printer = _Printer()
    lines = [f"def {name}({arg}):", f'    """{doc}"""',
             f"    {arg} = np.asarray({arg}, dtype=float)",
             f"    out = np.zeros(({len(exprs)},) + {arg}.shape)"]
    for k, expr in enumerate(exprs):
        lines.append(f"    out[{k}] = {printer.doprint(sp.expand(expr))}")
    lines.append("    return out")
    return "\n".join(lines)


def _scalars_function(name: str, exprs: dict[str, sp.Expr], arg: sp.Symbol, doc: str) -> str:
    """Source of ``def name(arg)`` returning the tuple of ``exprs`` (plain arithmetic, so
    ``arg`` may be an array or a sympy symbol)."""
    printer = _Printer()
    lines = [f"def {name}({arg}):", f'    """{doc}"""', "    return ("]
    for key, expr in exprs.items():
        lines.append(f"        {printer.doprint(expr)},  # {key}")
    lines.append("    )")
    return "\n".join(lines)


def _flat(exprs: dict) -> dict[str, sp.Expr]:
    """``exprs`` with each pair ``(c0, c1)`` as two entries, ``name[0]`` and ``name[1]``."""
    out = {}
    for key, value in exprs.items():
        for k, v in enumerate(value) if isinstance(value, tuple) else [(None, value)]:
            out[key if k is None else f"{key}[{k}]"] = v
    return out


def generated_source() -> str:
    """The text of :mod:`wavenb.model._generated`, as the derivation gives it now."""
    z_names = [[f"z{min(i, j)}{max(i, j)}" for j in range(4)] for i in range(4)]
    z_syms = {n: sp.Symbol(n) for row in z_names for n in row}
    z = sp.Matrix(4, 4, lambda i, j: z_syms[z_names[i][j]])
    z_args = [z_syms[f"z{i}{j}"] for i in range(4) for j in range(i, 4)]
    parts = [
        _matrix_function("dimensionless_mass_matrix", d.dimensionless_mass_matrix(), [],
                         "``M̂ = ∫₀¹ N Nᵀ dξ`` (eq. 28 without ``ρA l`` and ``D``), (4, 4).",
                         "float"),
        _matrix_function("dimensionless_stiffness_matrix", d.dimensionless_stiffness_matrix(),
                         [], "``K̂ = ∫₀¹ N'' N''ᵀ dξ`` (eq. 29 without ``EI'/l³`` and ``D``), "
                         "(4, 4).", "float"),
        _matrix_function("mass_matrix", d.mass_matrix(), [d.l, d.rhoA],
                         "Consistent mass matrix of one element, eq. (28), (..., 4, 4).",
                         "float"),
        _matrix_function("stiffness_matrix", d.stiffness_matrix(), [d.l, d.EI, d.eps],
                         "Hysteretic stiffness ``K (1 + jε)`` of one element, eq. (29), "
                         "(..., 4, 4)."),
        # T̂ once, as rows of entries (the closed-form split reads them so; the (..., 4, 4)
        # array of wavenb.model.element.dimensionless_transfer_matrix is stacked from them)
        _matrix_function("dimensionless_transfer_entries", d.dimensionless_transfer_matrix(),
                         [d.mu], "``T̂(μ)`` as rows of entries: ``out[i][j]`` of the shape "
                         "of ``μ`` (eqs. 3–4).", as_entries=True),
        _scalars_function("element_split_quadratics", d.element_split_quadratics(), d.m_split,
                          "``(a, tau_b, tau_c, rho_b, rho_c)`` of the element's dispersion "
                          "relation ``a τ² − tau_b τ − tau_c = 0 = a ρ² − rho_b ρ + rho_c`` in "
                          "``m = μ/420`` (:func:`wavenb.symbolic.derivation."
                          "element_split_quadratics`)."),
        _scalars_function("element_split_eigenvectors", _flat(d.element_split_eigenvectors()),
                          d.m_split,
                          "``(d0, d1, e0, e1, theta, shear, q, moment_tau, moment_rho)`` of the "
                          "split's eigenvectors in ``m = μ/420`` (:func:`wavenb.symbolic."
                          "derivation.element_split_eigenvectors`)."),
        _matrix_function("support_transfer_matrix", d.support_transfer_matrix(), [d.k1, d.k2],
                         "Transfer matrix across an elastic support, eq. (30) in the "
                         "ordering ``[y, θ, V, M]``, (..., 4, 4).", "float"),
        _matrix_function("transfer_from_impedance", d.transfer_matrix_from_impedance(z), z_args,
                         "``T`` of eq. (3) from a symmetric 4×4 impedance ``Z`` (eq. 1), given "
                         "by its upper triangle ``z00, z01, …, z33``, (..., 4, 4)."),
        _vector_function("shape_functions", list(d.hermite_shape_functions(dimensionless=True)),
                         d.xi, "Dimensionless Hermite shape functions at ``ξ = x/l``, "
                         "shape ``(4, *xi.shape)`` (rotations scaled by ``l``)."),
        _matrix_function("frame_stiffness_matrix", fr.global_stiffness_matrix(),
                         [d.l, fr.EA, d.EI, d.eps, fr.c, fr.s],
                         "Stiffness of a planar frame element (rod + bending, ``(1 + jε)``) in "
                         "global axes ``[X, Y, θ]`` per node, direction cosines ``c, s``, "
                         "(..., 6, 6)."),
        _matrix_function("frame_mass_matrix", fr.global_mass_matrix(),
                         [d.l, d.rhoA, fr.c, fr.s],
                         "Consistent mass of a planar frame element in global axes, "
                         "(..., 6, 6).", "float"),
    ]
    return _HEADER + "\n\n" + "\n\n\n".join(parts) + "\n"


def main(argv: list[str] | None = None) -> int:
    """Write :data:`TARGET` (or check it with ``--check``: exit 1 if it is stale)."""
    argv = sys.argv[1:] if argv is None else argv
    text = generated_source()
    if "--check" in argv:
        current = TARGET.read_text(encoding="utf-8") if TARGET.exists() else ""
        if current != text:
            print(f"{TARGET} is stale: run 'make generate'", file=sys.stderr)
            return 1
        return 0
    TARGET.write_text(text, encoding="utf-8")
    print(f"wrote {TARGET}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
