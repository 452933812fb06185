"""The workbook's figure functions: Figures 4–6 of the paper and the figures beyond it.

Each function returns a :class:`matplotlib.figure.Figure` built from arrays it is given;
saving is :func:`wavenb.plotting.save_figure`.
"""

from __future__ import annotations

from typing import Any

from matplotlib.figure import Figure
from matplotlib.ticker import NullLocator

from ..plotting import COARSE_GID, ROUNDOFF_GID, tight_layout, use_style

__all__: list[str] = []

# --------------------------------------------------------------------------------------
# Notebooks 05a and 05b: support scattering, Figure 5 and its fit (eqs. 32–38)
# --------------------------------------------------------------------------------------

_FIG5_LAYOUT = (("S11", "S12", "S21"), ("S22", "V1", "V2"), ("J1", "J2", "G"))
_FIG5_UNITS = {"S11": "", "S12": "", "S21": "", "S22": "", "V1": " [m/N]", "V2": " [m/N]",
               "J1": "", "J2": "", "G": " [m/N]"}


def plot_support_scattering(f_hz: Any, r: Any, t: Any, balance: Any | None = None,
                            title: str = "Propagating wave at one elastic support",
                            balance_bound: float = 1e-12) -> Figure:
    """``|r|`` and ``|t|`` of the propagating wave at one support (eq. 32) against frequency.

    The support's junction matrix ``R`` of eq. (32) scatters an incident propagating wave
    into a reflected (``r``) and a transmitted (``t``) one; without damping the power balance
    ``|r|² + |t|² = 1`` holds wherever a wave propagates, and its residual can be shown on a
    second panel.

    Parameters
    ----------
    f_hz : array_like
        Frequencies [Hz], shape ``(nf,)``.
    r, t : array_like
        Complex reflection and transmission coefficients (dimensionless, NaN where no wave
        propagates), shape ``(nf,)``.
    balance : array_like, optional
        ``| |r|² + |t|² − 1 |`` of the undamped support: a second panel shades where it is
        below ``balance_bound`` (it is round-off there, and the noise is not drawn) and marks
        any value above.
    balance_bound : float, optional
        The bound the balance is checked against (1e-12).
    title : str, optional
        Title of the first panel.

    Returns
    -------
    matplotlib.figure.Figure
        One panel, or two (magnitudes above the power balance) when ``balance`` is given.

    Examples
    --------
    >>> import numpy as np
    >>> import matplotlib.pyplot as plt
    >>> import wavenb.paper.figures as pfig
    >>> f = np.geomspace(1.0, 1e4, 30)
    >>> r, t = np.full(30, 0.6 + 0j), np.full(30, 0.8j)
    >>> fig = pfig.plot_support_scattering(f, r, t, balance=abs(abs(r)**2 + abs(t)**2 - 1))
    >>> len(fig.axes), fig.axes[-1].get_xlabel()
    (2, 'frequency [Hz]')
    >>> plt.close(fig)
    """
    import matplotlib.pyplot as plt
    import numpy as np

    use_style()
    n = 2 if balance is not None else 1
    fig, axes = plt.subplots(n, 1, figsize=(6.4, 2.6 * n + 0.6), sharex=True, squeeze=False)
    ax = axes[0, 0]
    ax.semilogx(f_hz, np.abs(r), label="|r| reflected")
    ax.semilogx(f_hz, np.abs(t), "--", label="|t| transmitted")
    ax.set_ylabel("magnitude")
    ax.set_ylim(-0.05, 1.05)
    ax.legend(loc="center right")
    ax.set_title(title)
    if balance is not None:
        bx = axes[1, 0]
        # The balance is round-off, which differs between CPUs: the panel shows the bound it
        # keeps (shaded where it holds), not the noise; a value above the bound is marked.
        b = np.asarray(balance, dtype=float)
        f_arr = np.asarray(f_hz, dtype=float)
        held = np.isfinite(b) & (b < balance_bound)
        bx.fill_between(f_arr, 1e-17, balance_bound, where=held, color="C0", alpha=0.3,
                        lw=0, label=f"below {balance_bound:.0e} (round-off, not drawn)")
        bx.axhline(balance_bound, color="k", lw=0.8, ls=":")
        over = np.isfinite(b) & ~held
        if over.any():
            bx.plot(f_arr[over], b[over], "x", color="C3", label="above the bound")
        bx.set_xscale("log")
        bx.set_yscale("log")
        bx.legend(loc="upper right")
        bx.set_ylabel("| |r|² + |t|² − 1 |  (ε = 0)")
        bx.set_ylim(1e-17, 1e-10)
    axes[-1, 0].set_xlabel("frequency [Hz]")
    tight_layout(fig)
    return fig


def _fig5_axes():
    import matplotlib.pyplot as plt

    use_style()
    fig, axes = plt.subplots(3, 3, figsize=(9.0, 7.2), sharex=True)
    return fig, axes


def plot_fig5(f_hz: Any, entries: dict[str, Any], model: dict[str, Any] | None = None,
              band_hz: tuple[float, float] | None = None,
              continuous: dict[str, Any] | None = None,
              stop_bands: Any = (), title: str | None = None) -> Figure:
    """Figure 5: magnitude of every entry of ``S0, V0, J, G`` (eqs. 33–36), log–log.

    A 3×3 grid in the order ``S11 S12 S21 / S22 V1 V2 / J1 J2 G``: the responses computed
    from the element, and optionally the fitted power laws ``c s^α`` of eqs. (37)–(38), the
    fit band and the continuous Euler–Bernoulli values.

    Parameters
    ----------
    f_hz : array_like
        Frequencies [Hz], shape ``(nf,)``.
    entries : dict of str to array_like
        Complex responses by name (``"S11"`` … ``"G"``), each of shape ``(nf,)``; ``V`` in
        [m/N], ``J`` dimensionless, ``G`` in [m/N].
    model : dict of str to PowerLaw, optional
        Fitted terms (eqs. 37–38) by name, called with ``s = 2πj f``; drawn dash-dotted.
    band_hz : tuple of float, optional
        Fit band ``(low, high)`` [Hz], shaded plainly (:data:`FIT_BAND_STYLE`).
    continuous : dict of str to array_like, optional
        Continuous Euler–Bernoulli values by name, drawn dashed in black on top of the
        element's curves (names left out are skipped, e.g. the entries that vanish
        analytically).
    stop_bands : sequence of (float, float), optional
        The element's stop bands [Hz], hatched (:data:`STOP_BAND_STYLE`).
    title : str, optional
        Figure title; by default the Figure 5 title.

    Returns
    -------
    matplotlib.figure.Figure
        Nine axes, titled by entry name and unit, with one legend for the figure.

    Examples
    --------
    The paper's printed model eqs. (37)–(38) (:func:`wavenb.paper.paper_model`), drawn as
    data and as the fit over one decade inside the fit band:

    >>> import numpy as np
    >>> import matplotlib.pyplot as plt
    >>> import wavenb.paper.figures as pfig
    >>> from wavenb import paper
    >>> f = np.geomspace(10.0, 100.0, 20)
    >>> laws = paper.paper_model().entries()
    >>> entries = {name: law(2j * np.pi * f) for name, law in laws.items()}
    >>> fig = pfig.plot_fig5(f, entries, model=laws, band_hz=(10.0, 50.0),
    ...                      stop_bands=[(60.0, 70.0)])
    >>> len(fig.axes), fig.axes[-1].get_title()
    (9, '|G| [m/N]')
    >>> plt.close(fig)
    """
    import numpy as np

    f = np.asarray(f_hz, dtype=float)
    s = 2j * np.pi * f
    fig, axes = _fig5_axes()
    for i, row in enumerate(_FIG5_LAYOUT):
        for j, name in enumerate(row):
            ax = axes[i, j]
            _shade_bands(ax, stop_bands)
            if band_hz is not None:
                ax.axvspan(band_hz[0], band_hz[1], zorder=0, label="fit band", **FIT_BAND_STYLE)
            # An entry without a continuous value vanishes analytically: computed by
            # cancellation, its points move with round-off (COARSE_GID, see figure_digest).
            vanishing = continuous is not None and name not in continuous
            ax.loglog(f, np.abs(entries[name]), color="C0", lw=2.0, label="FE element", zorder=2,
                      gid=COARSE_GID if vanishing else None)
            if model is not None:
                ax.loglog(f, np.abs(model[name](s)), "-.", color="C3", lw=1.0,
                          label="fit c s^α", zorder=3)
            if continuous is not None and name in continuous:
                ax.loglog(f, np.abs(continuous[name]), "--", color="k", lw=1.0,
                          label="Euler–Bernoulli", zorder=4)
            ax.set_title(f"|{name}|{_FIG5_UNITS[name]}")
            # no minor ticks on the magnitudes: eight a decade over the 3 to 14 decades of
            # these small panels are a grey smear (and half the cost of drawing the figure)
            ax.yaxis.set_minor_locator(NullLocator())
            if i == 2:
                ax.set_xlabel("frequency [Hz]")
    handles: dict[str, Any] = {}
    for ax in axes.flat:
        for h, lab in zip(*ax.get_legend_handles_labels(), strict=True):
            handles.setdefault(lab, h)
    fig.legend(list(handles.values()), list(handles), loc="lower center", ncol=len(handles),
               frameon=False)
    fig.suptitle(title or "Figure 5: free-end scattering and sensor relations (real-Jordan basis)")
    tight_layout(fig, rect=(0.0, 0.04, 1.0, 1.0))
    return fig


