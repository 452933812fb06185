"""Sympy derivation of the frequency-independent closed loop and its optimal gains (eq. 39).

The closed forms here are checked against the numeric design of
:func:`wavenb.control.analytic_design`; sympy is needed only to run this module.
"""

from __future__ import annotations

from typing import Any

import sympy as sp

__all__ = ["symbolic_closed_loop"]


def symbolic_closed_loop() -> dict[str, Any]:
    """Sympy derivation of the frequency-independent closed loop and its optimal gains.

    Symbols: ``s``, gain ``g``, power-law coefficients ``v`` (``V₁ = v s^{−3/2}``), ``γ``
    (``G = γ s^{−3/2}``), ``J = [j1, j2]``, ``S̃ = [[s11, s12], [0, s22]]`` (``V₂``, ``S̃₂₁``
    dropped as in eq. 37).

    Returns
    -------
    dict
        ``"symbols"``; ``"D"`` (2×2 ``S̃_cl`` from eq. 26 with ``W1 = I``, ``W2 = 0``);
        ``"D_s_free"`` (``True`` if ``∂D/∂s = 0``); ``"mu"`` (``g/(1 − γ g)``);
        ``"gain_cancel_s11"``, ``"gain_frobenius"``, ``"gain_propagating"`` (closed forms of
        ``g``); ``"beam"`` (these for ``s11 = 1, s12 = 2, s22 = −1, j1 = j2 = 4, γ = 2v``);
        ``"r11"`` (the propagating reflection), ``"sigma_lower_bound"`` (``|s22|``).
    """
    s = sp.symbols("s", positive=True)
    g = sp.symbols("g", real=True)
    v, gam = sp.symbols("v gamma", positive=True)
    j1, j2, s11, s12, s22 = sp.symbols("j1 j2 s11 s12 s22", real=True)
    a = sp.Rational(3, 2)
    S = sp.Matrix([[s11, s12], [0, s22]])
    V = sp.Matrix([v * s**-a, 0])
    J = sp.Matrix([[j1, j2]])
    G = gam * s**-a
    P = g * s**a
    D = sp.simplify(S + V * P * (1 - G * P) ** -1 * J)  # eq. (26), W1 = I, W2 = 0, P restored
    s_free = all(sp.simplify(sp.diff(e, s)) == 0 for e in D)
    mu = sp.symbols("mu", real=True)
    D_mu = S + mu * sp.Matrix([v, 0]) * J
    g_of_mu = sp.solve(sp.Eq(mu, g / (1 - gam * g)), g)[0]
    mu_cancel = sp.solve(D_mu[0, 0], mu)[0]
    frob = sum(e**2 for e in D_mu)
    mu_frob = sp.solve(sp.diff(frob, mu), mu)[0]
    Q = sp.Matrix([[1, sp.I], [1, -sp.I]])
    r = sp.simplify(Q * D_mu * Q.inv())
    r11 = sp.expand(r[0, 0])
    power = sp.expand(r11 * sp.conjugate(r11))
    mu_prop = sp.solve(sp.diff(power, mu), mu)[0]
    out = {
        "symbols": {"s": s, "g": g, "v": v, "gamma": gam, "j1": j1, "j2": j2,
                    "s11": s11, "s12": s12, "s22": s22, "mu": mu},
        "D": D,
        "D_s_free": bool(s_free),
        "mu": g / (1 - gam * g),
        "g_of_mu": g_of_mu,
        "gain_cancel_s11": sp.simplify(g_of_mu.subs(mu, mu_cancel)),
        "gain_frobenius": sp.simplify(g_of_mu.subs(mu, mu_frob)),
        "gain_propagating": sp.simplify(g_of_mu.subs(mu, mu_prop)),
        "r11": r11,
        "sigma_lower_bound": sp.Abs(s22),
    }
    beam = {s11: 1, s12: 2, s22: -1, j1: 4, j2: 4, gam: 2 * v}
    out["beam"] = {k: sp.simplify(out[k].subs(beam))
                   for k in ("gain_cancel_s11", "gain_frobenius", "gain_propagating")}
    out["beam"]["D"] = sp.simplify(D.subs(beam))
    out["beam"]["D_at_g_infinity"] = D.subs(beam).applyfunc(lambda e: sp.limit(e, g, -sp.oo))
    return out