def plot_fig5_phase(f_hz: Any, entries: dict[str, Any], model: dict[str, Any] | None = None
                    ) -> Figure:
    """Phase [deg] of every entry of ``S0, V0, J, G``, with the fitted terms dashed.

    The companion of :func:`plot_fig5`: a power law ``c s^α`` has the constant phase
    ``απ/2`` (plus π for ``c < 0``), so the phase shows whether an entry of eqs. (33)–(36) is
    one.

    Parameters
    ----------
    f_hz : array_like
        Frequencies [Hz], shape ``(nf,)``.
    entries : dict of str to array_like
        Complex responses by name (``"S11"`` … ``"G"``), each of shape ``(nf,)``.
    model : dict of str to PowerLaw, optional
        Fitted terms (eqs. 37–38) by name, called with ``s = 2πj f``; drawn dashed.

    Returns
    -------
    matplotlib.figure.Figure
        Nine axes, titled ``arg <name> [deg]``.

    Examples
    --------
    >>> import numpy as np
    >>> import matplotlib.pyplot as plt
    >>> import wavenb.paper.figures as pfig
    >>> from wavenb import paper
    >>> f = np.geomspace(10.0, 100.0, 20)
    >>> laws = paper.paper_model().entries()
    >>> fig = pfig.plot_fig5_phase(f, {name: law(2j * np.pi * f) for name, law in laws.items()})
    >>> len(fig.axes), fig.axes[-1].get_title()
    (9, 'arg G [deg]')
    >>> plt.close(fig)
    """
    import numpy as np

    f = np.asarray(f_hz, dtype=float)
    s = 2j * np.pi * f
    fig, axes = _fig5_axes()
    for i, row in enumerate(_FIG5_LAYOUT):
        for j, name in enumerate(row):
            ax = axes[i, j]
            ax.semilogx(f, np.degrees(np.angle(entries[name])), label="FE element")
            if model is not None:
                ax.semilogx(f, np.degrees(np.angle(model[name](s))), "--", color="C3",
                            label="fit c s^α")
            ax.set_ylim(-185, 185)
            ax.set_yticks([-180, -90, 0, 90, 180])
            ax.set_title(f"arg {name} [deg]")
            if i == 2:
                ax.set_xlabel("frequency [Hz]")
    axes[0, 0].legend(loc="lower left")
    fig.suptitle("Phase of the free-end relations")
    tight_layout(fig)
    return fig


__all__ += ["plot_support_scattering", "plot_fig5", "plot_fig5_phase"]


# --------------------------------------------------------------------------------------
# Notebooks 02–04: Figure 4 (eqs. 5–8), analytic continuation (eq. 9), chains (eqs. 14–15)
# --------------------------------------------------------------------------------------


#: Shading of the element's stop bands (hatched, reddish) and of a fit band (plain, bluish):
#: two different things, never drawn alike.
STOP_BAND_STYLE = {"facecolor": "#f4d6d6", "edgecolor": "#c98c8c", "hatch": "//", "lw": 0.0}
FIT_BAND_STYLE = {"facecolor": "#dde8f4", "edgecolor": "none", "lw": 0.0}


def _shade_bands(ax: Any, bands: Any, label: str | None = "element stop band") -> None:
    for i, (lo, hi) in enumerate(bands):
        ax.axvspan(lo, hi, zorder=0, label=label if i == 0 else None, **STOP_BAND_STYLE)


def plot_fig4(f_hz: Any, lam1: Any, lam2: Any, lam1_c: Any, lam2_c: Any,
              stop_bands: Any = (), departure_hz: float | None = None,
              departure_label: str = "departure",
              limits: Any = ()) -> Figure:
    """Figure 4: modulus and phase of ``λ1`` (solid) and ``λ2`` (dashed) of one element.

    The right-going eigenvalues of the element's transfer matrix ``T`` (eqs. 7–8) against
    their continuous counterparts ``e^{−jkl}`` and ``e^{−kl}``, with the element's stop bands
    shaded and, optionally, the frequency where the two part.

    Parameters
    ----------
    f_hz : array_like
        Frequencies [Hz], shape ``(nf,)``.
    lam1, lam2 : array_like
        Right-going eigenvalues of the element's ``T`` (eq. 8), shape ``(nf,)``.
    lam1_c, lam2_c : array_like
        Continuous Euler–Bernoulli values ``e^{−jkl}`` and ``e^{−kl}``, shape ``(nf,)``.
    stop_bands : sequence of (float, float)
        Stop bands [Hz], shaded.
    departure_hz : float, optional
        Frequency [Hz] where the element stops resembling the continuous beam (vertical
        line).
    departure_label : str, optional
        Legend label of that line.
    limits : sequence of (float, str), optional
        Further vertical lines ``(frequency in Hz, legend text)``, e.g. the two 1 % accuracy
        limits of the element, each in its own line style.

    Returns
    -------
    matplotlib.figure.Figure
        Two axes: ``|λ|`` above, phase/π below.

    Examples
    --------
    >>> import numpy as np
    >>> import matplotlib.pyplot as plt
    >>> import wavenb as wn
    >>> import wavenb.paper.figures as pfig
    >>> from wavenb import paper, reference as cont
    >>> f = np.geomspace(1.0, 1e4, 40)
    >>> lam = wn.element_waves(2 * np.pi * f, paper.BEAM).right_eigenvalues
    >>> lam_c = cont.wave_eigenvalues(2 * np.pi * f, paper.BEAM.EI, paper.BEAM.rhoA,
    ...                               paper.BEAM.length)
    >>> fig = pfig.plot_fig4(f, lam[:, 0], lam[:, 1], *lam_c,
    ...                      stop_bands=wn.waves.stop_bands(paper.BEAM),
    ...                      limits=[(759.0, "a 1 % limit")])
    >>> [ax.get_ylabel() for ax in fig.axes]
    ['|λ|', 'phase / π']
    >>> plt.close(fig)
    """
    import matplotlib.pyplot as plt
    import numpy as np

    use_style()
    fig, (ax, bx) = plt.subplots(2, 1, figsize=(6.4, 6.6), sharex=True)
    for a in (ax, bx):
        _shade_bands(a, stop_bands)
        if departure_hz is not None:
            a.axvline(departure_hz, color="C3", lw=0.9, ls=":", label=departure_label)
        for k, (f_lim, text) in enumerate(limits):
            a.axvline(f_lim, color=("C3", "C2", "C4")[k % 3], lw=0.9,
                      ls=(":", "-.", "--")[k % 3], label=text)
    _ = ax.semilogx(f_hz, np.abs(lam1), "C0-", label="λ1 element")
    _ = ax.semilogx(f_hz, np.abs(lam2), "C0--", label="λ2 element")
    _ = ax.semilogx(f_hz, np.abs(lam1_c), "C1-", lw=0.8, label=r"$e^{-jkl}$ continuous")
    _ = ax.semilogx(f_hz, np.abs(lam2_c), "C1--", lw=0.8, label=r"$e^{-kl}$ continuous")
    ax.set_ylabel("|λ|")
    ax.set_ylim(-0.03, 1.05)
    # Below the panel, between the two: inside it the legend hid λ2 from about 100 to 500 Hz.
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.03), ncol=2, frameon=False)
    ax.set_title("Figure 4: right-going eigenvalues of one element's T")
    _ = bx.semilogx(f_hz, np.angle(lam1) / np.pi, "C0-", label="λ1 element")
    _ = bx.semilogx(f_hz, np.angle(lam1_c) / np.pi, "C1-", lw=0.8, label=r"$e^{-jkl}$ continuous")
    _ = bx.semilogx(f_hz, np.angle(lam2) / np.pi, "C0--", label="λ2 element (0)")
    bx.set_ylabel("phase / π")
    bx.set_xlabel("frequency [Hz]")
    bx.set_ylim(-1.05, 1.05)
    bx.legend(loc="upper left", fontsize=7)
    tight_layout(fig)
    return fig


def plot_dispersion_error(kl: Any, err_p: Any, err_e: Any, slope_ref: Any | None = None
                          ) -> Figure:
    """Relative wavenumber error of the element against ``kl``, log–log (O((kl)⁴)).

    The wavenumbers read from the element's eigenvalues (eq. 8), ``k_p`` from the phase of
    ``λ1`` and ``k_e`` from ``log λ2``, relative to the continuous ``k``.

    Parameters
    ----------
    kl : array_like
        Continuous ``kl`` (dimensionless), shape ``(n,)``.
    err_p : array_like
        Relative error ``k_p/k − 1`` of the propagating wave, shape ``(n,)``.
    err_e : array_like
        Relative error ``k_e/k − 1`` of the evanescent wave, shape ``(n,)``.
    slope_ref : array_like, optional
        A reference curve (e.g. ``(kl)⁴/2880``), drawn dotted.

    Returns
    -------
    matplotlib.figure.Figure
        One log–log axes.

    Examples
    --------
    >>> import numpy as np
    >>> import matplotlib.pyplot as plt
    >>> import wavenb.paper.figures as pfig
    >>> kl = np.geomspace(0.01, 1.0, 20)
    >>> fig = pfig.plot_dispersion_error(kl, kl**4 / 2880, -kl**4 / 2880, slope_ref=kl**4 / 2880)
    >>> ax = fig.axes[0]
    >>> ax.get_xscale(), ax.get_yscale(), len(ax.get_lines())
    ('log', 'log', 3)
    >>> plt.close(fig)
    """
    import matplotlib.pyplot as plt
    import numpy as np

    use_style()
    fig, ax = plt.subplots(figsize=(6.4, 3.6))
    _ = ax.loglog(kl, np.abs(err_p), label="propagating: |k_p/k − 1| (phase of λ1)")
    _ = ax.loglog(kl, np.abs(err_e), "--", label="evanescent: |k_e/k − 1| (log λ2)")
    if slope_ref is not None:
        _ = ax.loglog(kl, slope_ref, ":", color="0.4", label="(kl)⁴/2880")
    ax.set_xlabel("kl (continuous)")
    ax.set_ylabel("relative wavenumber error")
    ax.legend(loc="upper left")
    tight_layout(fig)
    return fig


def plot_continuation(s_paths: Any, lam1: Any, lam2: Any, lam1_c: Any | None = None,
                      labels: Any = ()) -> Figure:
    """Paths in the ``s`` plane and the continued ``λ1``, ``λ2`` in the ``λ`` plane (eq. 9).

    Following ``λ1(s)`` from ``s = jω`` to ``−jω`` at constant ``|s|`` shows where it ends:
    at ``conj λ2(jω)`` rather than ``conj λ1(jω)``, so ``λ1, λ2`` violate the reality
    condition eq. (9), the reason for the real-Jordan form of eqs. (10)–(11).

    Parameters
    ----------
    s_paths : array_like
        Paths in the ``s`` plane [rad/s], shape ``(npaths, m)`` (or ``(m,)`` for one).
    lam1, lam2 : array_like
        ``λ1``, ``λ2`` along the paths, same shape as ``s_paths``.
    lam1_c : array_like, optional
        The continuous ``λ1`` along the same paths, drawn dotted.
    labels : sequence of str
        Legend label of each path.

    Returns
    -------
    matplotlib.figure.Figure
        Two axes: the normalised paths ``s/ω`` and the eigenvalues in the ``λ`` plane.

    Examples
    --------
    The continuous beam's eigenvalues along a half circle through the right half plane:

    >>> import numpy as np
    >>> import matplotlib.pyplot as plt
    >>> import wavenb.paper.figures as pfig
    >>> from wavenb import reference as cont
    >>> s = 2 * np.pi * 100.0 * np.exp(1j * np.linspace(np.pi / 2, -np.pi / 2, 41))
    >>> lam1, lam2 = cont.real_jordan_eigenvalues(s, 1.0e4, 10.0, 0.5)
    >>> fig = pfig.plot_continuation(s, lam1, lam2, labels=["100 Hz"])
    >>> len(fig.axes), fig.axes[1].get_xlabel()
    (2, 'Re λ')
    >>> plt.close(fig)
    """
    import matplotlib.pyplot as plt
    import numpy as np

    use_style()
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(8.4, 4.0))
    s_paths = np.atleast_2d(s_paths)
    lam1, lam2 = np.atleast_2d(lam1), np.atleast_2d(lam2)
    for i, s in enumerate(s_paths):
        w = np.abs(s[0])
        lab = labels[i] if i < len(labels) else None
        _ = ax.plot(s.real / w, s.imag / w, color=f"C{i}", label=lab)
        _ = bx.plot(lam1[i].real, lam1[i].imag, color=f"C{i}", label=f"λ1: {lab}")
        _ = bx.plot(lam2[i].real, lam2[i].imag, "--", color=f"C{i}", label=f"λ2: {lab}")
        _ = bx.plot(lam1[i, 0].real, lam1[i, 0].imag, "o", color=f"C{i}", ms=4)
        _ = bx.plot(lam1[i, -1].real, lam1[i, -1].imag, "s", color=f"C{i}", ms=4)
        _ = bx.plot(lam2[i, 0].real, lam2[i, 0].imag, "o", color=f"C{i}", ms=4, mfc="none")
        if lam1_c is not None:
            lc = np.atleast_2d(lam1_c)[i]
            _ = bx.plot(lc.real, lc.imag, ":", color="k", lw=0.7)
    ax.set_xlabel("Re s / ω")
    ax.set_ylabel("Im s / ω")
    ax.set_aspect("equal")
    ax.set_title("path: s = jω → −jω, |s| = ω")
    ax.legend(loc="lower left", fontsize=7)
    t = np.linspace(0, 2 * np.pi, 200)
    _ = bx.plot(np.cos(t), np.sin(t), color="0.7", lw=0.6)
    bx.set_aspect("equal")
    bx.set_xlabel("Re λ")
    bx.set_ylabel("Im λ")
    bx.set_title("λ1 (solid) ends (■) where conj λ2(jω) is")
    bx.legend(loc="lower left", fontsize=6)
    tight_layout(fig)
    return fig


def plot_chain_error(f_hz: Any, n_cells: Any, err_product: Any, err_waves: Any,
                     boundary_n: Any | None = None, floor: float = 1e-10) -> Figure:
    """Relative error of the clamped–free chain receptance: ``Tⁿ`` vs eq. (15), vs global FE.

    ``err_product`` and ``err_waves`` have shape ``(len(n_cells), len(f_hz))``; non-finite
    or larger-than-one errors are drawn as 1. The plain product of transfer matrices (eq. 3)
    loses accuracy as ``|λ2|⁻ⁿ`` grows, the causal wave form of eqs. (14)–(15) does not.

    Parameters
    ----------
    f_hz : array_like
        Frequencies [Hz], shape ``(nf,)``.
    n_cells : array_like
        Numbers of cells, shape ``(nn,)``.
    err_product : array_like
        Relative error of the ``Tⁿ`` receptance, shape ``(nn, nf)``.
    err_waves : array_like
        Relative error of the eq. (15) receptance, shape ``(nn, nf)``.
    boundary_n : array_like, optional
        The ``n`` at which ``u |λ2|⁻ⁿ = 1e-6`` at each frequency, shape ``(nf,)``, drawn dashed.
    floor : float, optional
        Errors below this bound are drawn as one colour, "below the bound", instead of their
        noise: they are round-off, and below 1e-10 the global FE reference itself may lose
        digits (notebook 04), so the comparison says nothing there.

    Returns
    -------
    matplotlib.figure.Figure
        Two contour maps of ``log10`` of the errors, clipped below at ``floor``, and their
        colour bar.  Both maps are round-off errors, whose contours above the floor move
        visibly between CPUs: their contour sets carry the gid
        :data:`wavenb.plotting.ROUNDOFF_GID`, so that :func:`wavenb.plotting.figure_digest`
        covers the rest (axes, dashed boundary, colour bar, texts) but not them.

    Examples
    --------
    >>> import numpy as np
    >>> import matplotlib.pyplot as plt
    >>> import wavenb.paper.figures as pfig
    >>> f, n = np.geomspace(1.0, 1e4, 12), np.array([1, 2, 5, 10, 20])
    >>> err_product = 1e-16 * np.exp(n[:, None] * np.sqrt(f / 10.0))
    >>> fig = pfig.plot_chain_error(f, n, err_product, np.full((5, 12), 1e-15))
    >>> len(fig.axes), fig.axes[0].get_ylabel()
    (3, 'number of cells n')
    >>> plt.close(fig)
    """
    import matplotlib.pyplot as plt
    import numpy as np

    use_style()
    fig, axes = plt.subplots(1, 2, figsize=(9.0, 3.8), sharey=True)
    low = int(np.floor(np.log10(floor)))
    levels = np.arange(low, 1)
    for ax, err, title in zip(axes, (err_product, err_waves),
                              ("plain product Tⁿ", "causal wave form, eq. (15)"), strict=True):
        e = np.asarray(err, dtype=float)
        e = np.where(np.isfinite(e), np.clip(e, 10.0**low, 1.0), 1.0)
        cs = ax.contourf(f_hz, n_cells, np.log10(e), levels=levels, cmap="viridis")
        cs.set_gid(ROUNDOFF_GID)  # round-off errors: their contours move between CPUs
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("frequency [Hz]")
        ax.set_title(title)
        ax.grid(False)
        if boundary_n is not None:
            _ = ax.plot(f_hz, boundary_n, "w--", lw=1.0, label="u |λ2|⁻ⁿ = 1e-6")
            ax.set_ylim(min(n_cells), max(n_cells))
            ax.legend(loc="upper right")
    axes[0].set_ylabel("number of cells n")
    fig.colorbar(cs, ax=axes, label=f"log10 relative error vs global FE (below {floor:.0e}: "
                                    "round-off, one colour)")
    return fig


__all__ += ["plot_fig4", "plot_dispersion_error", "plot_continuation", "plot_chain_error"]


# --------------------------------------------------------------------------------------------
# Notebooks 08–09: closed-loop stability and time domain
# --------------------------------------------------------------------------------------------


def _compress(z: Any) -> Any:
    """Map ``z`` to ``z log10(1 + |z|)/|z|`` so that a Nyquist plot fits huge resonances."""
    import numpy as np

    z = np.asarray(z, dtype=complex)
    mag = np.abs(z)
    with np.errstate(invalid="ignore", divide="ignore"):
        out = np.where(mag > 0, z * np.log10(1 + mag) / mag, 0)
    return out


def plot_damping_model_frf(f_hz: Any, h_hyst: Any, h_visc: Any, hc_hyst: Any, hc_visc: Any,
                           f_ref_hz: float) -> Figure:
    """Open/closed-loop FRF with hysteretic and causal viscous damping, and their difference.

    The wave model carries hysteretic damping ``EI (1 + jε)``, the state-space model an
    equivalent viscous damping matched at ``f_ref_hz``; the lower panel shows how far the two
    receptances ``y_0/f`` differ, open and closed loop.

    Parameters
    ----------
    f_hz : array_like
        Frequencies [Hz], shape ``(nf,)``.
    h_hyst, h_visc : array_like
        Open-loop receptances [m/N] with hysteretic and with viscous damping.
    hc_hyst, hc_visc : array_like
        Closed-loop receptances [m/N] with hysteretic and with viscous damping.
    f_ref_hz : float
        Frequency [Hz] where the viscous damping matches the hysteretic one (vertical line).

    Returns
    -------
    matplotlib.figure.Figure
        Two axes: the receptances above, the relative differences below.

    Examples
    --------
    One mode, loss factor 0.02 against the viscous damping equal to it at 10 Hz:

    >>> import numpy as np
    >>> import matplotlib.pyplot as plt
    >>> import wavenb.paper.figures as pfig
    >>> f = np.geomspace(1.0, 100.0, 40)
    >>> w, k, m, eta = 2 * np.pi * f, 1.0e4, 1.0e4 / (2 * np.pi * 10.0) ** 2, 0.02
    >>> h_hyst = 1 / (k * (1 + 1j * eta) - m * w**2)
    >>> h_visc = 1 / (k - m * w**2 + 1j * w * eta * k / (2 * np.pi * 10.0))
    >>> fig = pfig.plot_damping_model_frf(f, h_hyst, h_visc, h_hyst / 2, h_visc / 2, 10.0)
    >>> [ax.get_ylabel() for ax in fig.axes]
    ['$|y_0/f|$ (m/N)', 'relative difference']
    >>> plt.close(fig)
    """
    import matplotlib.pyplot as plt
    import numpy as np

    fig, axes = plt.subplots(2, 1, figsize=(6.4, 5.6), sharex=True)
    ax = axes[0]
    # The open-loop peaks are as sharp as the damping and sampled next to computed natural
    # frequencies, and the differences below come from cancellation: their points move with
    # round-off between CPUs, so the digest takes only their extent (COARSE_GID).
    _ = ax.loglog(f_hz, np.abs(h_hyst), "k-", lw=1.6, label="open loop, hysteretic (wave model)",
                  gid=COARSE_GID)
    _ = ax.loglog(f_hz, np.abs(h_visc), "C1--", lw=1.0, label="open loop, viscous (state space)",
                  gid=COARSE_GID)
    _ = ax.loglog(f_hz, np.abs(hc_hyst), "C0-", lw=1.6, label="closed loop, hysteretic")
    _ = ax.loglog(f_hz, np.abs(hc_visc), "C3--", lw=1.0, label="closed loop, viscous")
    ax.set_ylabel(r"$|y_0/f|$ (m/N)")
    ax.legend(loc="lower left")
    ax = axes[1]
    _ = ax.loglog(f_hz, np.abs(h_visc / h_hyst - 1), "C1-", label="open loop", gid=COARSE_GID)
    _ = ax.loglog(f_hz, np.abs(hc_visc / hc_hyst - 1), "C3-", label="closed loop",
                  gid=COARSE_GID)
    ax.axvline(f_ref_hz, color="0.5", ls=":", label=r"$f_\mathrm{ref}$")
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel("relative difference")
    ax.legend(loc="upper left")
    tight_layout(fig)
    return fig


def plot_nyquist(omega: Any, loop: Any, phase: Any, count: int) -> Figure:
    """Nyquist plot of ``L(jω)`` (log-compressed radius) and the phase of ``1 + L``.

    The radius is mapped to ``log10(1 + |L|)`` so that the sharp resonances fit on the plot;
    the critical point −1 is marked, and the encirclement count is printed in the title.

    Parameters
    ----------
    omega : array_like
        Angular frequencies [rad/s], shape ``(nf,)``.
    loop : array_like
        Loop gain ``L(jω)`` (dimensionless), shape ``(nf,)``.
    phase : array_like
        Continuous (unwrapped) ``arg(1 + L)`` [rad], shape ``(nf,)``.
    count : int
        Encirclements ``Z`` of −1, shown in the title.

    Returns
    -------
    matplotlib.figure.Figure
        Two axes: the Nyquist plot and ``arg(1 + L)/π`` against frequency.

    Examples
    --------
    >>> import numpy as np
    >>> import matplotlib.pyplot as plt
    >>> import wavenb.paper.figures as pfig
    >>> omega = np.geomspace(1.0, 1e3, 50)
    >>> loop = 10.0 / (1j * omega / 10.0 + 1) ** 2
    >>> fig = pfig.plot_nyquist(omega, loop, np.unwrap(np.angle(1 + loop)), 0)
    >>> fig.axes[0].get_title()
    'loop gain L = −P H; encirclements Z = 0'
    >>> plt.close(fig)
    """
    import matplotlib.pyplot as plt
    import numpy as np

    fig, axes = plt.subplots(1, 2, figsize=(8.0, 3.8))
    ax = axes[0]
    zc = _compress(loop)
    # The contour is refined adaptively and passes through peaks as sharp as the damping: its
    # points move with round-off, so the digest takes only its extent (COARSE_GID).
    _ = ax.plot(zc.real, zc.imag, "C0-", lw=0.8, label=r"$L(j\omega)$, $\omega>0$",
                gid=COARSE_GID)
    _ = ax.plot(zc.real, -zc.imag, "C0:", lw=0.6, label=r"$\omega<0$", gid=COARSE_GID)
    m1 = _compress(np.array([-1.0]))
    _ = ax.plot(m1.real, m1.imag, "rx", ms=8, mew=2, label="−1")
    ax.set_aspect("equal")
    ax.set_xlabel(r"Re (radius $\log_{10}(1+|L|)$)")
    ax.set_ylabel("Im")
    ax.set_title(f"loop gain L = −P H; encirclements Z = {count}")
    ax.legend(loc="lower left", fontsize=7)
    ax = axes[1]
    _ = ax.semilogx(omega / (2 * np.pi), np.asarray(phase) / np.pi, "C0-", gid=COARSE_GID)
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel(r"continuous $\arg(1+L)/\pi$")
    tight_layout(fig)
    return fig


def plot_closed_loop_poles(open_poles: Any, exact_poles: Any, ss_poles: Any,
                           fmax_hz: float) -> Figure:
    r"""Poles in the s-plane (frequency in Hz) and damping ratio against frequency.

    Open-loop poles, closed-loop poles with the exact ``s^{3/2}`` compensator and with its
    rational state-space approximation; only those in the upper half plane with
    ``|λ| ≤ 2π fmax_hz`` are drawn.

    Parameters
    ----------
    open_poles : array_like
        Open-loop poles [rad/s], complex.
    exact_poles : array_like
        Closed-loop poles with ``P = g s^{3/2}`` [rad/s], complex.
    ss_poles : array_like
        Closed-loop poles with the rational (Oustaloup) compensator [rad/s], complex.
    fmax_hz : float
        Largest pole modulus drawn [Hz].

    Returns
    -------
    matplotlib.figure.Figure
        Two axes: ``λ/2π`` in the complex plane, and ``ζ = −Re λ/|λ|`` against ``|λ|/2π``.

    Examples
    --------
    >>> import numpy as np
    >>> import matplotlib.pyplot as plt
    >>> import wavenb.paper.figures as pfig
    >>> w_n, zeta = 2 * np.pi * np.array([10.0, 60.0]), np.array([1e-3, 0.2])
    >>> poles = -zeta * w_n + 1j * w_n * np.sqrt(1 - zeta**2)
    >>> fig = pfig.plot_closed_loop_poles(poles.real * 0.1 + 1j * poles.imag, poles, poles, 100.0)
    >>> fig.axes[1].get_ylabel()
    'damping ratio $\\zeta$'
    >>> plt.close(fig)
    """
    import matplotlib.pyplot as plt
    import numpy as np

    fig, axes = plt.subplots(1, 2, figsize=(8.0, 3.8))
    sets = [(open_poles, "k+", "open loop (viscous)"),
            (exact_poles, "C0o", "closed loop, exact $s^{3/2}$"),
            (ss_poles, "C3x", "closed loop, Oustaloup state space")]
    for lam, style, label in sets:
        lam = np.asarray(lam)
        lam = lam[(lam.imag >= 0) & (np.abs(lam) <= 2 * np.pi * fmax_hz)]
        mfc = "none" if style.endswith("o") else None
        _ = axes[0].plot(lam.real / (2 * np.pi), lam.imag / (2 * np.pi), style, mfc=mfc,
                         ms=6, label=label)
        osc = lam[lam.imag > 1e-9 * np.abs(lam)]
        _ = axes[1].loglog(np.abs(osc) / (2 * np.pi), -osc.real / np.abs(osc), style, mfc=mfc,
                           ms=6, label=label)
    axes[0].axvline(0, color="0.3", lw=0.8)
    axes[0].set_xlabel(r"Re $\lambda/2\pi$ (Hz)")
    axes[0].set_ylabel(r"Im $\lambda/2\pi$ (Hz)")
    axes[0].legend(loc="upper left", fontsize=7)
    axes[1].set_xlabel(r"$|\lambda|/2\pi$ (Hz)")
    axes[1].set_ylabel(r"damping ratio $\zeta$")
    tight_layout(fig)
    return fig


def plot_passivity(omega: Any, arg_y: Any, arg_z: Any, arg_z_rational: Any, arg_l: Any) -> Figure:
    """Phases of the admittance, the controller impedance and the loop gain, with the bounds.

    A collocated force–displacement pair has a passive admittance ``Y = jω H``,
    ``|arg Y| ≤ π/2``; the compensator's impedance ``Z_c = |g| s^{1/2}`` has phase ``π/4``, so
    the loop phase stays within ``3π/4`` of 0. Dotted lines mark ``±π/2, ±3π/4, ±π``.

    Parameters
    ----------
    omega : array_like
        Angular frequencies [rad/s], shape ``(nf,)``.
    arg_y : array_like
        ``arg Y`` [rad].
    arg_z : array_like
        ``arg Z_c`` of the exact compensator [rad].
    arg_z_rational : array_like
        ``arg Ẑ_c`` of its rational approximation [rad].
    arg_l : array_like
        ``arg L`` of the loop gain [rad].

    Returns
    -------
    matplotlib.figure.Figure
        One axes, phases divided by π against frequency in Hz.

    Examples
    --------
    >>> import numpy as np
    >>> import matplotlib.pyplot as plt
    >>> import wavenb.paper.figures as pfig
    >>> omega = np.geomspace(1.0, 1e3, 40)
    >>> arg_y = np.angle(1j * omega / (1e4 - omega**2 + 5j * omega))
    >>> arg_z = np.full(40, np.pi / 4)
    >>> fig = pfig.plot_passivity(omega, arg_y, arg_z, arg_z, arg_y + arg_z)
    >>> [float(v) for v in fig.axes[0].get_ylim()]
    [-1.05, 1.05]
    >>> plt.close(fig)
    """
    import matplotlib.pyplot as plt
    import numpy as np

    f = np.asarray(omega) / (2 * np.pi)
    fig, ax = plt.subplots(figsize=(6.4, 3.8))
    _ = ax.semilogx(f, np.asarray(arg_y) / np.pi, "k-", lw=0.8, label=r"$\arg Y$, $Y=j\omega H$")
    _ = ax.semilogx(f, np.asarray(arg_z) / np.pi, "C0-", lw=1.6,
                    label=r"$\arg Z_c$, $Z_c=|g|\,s^{1/2}$")
    _ = ax.semilogx(f, np.asarray(arg_z_rational) / np.pi, "C2--",
                    label=r"$\arg \hat Z_c$ (Oustaloup + roll-off)")
    _ = ax.semilogx(f, np.asarray(arg_l) / np.pi, "C3-", lw=0.8, label=r"$\arg L$")
    for level in (0.5, 0.75, 1.0):
        ax.axhline(level, color="0.5", ls=":", lw=0.8)
        ax.axhline(-level, color="0.5", ls=":", lw=0.8)
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel(r"phase / $\pi$")
    ax.set_ylim(-1.05, 1.05)
    ax.legend(loc="lower left", fontsize=7)
    tight_layout(fig)
    return fig


def plot_free_end_time(t: Any, force: Any, y_open: Any, y_closed: Any) -> Figure:
    """Free-end displacement after a force pulse, open against closed loop.

    Parameters
    ----------
    t : array_like
        Time [s], shape ``(nt,)``.
    force : array_like
        The force pulse ``f`` at node 0 [N], shape ``(nt,)``.
    y_open : array_like
        Open-loop free-end displacement ``y_0`` [m], shape ``(nt,)``.
    y_closed : array_like
        Closed-loop free-end displacement ``y_0`` [m], shape ``(nt,)``.

    Returns
    -------
    matplotlib.figure.Figure
        Two axes sharing the time axis (in ms): the force above, ``y_0`` in µm below.

    Examples
    --------
    >>> import numpy as np
    >>> import matplotlib.pyplot as plt
    >>> import wavenb.paper.figures as pfig
    >>> t = np.linspace(0.0, 0.1, 200)
    >>> force = np.where(t < 1e-3, 1.0, 0.0)
    >>> y = 1e-6 * np.sin(2 * np.pi * 50 * t)
    >>> fig = pfig.plot_free_end_time(t, force, y, y * np.exp(-t / 0.01))
    >>> [ax.get_ylabel() for ax in fig.axes]
    ['f (N)', '$y_0$ (µm)']
    >>> plt.close(fig)
    """
    import matplotlib.pyplot as plt
    import numpy as np

    t_ms = np.asarray(t) * 1e3
    fig, axes = plt.subplots(2, 1, figsize=(6.4, 4.8), sharex=True,
                             gridspec_kw={"height_ratios": [1, 3]})
    _ = axes[0].plot(t_ms, force, "k-")
    axes[0].set_ylabel("f (N)")
    _ = axes[1].plot(t_ms, np.asarray(y_open) * 1e6, "C1-", lw=0.8, label="open loop")
    _ = axes[1].plot(t_ms, np.asarray(y_closed) * 1e6, "C0-", lw=1.4, label="closed loop")
    axes[1].set_xlabel("time (ms)")
    axes[1].set_ylabel(r"$y_0$ (µm)")
    axes[1].legend(loc="upper right")
    tight_layout(fig)
    return fig


def plot_space_time(t: Any, x: Any, y_open: Any, y_closed: Any,
                    label: str = "deflection (µm)", scale: float = 1e6) -> Figure:
    """Space–time images of a field along the beam (e.g. velocity), open and closed loop.

    The colour scale is symmetric and clipped at the 99th percentile of the open-loop field,
    so that waves reflected by the compensator (or absorbed by it) show at the same scale.

    Parameters
    ----------
    t : array_like
        Time [s], shape ``(nt,)``.
    x : array_like
        Position from the free end [m], shape ``(nx,)``.
    y_open : array_like
        Open-loop field, shape ``(nt, nx)``, in SI units.
    y_closed : array_like
        Closed-loop field, shape ``(nt, nx)``.
    label : str, optional
        Colour-bar label, with the unit after ``scale``.
    scale : float, optional
        Factor applied to both fields before drawing (default ``1e6``: m to µm).

    Returns
    -------
    matplotlib.figure.Figure
        Two images (open, closed loop) and their colour bar.

    Examples
    --------
    >>> import numpy as np
    >>> import matplotlib.pyplot as plt
    >>> import wavenb.paper.figures as pfig
    >>> t, x = np.linspace(0.0, 0.01, 30), np.linspace(0.0, 4.0, 20)
    >>> y = 1e-6 * np.sin(2 * np.pi * (x[None, :] - 400.0 * t[:, None]))
    >>> fig = pfig.plot_space_time(t, x, y, 0.1 * y)
    >>> len(fig.axes), fig.axes[1].get_title()
    (3, 'closed loop')
    >>> plt.close(fig)
    """
    import matplotlib.pyplot as plt
    import numpy as np

    t_ms = np.asarray(t) * 1e3
    y_open = np.asarray(y_open) * scale
    y_closed = np.asarray(y_closed) * scale
    vmax = float(np.percentile(np.abs(y_open), 99))
    fig, axes = plt.subplots(1, 2, figsize=(8.0, 4.0), sharey=True)
    for ax, y, title in ((axes[0], y_open, "open loop"), (axes[1], y_closed, "closed loop")):
        im = ax.pcolormesh(x, t_ms, y, cmap="RdBu_r", vmin=-vmax, vmax=vmax, shading="auto",
                           rasterized=True)
        ax.set_xlabel("position from the free end (m)")
        ax.set_title(title)
        ax.grid(False)
    axes[0].set_ylabel("time (ms)")
    fig.colorbar(im, ax=axes, label=label)
    return fig


def plot_energy_time(t: Any, e_open: Any, e_closed: Any, work: Any | None = None) -> Figure:
    """Mechanical energy in the structure against time (log scale).

    Parameters
    ----------
    t : array_like
        Time [s], shape ``(nt,)``.
    e_open : array_like
        Open-loop energy in the beam [J], shape ``(nt,)``.
    e_closed : array_like
        Closed-loop energy in the beam [J], shape ``(nt,)``.
    work : array_like, optional
        Work done by the force ``f`` in the closed loop [J], drawn dotted.

    Returns
    -------
    matplotlib.figure.Figure
        One axes, time in ms, energy on a log scale.

    Examples
    --------
    >>> import numpy as np
    >>> import matplotlib.pyplot as plt
    >>> import wavenb.paper.figures as pfig
    >>> t = np.linspace(0.0, 0.1, 50)
    >>> fig = pfig.plot_energy_time(t, np.full(50, 1e-3), 1e-3 * np.exp(-t / 0.01))
    >>> fig.axes[0].get_yscale(), fig.axes[0].get_ylabel()
    ('log', 'energy in the beam (J)')
    >>> plt.close(fig)
    """
    import matplotlib.pyplot as plt
    import numpy as np

    t_ms = np.asarray(t) * 1e3
    fig, ax = plt.subplots(figsize=(6.4, 3.6))
    _ = ax.semilogy(t_ms, e_open, "C1-", label="open loop")
    _ = ax.semilogy(t_ms, e_closed, "C0-", label="closed loop")
    if work is not None:
        _ = ax.semilogy(t_ms, work, "k:", lw=0.8, label="work of f (closed loop)")
    ax.set_xlabel("time (ms)")
    ax.set_ylabel("energy in the beam (J)")
    ax.legend(loc="lower right")
    tight_layout(fig)
    return fig


__all__ += ["plot_damping_model_frf", "plot_nyquist", "plot_closed_loop_poles", "plot_passivity",
            "plot_free_end_time", "plot_space_time", "plot_energy_time"]


# ----------------------------------------------------------------------------------------------
# Compensator design and Figure 6 (notebooks 06, 07)
# ----------------------------------------------------------------------------------------------


def plot_gain_scan(gains: Any, curves: dict[str, Any], markers: dict[str, float]) -> Figure:
    """‖D‖∞ against the compensator gain ``|g|`` (notebook 06).

    ``‖D‖∞`` of eq. (25) on the frequency grid, for ``P = g s^{3/2}`` (eq. 39) with ``g < 0``.

    Parameters
    ----------
    gains : array_like
        Compensator gains ``g`` (negative) [N/m s^{3/2}], shape ``(ng,)``; drawn as ``|g|``.
    curves : dict of str to array_like
        Label to the norms at ``gains``, each of shape ``(ng,)``.
    markers : dict of str to float
        Label to a gain drawn as a vertical line (the analytic optimum, the paper's value).

    Returns
    -------
    matplotlib.figure.Figure
        One axes, ``|g|`` on a log scale.

    Examples
    --------
    >>> import numpy as np
    >>> import matplotlib.pyplot as plt
    >>> import wavenb.paper.figures as pfig
    >>> from wavenb import paper
    >>> g = -np.geomspace(1e2, 1e5, 30)
    >>> norm = 1 + np.log10(np.abs(g) / 2e3) ** 2
    >>> fig = pfig.plot_gain_scan(g, {"‖D‖∞": norm}, {"paper": paper.printed_law("P").coefficient})
    >>> len(fig.axes[0].get_lines())
    2
    >>> plt.close(fig)
    """
    import matplotlib.pyplot as plt
    import numpy as np

    fig, ax = plt.subplots(figsize=(6.4, 3.8))
    g = np.abs(np.asarray(gains, dtype=float))
    for label, y in curves.items():
        ax.semilogx(g, y, label=label)
    styles = ["--", ":", "-."]
    for k, (label, gm) in enumerate(markers.items()):
        ax.axvline(abs(gm), color=f"C{k + len(curves)}", ls=styles[k % 3], lw=1.0, label=label)
    ax.set_xlabel(r"$-g$  ($P = g\,s^{3/2}$, $g < 0$)")
    ax.set_ylabel("‖D‖∞ on the frequency grid")
    ax.legend(loc="best")
    tight_layout(fig)
    return fig


def plot_fig6(f_hz: Any, h_open: Any, h_closed: Any, peaks_open: Any | None = None,
              peaks_closed: Any | None = None) -> Figure:
    """Figure 6: ``|y_0/f|`` at the free end, open loop (dashed) and closed loop (solid).

    The closed loop of Figure 6 is ``y_0/f = H/(1 − P H)`` with ``u = P y_0 + f`` and
    ``P = g s^{3/2}`` (eq. 39), ``H`` the open-loop receptance.

    Parameters
    ----------
    f_hz : array_like
        Frequencies [Hz], shape ``(nf,)``.
    h_open : array_like
        Open-loop receptance ``y_0/f`` [m/N], shape ``(nf,)``.
    h_closed : array_like
        Closed-loop receptance [m/N], shape ``(nf,)``.
    peaks_open : tuple of array_like, optional
        ``(frequencies [Hz], magnitudes [m/N])`` of the located open-loop peaks, marked.
    peaks_closed : tuple of array_like, optional
        The same for the closed-loop peaks.

    Returns
    -------
    matplotlib.figure.Figure
        One log–log axes over ``f_hz``.

    Examples
    --------
    The exact continuous receptance of the example beam, closed with the paper's printed
    gain (notebook 08 proves the loop stable for every ``g < 0`` by a phase bound):

    >>> import numpy as np
    >>> import matplotlib.pyplot as plt
    >>> import wavenb.paper.figures as pfig
    >>> from wavenb import paper, reference as cont
    >>> b, k = paper.BEAM, paper.SUPPORT
    >>> f = np.geomspace(1.0, 1e4, 200)
    >>> s = 2j * np.pi * f
    >>> h = cont.multispan_free_end_receptance(2 * np.pi * f, b.EI, b.rhoA, b.length,
    ...                                        paper.N_SPANS, k.k1, k.k2, eps=b.eps)
    >>> P = paper.printed_law("P").coefficient * s**paper.COMPENSATOR_EXPONENT
    >>> fig = pfig.plot_fig6(f, h, h / (1 - P * h))
    >>> fig.axes[0].get_xlim() == (1.0, 1e4), fig.axes[0].get_ylabel()
    (True, '|y₀ / f| [m/N]')
    >>> plt.close(fig)
    """
    import matplotlib.pyplot as plt
    import numpy as np

    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    f = np.asarray(f_hz, dtype=float)
    ax.loglog(f, np.abs(h_open), "--", color="C0", lw=0.9, label="open loop")
    ax.loglog(f, np.abs(h_closed), "-", color="C3", lw=1.3, label=r"closed loop, $P = g\,s^{3/2}$")
    if peaks_open is not None:
        fo, ho = peaks_open
        ax.plot(fo, ho, "v", color="C0", ms=3.5, label="open-loop peaks (located)")
    if peaks_closed is not None:
        fc, hc = peaks_closed
        ax.plot(fc, hc, "o", color="C3", ms=3.0, mfc="none", label="closed-loop peaks")
    ax.set_xlim(f[0], f[-1])
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("|y₀ / f| [m/N]")
    ax.legend(loc="lower left")
    tight_layout(fig)
    return fig


def plot_peak_reduction(f_open: Any, reduction_db: Any, f_closed: Any, zeta: Any,
                        zeta_open: Any | None = None) -> Figure:
    """Peak reduction (dB) per resonance and closed-loop damping ratios (notebook 07).

    Parameters
    ----------
    f_open : array_like
        Open-loop resonance frequencies [Hz], shape ``(nr,)``.
    reduction_db : array_like
        Peak reduction of each resonance [dB], shape ``(nr,)``.
    f_closed : array_like
        Closed-loop resonance frequencies [Hz].
    zeta : array_like
        Closed-loop damping ratios (dimensionless), shape of ``f_closed``.
    zeta_open : array_like, optional
        Open-loop damping ratios at ``f_open``.

    Returns
    -------
    matplotlib.figure.Figure
        Two axes: reduction against frequency, damping ratios against frequency.

    Examples
    --------
    >>> import numpy as np
    >>> import matplotlib.pyplot as plt
    >>> import wavenb.paper.figures as pfig
    >>> f = np.array([20.0, 60.0, 150.0])
    >>> fig = pfig.plot_peak_reduction(f, [30.0, 25.0, 20.0], 1.1 * f, [0.1, 0.05, 0.02],
    ...                                zeta_open=np.full(3, 5e-8))
    >>> [ax.get_ylabel() for ax in fig.axes]
    ['peak reduction [dB]', 'damping ratio ζ']
    >>> plt.close(fig)
    """
    import matplotlib.pyplot as plt
    import numpy as np

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(6.4, 3.6))
    ax1.semilogx(f_open, reduction_db, "o-", ms=3.5)
    ax1.set_xlabel("open-loop resonance [Hz]")
    ax1.set_ylabel("peak reduction [dB]")
    ax2.loglog(f_closed, zeta, "o-", ms=3.5, color="C3", label="closed loop")
    if zeta_open is not None:
        ax2.loglog(f_open, np.asarray(zeta_open), "v--", ms=3.5, color="C0", label="open loop")
    ax2.set_xlabel("frequency [Hz]")
    ax2.set_ylabel("damping ratio ζ")
    ax2.legend(loc="best")
    tight_layout(fig)
    return fig


__all__ += ["plot_gain_scan", "plot_fig6", "plot_peak_reduction"]


# ----------------------------------------------------------------------------------------------
# Notebooks 10–11: state-space H∞ synthesis, generality (non-collocated sensor, cells, study)
# ----------------------------------------------------------------------------------------------


def plot_rational_approximation(f_hz: Any, errors: dict[str, Any], band_hz: Any) -> Figure:
    """Relative errors of rational approximations against their targets (notebook 10).

    E.g. an Oustaloup approximation of ``s^{3/2}`` against the exact power law, with the
    design band shaded.

    Parameters
    ----------
    f_hz : array_like
        Frequencies [Hz], shape ``(nf,)``.
    errors : dict of str to array_like
        Label to the complex or real relative error, each of shape ``(nf,)``.
    band_hz : tuple of float
        Design band ``(low, high)`` [Hz], shaded.

    Returns
    -------
    matplotlib.figure.Figure
        One log–log axes (a :class:`~matplotlib.figure.Figure` not managed by pyplot).

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb.paper.figures as pfig
    >>> f = np.geomspace(1.0, 1e4, 30)
    >>> fig = pfig.plot_rational_approximation(f, {"Oustaloup": 1e-3 * (1 + (f / 3e3) ** 2)},
    ...                                        (10.0, 1e3))
    >>> fig.axes[0].get_ylabel()
    'relative error'
    """
    import numpy as np

    fig = Figure(figsize=(6.4, 3.4))
    ax = fig.subplots()
    for label, err in errors.items():
        ax.loglog(f_hz, np.abs(err), label=label)
    ax.axvspan(band_hz[0], band_hz[1], color="0.9", zorder=0, label="design band")
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("relative error")
    ax.legend(loc="best")
    tight_layout(fig)
    return fig


def plot_controller_comparison(f_hz: Any, responses: dict[str, Any], band_hz: Any) -> Figure:
    """Magnitude and phase of compensators (analytic ``g s^{3/2}`` vs synthesized).

    The first response is drawn solid, the others dashed.

    Parameters
    ----------
    f_hz : array_like
        Frequencies [Hz], shape ``(nf,)``.
    responses : dict of str to array_like
        Label to the complex compensator response ``P(jω)`` [N/m], each of shape ``(nf,)``.
    band_hz : tuple of float
        Design band ``(low, high)`` [Hz], shaded.

    Returns
    -------
    matplotlib.figure.Figure
        Two axes: ``|P(jω)|`` and its phase in degrees (not managed by pyplot).

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb.paper.figures as pfig
    >>> f = np.geomspace(1.0, 1e4, 30)
    >>> p = -2.0e3 * (2j * np.pi * f) ** 1.5
    >>> fig = pfig.plot_controller_comparison(f, {"g s^3/2": p, "scaled": 1.1 * p}, (10.0, 1e3))
    >>> [ax.get_ylabel() for ax in fig.axes]
    ['|P(jω)| [N/m]', 'phase [deg]']
    """
    import numpy as np

    fig = Figure(figsize=(6.4, 4.6))
    ax1, ax2 = fig.subplots(2, 1, sharex=True)
    for i, (label, h) in enumerate(responses.items()):
        style = "-" if i == 0 else "--"
        ax1.loglog(f_hz, np.abs(h), style, label=label)
        ax2.semilogx(f_hz, np.degrees(np.angle(h)), style, label=label)
    for ax in (ax1, ax2):
        ax.axvspan(band_hz[0], band_hz[1], color="0.9", zorder=0)
    ax1.set_ylabel("|P(jω)| [N/m]")
    ax2.set_ylabel("phase [deg]")
    ax2.set_xlabel("frequency [Hz]")
    ax1.legend(loc="best")
    tight_layout(fig)
    return fig


def plot_frf_comparison(f_hz: Any, curves: dict[str, Any], band_hz: Any | None = None,
                        ylabel: str = "|y₀ / f| [m/N]") -> Figure:
    """Several receptances on one log-log plot (first curve dashed: the open loop).

    Parameters
    ----------
    f_hz : array_like
        Frequencies [Hz], shape ``(nf,)``.
    curves : dict of str to array_like
        Label to a complex receptance [m/N], each of shape ``(nf,)``; the first is the open
        loop.
    band_hz : tuple of float, optional
        A band ``(low, high)`` [Hz] to shade.
    ylabel : str, optional
        Label of the vertical axis.

    Returns
    -------
    matplotlib.figure.Figure
        One log–log axes over ``f_hz`` (not managed by pyplot).

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb.paper.figures as pfig
    >>> f = np.geomspace(1.0, 1e3, 30)
    >>> h = 1e-6 / (1 - (f / 100.0) ** 2 + 0.01j)
    >>> fig = pfig.plot_frf_comparison(f, {"open loop": h, "closed loop": h / (1 + 10j)})
    >>> [line.get_label() for line in fig.axes[0].get_lines()]
    ['open loop', 'closed loop']
    """
    import numpy as np

    fig = Figure(figsize=(6.4, 4.0))
    ax = fig.subplots()
    styles = ["--", "-", ":", "-.", "-"]
    for i, (label, h) in enumerate(curves.items()):
        ax.loglog(f_hz, np.abs(h), styles[i % len(styles)], label=label,
                  lw=0.9 if i == 0 else 1.2)
    if band_hz is not None:
        ax.axvspan(band_hz[0], band_hz[1], color="0.93", zorder=0)
    ax.set_xlim(f_hz[0], f_hz[-1])
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel(ylabel)
    ax.legend(loc="lower left")
    tight_layout(fig)
    return fig


def plot_noncollocated(f_hz: Any, ideal: dict[str, Any], reflection: dict[str, Any]) -> Figure:
    """Ideal compensator phase (normalised by s^{3/2}) and closed-loop |reflection| per sensor.

    With the sensor away from the actuator (``s > n`` in eqs. 21–22) the ideal compensator
    is no longer ``g s^{3/2}``; the upper panel shows the phase of ``P*/s^{3/2}`` for each
    sensor position, the lower one the closed-loop reflection ``‖W1 b̃ / ã‖`` of eq. (24).

    Parameters
    ----------
    f_hz : array_like
        Frequencies [Hz], shape ``(nf,)``.
    ideal : dict of str to array_like
        Label to the complex ideal compensator divided by ``s^{3/2}``, each of shape ``(nf,)``.
    reflection : dict of str to array_like
        Label to the closed-loop reflection norm (dimensionless), each of shape ``(nf,)``.

    Returns
    -------
    matplotlib.figure.Figure
        Two axes sharing the frequency axis (not managed by pyplot).

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb.paper.figures as pfig
    >>> f = np.geomspace(1.0, 1e3, 30)
    >>> ideal = {"node 0": np.full(30, -1.0 + 0j), "node 1": -np.exp(-1j * f / 300.0)}
    >>> fig = pfig.plot_noncollocated(f, ideal, {"node 0": np.zeros(30), "node 1": f / 1e3})
    >>> len(fig.axes), fig.axes[1].get_xlabel()
    (2, 'frequency [Hz]')
    """
    import numpy as np

    fig = Figure(figsize=(6.4, 4.6))
    ax1, ax2 = fig.subplots(2, 1, sharex=True)
    for label, p in ideal.items():
        ax1.semilogx(f_hz, np.degrees(np.unwrap(np.angle(p))), label=label)
    ax1.set_ylabel("phase of P*/s^{3/2} [deg]")
    ax1.legend(loc="best")
    for label, r in reflection.items():
        ax2.semilogx(f_hz, np.asarray(r), label=label)
    ax2.set_ylabel("‖W1 b̃ / ã‖")
    ax2.set_xlabel("frequency [Hz]")
    ax2.legend(loc="best")
    tight_layout(fig)
    return fig


def plot_root_map(pole_sets: dict[str, Any], fmax_hz: float) -> Figure:
    """Closed-loop roots: the s-plane (in Hz) and the damping ratio against frequency.

    Used for the non-collocated loop of eqs. (19)–(23) closed by eq. (39): poles with
    ``Im ≥ 0`` and ``|λ| ≤ 2π fmax_hz`` are drawn.  The damping ratio ``−Re λ/|λ|`` is on a
    symmetric-log axis, so that unstable roots (negative ratio) and the tiny structural
    damping both show.

    Parameters
    ----------
    pole_sets : dict of str to array_like
        Label to complex poles [rad/s], any length each (at most four sets get distinct
        markers).
    fmax_hz : float
        Largest ``|λ|/2π`` drawn [Hz].

    Returns
    -------
    matplotlib.figure.Figure
        Two axes: the s-plane and the damping ratios (not managed by pyplot).

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb.paper.figures as pfig
    >>> poles = {"stable": np.array([-1 + 60j, -2 + 300j]), "unstable": np.array([3 + 200j])}
    >>> fig = pfig.plot_root_map(poles, fmax_hz=100.0)
    >>> len(fig.axes), fig.axes[1].get_yscale()
    (2, 'symlog')
    """
    import numpy as np

    fig = Figure(figsize=(8.0, 3.8))
    axes = fig.subplots(1, 2)
    styles = ["k+", "C0o", "C3x", "C2s"]
    for k, (label, lam) in enumerate(pole_sets.items()):
        lam = np.asarray(lam)
        lam = lam[(lam.imag >= 0) & (np.abs(lam) <= 2 * np.pi * fmax_hz)]
        style = styles[k % len(styles)]
        mfc = "none" if style[-1] in "os" else None
        axes[0].plot(lam.real / (2 * np.pi), lam.imag / (2 * np.pi), style, mfc=mfc, ms=6,
                     label=label)
        osc = lam[lam.imag > 1e-9 * np.abs(lam)]
        axes[1].semilogx(np.abs(osc) / (2 * np.pi), -osc.real / np.abs(osc), style, mfc=mfc,
                         ms=6, label=label)
    axes[0].axvline(0, color="0.3", lw=0.8)
    axes[0].set_xlabel(r"Re $\lambda/2\pi$ (Hz)")
    axes[0].set_ylabel(r"Im $\lambda/2\pi$ (Hz)")
    axes[0].legend(loc="upper left", fontsize=7)
    axes[1].axhline(0, color="0.3", lw=0.8)
    axes[1].set_yscale("symlog", linthresh=1e-7)
    axes[1].set_xlabel(r"$|\lambda|/2\pi$ (Hz)")
    axes[1].set_ylabel(r"damping ratio $\zeta = -\mathrm{Re}\,\lambda/|\lambda|$")
    tight_layout(fig)
    return fig


def plot_stability_scan(scans: dict[str, tuple[Any, Any]], markers: dict[str, float]
                        ) -> Figure:
    """Least damping ratio of the closed loop against ``|g|``, one curve per design.

    The curves come from :func:`wavenb.analysis.fractional_root_scan` (eq. 39 and its
    variants, exact fractional roots).  Negative gains are drawn solid, positive dashed, both
    against ``|g|``.  The ratio is on a symmetric-log axis: below zero the loop is unstable.

    Parameters
    ----------
    scans : dict of str to (array_like, array_like)
        Label to ``(gains, min_damping)``, two arrays of one shape ``(G,)``: the gains (any
        sign) and the least damping ratio of the closed loop at each (dimensionless).
    markers : dict of str to float
        Label to a gain drawn as a vertical line at its magnitude.

    Returns
    -------
    matplotlib.figure.Figure
        One axis (not managed by pyplot).

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb.paper.figures as pfig
    >>> g = np.array([-10.0, -1.0, 1.0, 10.0])
    >>> fig = pfig.plot_stability_scan({"toy": (g, np.array([1e-3, 1e-4, -1e-4, -1e-3]))},
    ...                                {"design": -3.0})
    >>> len(fig.axes[0].lines), fig.axes[0].get_xscale()
    (4, 'log')
    """
    import numpy as np

    fig = Figure(figsize=(6.4, 4.2))
    ax = fig.subplots()
    for k, (label, (gains, zeta)) in enumerate(scans.items()):
        gains, zeta = np.asarray(gains, dtype=float), np.asarray(zeta, dtype=float)
        for sign, ls in ((-1, "-"), (1, "--")):
            sel = np.sign(gains) == sign
            if np.any(sel):
                ax.semilogx(np.abs(gains[sel]), zeta[sel], ls, color=f"C{k}",
                            label=f"{label}, g {'<' if sign < 0 else '>'} 0")
    for label, gm in markers.items():
        ax.axvline(abs(gm), color="0.4", ls=":", lw=1.0, label=label)
    ax.axhline(0, color="0.2", lw=0.8)
    ax.set_yscale("symlog", linthresh=1e-7)
    ax.set_xlabel("|g|")
    ax.set_ylabel("least damping ratio of the closed loop")
    ax.legend(loc="lower left", fontsize=6.5, ncol=2)
    tight_layout(fig)
    return fig


def plot_cell_convergence(m: Any, errors: dict[str, Any], slope: float | None = None,
                          ylabel: str = "|λ1 − e^{−jkl}|") -> Figure:
    """Error against the number of elements per cell, log-log, with a reference slope.

    Parameters
    ----------
    m : array_like
        Elements per span, shape ``(nm,)``.
    errors : dict of str to array_like
        Label to the error at each ``m``, each of shape ``(nm,)``.
    slope : float, optional
        Slope of a dotted reference line through the first point of the first curve.
    ylabel : str, optional
        Label of the vertical axis.

    Returns
    -------
    matplotlib.figure.Figure
        One log–log axes (not managed by pyplot).

    Examples
    --------
    A curve falling like ``m⁻⁴``, the order of the Hermite element's dispersion error:

    >>> import numpy as np
    >>> import wavenb.paper.figures as pfig
    >>> m = np.array([1, 2, 4, 8])
    >>> fig = pfig.plot_cell_convergence(m, {"1 kHz": 1e-2 * m**-4.0}, slope=-4)
    >>> [line.get_label() for line in fig.axes[0].get_lines()]
    ['1 kHz', 'slope -4']
    """
    import numpy as np

    fig = Figure(figsize=(6.0, 3.8))
    ax = fig.subplots()
    m = np.asarray(m, dtype=float)
    for label, e in errors.items():
        ax.loglog(m, e, "o-", ms=3.5, label=label)
    if slope is not None:
        first = np.asarray(next(iter(errors.values())), dtype=float)
        ax.loglog(m, first[0] * (m / m[0]) ** slope, "k:", label=f"slope {slope:g}")
    ax.set_xlabel("elements per span m")
    ax.set_ylabel(ylabel)
    ax.legend(loc="best")
    tight_layout(fig)
    return fig


def plot_parameter_study(k_values: Any, n_values: Any, attenuation_db: Any) -> Figure:
    """Closed-loop peak attenuation [dB] against support stiffness, one line per span count.

    Parameters
    ----------
    k_values : array_like
        Support stiffnesses ``k1 = k2`` [N/m, N m/rad], shape ``(nk,)``.
    n_values : sequence of int
        Numbers of spans ``N``, one line each.
    attenuation_db : numpy.ndarray
        Peak attenuation [dB], shape ``(nk, len(n_values))``.

    Returns
    -------
    matplotlib.figure.Figure
        One axes, stiffness on a log scale (not managed by pyplot).

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb.paper.figures as pfig
    >>> k = np.geomspace(1e3, 1e7, 5)
    >>> fig = pfig.plot_parameter_study(k, [5, 10], np.array([[30, 28]] * 5, dtype=float))
    >>> [line.get_label() for line in fig.axes[0].get_lines()]
    ['N = 5', 'N = 10']
    """
    fig = Figure(figsize=(6.4, 3.8))
    ax = fig.subplots()
    for j, n in enumerate(n_values):
        ax.semilogx(k_values, attenuation_db[:, j], "o-", ms=3.5, label=f"N = {n}")
    ax.set_xlabel("support stiffness k1 = k2 [N/m, N m/rad]")
    ax.set_ylabel("peak attenuation [dB]")
    ax.legend(loc="best")
    tight_layout(fig)
    return fig


__all__ += ["plot_root_map", "plot_stability_scan"]
__all__ += ["plot_rational_approximation", "plot_controller_comparison", "plot_frf_comparison",
            "plot_noncollocated", "plot_cell_convergence", "plot_parameter_study"]
