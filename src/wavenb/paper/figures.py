"""The workbook's figure functions: Figures 4–6 of the paper and the figures beyond it.

Each function returns a :class:`matplotlib.figure.Figure` built from arrays it is given;
saving is :func:`wavenb.plotting.save_figure`.
"""

from __future__ import annotations

from typing import Any

from matplotlib.figure import Figure

from ..plotting import use_style

__all__: list[str] = []

# --------------------------------------------------------------------------------------
# Notebooks 05a and 05b: support scattering, Figure 5 and its fit (eqs. 32–38)
# --------------------------------------------------------------------------------------

_FIG5_LAYOUT = (("S11", "S12", "S21"), ("S22", "V1", "V2"), ("J1", "J2", "G"))
_FIG5_UNITS = {"S11": "", "S12": "", "S21": "", "S22": "", "V1": " [1/N]", "V2": " [1/N]",
               "J1": " [m]", "J2": " [m]", "G": " [m/N]"}


def plot_support_scattering(f_hz: Any, r: Any, t: Any, balance: Any | None = None,
                            title: str = "Propagating wave at one elastic support") -> Figure:
    """``|r|`` and ``|t|`` of the propagating wave at one support (eq. 32) against frequency.

    Parameters
    ----------
    f_hz : array_like
        Frequencies [Hz].
    r, t : array_like
        Complex reflection and transmission coefficients (NaN where no wave propagates).
    balance : array_like, optional
        ``| |r|² + |t|² − 1 |`` of the undamped support, drawn on a second panel.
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
        bx.loglog(f_hz, np.maximum(np.asarray(balance, dtype=float), 1e-17))
        bx.set_ylabel("| |r|² + |t|² − 1 |  (ε = 0)")
        bx.set_ylim(1e-17, 1e-10)
    axes[-1, 0].set_xlabel("frequency [Hz]")
    fig.tight_layout()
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

    Parameters
    ----------
    f_hz : array_like
        Frequencies [Hz].
    entries : dict
        Complex responses by name (``S11 … G``).
    model : dict of str to PowerLaw, optional
        Fitted terms (eqs. 37–38), drawn dashed.
    band_hz : tuple, optional
        Fit band, shaded plainly (:data:`FIT_BAND_STYLE`).
    continuous : dict, optional
        Continuous Euler–Bernoulli values by name, drawn dashed in black on top of the element's
        curves (names left out are skipped, e.g. the entries that vanish analytically).
    stop_bands : sequence of (float, float), optional
        The element's stop bands [Hz], hatched (:data:`STOP_BAND_STYLE`).
    title : str, optional
        Figure title; by default the Figure 5 title.

    Returns
    -------
    matplotlib.figure.Figure
        A 3 × 3 grid of panels, one per entry, with one legend for the figure.

    Examples
    --------
    >>> import numpy as np
    >>> f = np.logspace(0.0, 3.0, 7)
    >>> names = ("S11", "S12", "S21", "S22", "V1", "V2", "J1", "J2", "G")
    >>> fig = plot_fig5(f, {n: 1.0 + f for n in names}, band_hz=(1.0, 500.0),
    ...                 stop_bands=[(600.0, 700.0)])
    >>> len(fig.axes)
    9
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
            ax.loglog(f, np.abs(entries[name]), color="C0", lw=2.0, label="FE element", zorder=2)
            if model is not None:
                ax.loglog(f, np.abs(model[name](s)), "-.", color="C3", lw=1.0,
                          label="fit c s^α", zorder=3)
            if continuous is not None and name in continuous:
                ax.loglog(f, np.abs(continuous[name]), "--", color="k", lw=1.0,
                          label="Euler–Bernoulli", zorder=4)
            ax.set_title(f"|{name}|{_FIG5_UNITS[name]}")
            if i == 2:
                ax.set_xlabel("frequency [Hz]")
    handles: dict[str, Any] = {}
    for ax in axes.flat:
        for h, lab in zip(*ax.get_legend_handles_labels(), strict=True):
            handles.setdefault(lab, h)
    fig.legend(list(handles.values()), list(handles), loc="lower center", ncol=len(handles),
               frameon=False)
    fig.suptitle(title or "Figure 5: free-end scattering and sensor relations (real-Jordan basis)")
    fig.tight_layout(rect=(0.0, 0.04, 1.0, 1.0))
    return fig


def plot_fig5_phase(f_hz: Any, entries: dict[str, Any], model: dict[str, Any] | None = None
                    ) -> Figure:
    """Phase [deg] of every entry of ``S0, V0, J, G``, with the fitted terms dashed."""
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
    fig.tight_layout()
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

    Parameters
    ----------
    f_hz : array_like
        Frequencies [Hz].
    lam1, lam2 : array_like
        Right-going eigenvalues of the element's ``T`` (eq. 8).
    lam1_c, lam2_c : array_like
        Continuous Euler–Bernoulli values ``e^{−jkl}`` and ``e^{−kl}``.
    stop_bands : sequence of (float, float)
        Stop bands [Hz], shaded.
    departure_hz : float, optional
        Frequency where the element stops resembling the continuous beam (vertical line).
    departure_label : str, optional
        Legend text of that line.
    limits : sequence of (float, str), optional
        Further vertical lines ``(frequency in Hz, legend text)``, e.g. the two 1 % accuracy
        limits of the element, each in its own line style.

    Returns
    -------
    matplotlib.figure.Figure
        Two panels: ``|λ|`` and ``arg λ / π``.

    Examples
    --------
    >>> import numpy as np
    >>> f = np.logspace(0.0, 3.0, 7)
    >>> lam1, lam2 = np.exp(-1j * f / 500), np.exp(-f / 500)
    >>> fig = plot_fig4(f, lam1, lam2, lam1, lam2, stop_bands=[(100.0, 200.0)],
    ...                 limits=[(50.0, "a 1 % limit")])
    >>> len(fig.axes)
    2
    """
    import matplotlib.pyplot as plt
    import numpy as np

    use_style()
    fig, (ax, bx) = plt.subplots(2, 1, figsize=(6.4, 5.6), sharex=True)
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
    ax.legend(loc="lower left", ncol=2)
    ax.set_title("Figure 4: right-going eigenvalues of one element's T")
    _ = bx.semilogx(f_hz, np.angle(lam1) / np.pi, "C0-", label="λ1 element")
    _ = bx.semilogx(f_hz, np.angle(lam1_c) / np.pi, "C1-", lw=0.8, label=r"$e^{-jkl}$ continuous")
    _ = bx.semilogx(f_hz, np.angle(lam2) / np.pi, "C0--", label="λ2 element (0)")
    bx.set_ylabel("phase / π")
    bx.set_xlabel("frequency [Hz]")
    bx.set_ylim(-1.05, 1.05)
    bx.legend(loc="upper left", fontsize=7)
    fig.tight_layout()
    return fig


def plot_dispersion_error(kl: Any, err_p: Any, err_e: Any, slope_ref: Any | None = None
                          ) -> Figure:
    """Relative wavenumber error of the element against ``kl``, log–log (O((kl)⁴))."""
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
    fig.tight_layout()
    return fig


def plot_continuation(s_paths: Any, lam1: Any, lam2: Any, lam1_c: Any | None = None,
                      labels: Any = ()) -> Figure:
    """Paths in the ``s`` plane and the continued ``λ1``, ``λ2`` in the ``λ`` plane (eq. 9)."""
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
    fig.tight_layout()
    return fig


def plot_chain_error(f_hz: Any, n_cells: Any, err_product: Any, err_waves: Any,
                     boundary_n: Any | None = None) -> Figure:
    """Relative error of the clamped–free chain receptance: ``Tⁿ`` vs eq. (15), vs global FE.

    ``err_product`` and ``err_waves`` have shape ``(len(n_cells), len(f_hz))``; non-finite
    or larger-than-one errors are drawn as 1.
    """
    import matplotlib.pyplot as plt
    import numpy as np

    use_style()
    fig, axes = plt.subplots(1, 2, figsize=(9.0, 3.8), sharey=True)
    levels = np.arange(-17, 1)
    for ax, err, title in zip(axes, (err_product, err_waves),
                              ("plain product Tⁿ", "causal wave form, eq. (15)"), strict=True):
        e = np.asarray(err, dtype=float)
        e = np.where(np.isfinite(e), np.clip(e, 1e-17, 1.0), 1.0)
        cs = ax.contourf(f_hz, n_cells, np.log10(e), levels=levels, cmap="viridis")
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
    fig.colorbar(cs, ax=axes, label="log10 relative error vs global FE")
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
    """Open/closed-loop FRF with hysteretic and causal viscous damping, and their difference."""
    import matplotlib.pyplot as plt
    import numpy as np

    fig, axes = plt.subplots(2, 1, figsize=(6.4, 5.6), sharex=True)
    ax = axes[0]
    _ = ax.loglog(f_hz, np.abs(h_hyst), "k-", lw=1.6, label="open loop, hysteretic (wave model)")
    _ = ax.loglog(f_hz, np.abs(h_visc), "C1--", lw=1.0, label="open loop, viscous (state space)")
    _ = ax.loglog(f_hz, np.abs(hc_hyst), "C0-", lw=1.6, label="closed loop, hysteretic")
    _ = ax.loglog(f_hz, np.abs(hc_visc), "C3--", lw=1.0, label="closed loop, viscous")
    ax.set_ylabel(r"$|y_0/f|$ (m/N)")
    ax.legend(loc="lower left")
    ax = axes[1]
    _ = ax.loglog(f_hz, np.abs(h_visc / h_hyst - 1), "C1-", label="open loop")
    _ = ax.loglog(f_hz, np.abs(hc_visc / hc_hyst - 1), "C3-", label="closed loop")
    ax.axvline(f_ref_hz, color="0.5", ls=":", label=r"$f_\mathrm{ref}$")
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel("relative difference")
    ax.legend(loc="upper left")
    fig.tight_layout()
    return fig


def plot_nyquist(omega: Any, loop: Any, phase: Any, count: int) -> Figure:
    """Nyquist plot of ``L(jω)`` (log-compressed radius) and the phase of ``1 + L``."""
    import matplotlib.pyplot as plt
    import numpy as np

    fig, axes = plt.subplots(1, 2, figsize=(8.0, 3.8))
    ax = axes[0]
    zc = _compress(loop)
    _ = ax.plot(zc.real, zc.imag, "C0-", lw=0.8, label=r"$L(j\omega)$, $\omega>0$")
    _ = ax.plot(zc.real, -zc.imag, "C0:", lw=0.6, label=r"$\omega<0$")
    m1 = _compress(np.array([-1.0]))
    _ = ax.plot(m1.real, m1.imag, "rx", ms=8, mew=2, label="−1")
    ax.set_aspect("equal")
    ax.set_xlabel(r"Re (radius $\log_{10}(1+|L|)$)")
    ax.set_ylabel("Im")
    ax.set_title(f"loop gain L = −P H; encirclements Z = {count}")
    ax.legend(loc="lower left", fontsize=7)
    ax = axes[1]
    _ = ax.semilogx(omega / (2 * np.pi), np.asarray(phase) / np.pi, "C0-")
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel(r"continuous $\arg(1+L)/\pi$")
    fig.tight_layout()
    return fig


def plot_closed_loop_poles(open_poles: Any, exact_poles: Any, ss_poles: Any,
                           fmax_hz: float) -> Figure:
    """Poles in the s-plane (frequency in Hz) and damping ratio against frequency."""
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
    fig.tight_layout()
    return fig


def plot_passivity(omega: Any, arg_y: Any, arg_z: Any, arg_z_rational: Any, arg_l: Any) -> Figure:
    """Phases of the admittance, the controller impedance and the loop gain, with the bounds."""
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
    fig.tight_layout()
    return fig


def plot_free_end_time(t: Any, force: Any, y_open: Any, y_closed: Any) -> Figure:
    """Free-end displacement after a force pulse, open against closed loop."""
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
    fig.tight_layout()
    return fig


def plot_space_time(t: Any, x: Any, y_open: Any, y_closed: Any,
                    label: str = "deflection (µm)", scale: float = 1e6) -> Figure:
    """Space–time images of a field along the beam (e.g. velocity), open and closed loop.

    The colour scale is symmetric and clipped at the 99th percentile of the open-loop field.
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
    """Mechanical energy in the structure against time (log scale)."""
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
    fig.tight_layout()
    return fig


__all__ += ["plot_damping_model_frf", "plot_nyquist", "plot_closed_loop_poles", "plot_passivity",
            "plot_free_end_time", "plot_space_time", "plot_energy_time"]


# ----------------------------------------------------------------------------------------------
# Compensator design and Figure 6 (notebooks 06, 07)
# ----------------------------------------------------------------------------------------------


def plot_gain_scan(gains: Any, curves: dict[str, Any], markers: dict[str, float]) -> Figure:
    """‖D‖∞ against the compensator gain ``|g|`` (notebook 06).

    ``curves`` maps a label to the norms at ``gains`` (g < 0); ``markers`` maps a label to a
    gain drawn as a vertical line (the analytic optimum, the paper's value).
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
    fig.tight_layout()
    return fig


def plot_fig6(f_hz: Any, h_open: Any, h_closed: Any, peaks_open: Any | None = None,
              peaks_closed: Any | None = None) -> Figure:
    """Figure 6: ``|y_0/f|`` at the free end, open loop (dashed) and closed loop (solid)."""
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
    fig.tight_layout()
    return fig


def plot_peak_reduction(f_open: Any, reduction_db: Any, f_closed: Any, zeta: Any,
                        zeta_open: Any | None = None) -> Figure:
    """Peak reduction (dB) per resonance and closed-loop damping ratios (notebook 07)."""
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
    fig.tight_layout()
    return fig


__all__ += ["plot_gain_scan", "plot_fig6", "plot_peak_reduction"]


# ----------------------------------------------------------------------------------------------
# Notebooks 10–11: state-space H∞ synthesis, generality (non-collocated sensor, cells, study)
# ----------------------------------------------------------------------------------------------


def plot_rational_approximation(f_hz: Any, errors: dict[str, Any], band_hz: Any) -> Figure:
    """Relative errors of rational approximations against their targets (notebook 10)."""
    import numpy as np

    fig = Figure(figsize=(6.4, 3.4))
    ax = fig.subplots()
    for label, err in errors.items():
        ax.loglog(f_hz, np.abs(err), label=label)
    ax.axvspan(band_hz[0], band_hz[1], color="0.9", zorder=0, label="design band")
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("relative error")
    ax.legend(loc="best")
    fig.tight_layout()
    return fig


def plot_controller_comparison(f_hz: Any, responses: dict[str, Any], band_hz: Any) -> Figure:
    """Magnitude and phase of compensators (analytic ``g s^{3/2}`` vs synthesized)."""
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
    fig.tight_layout()
    return fig


def plot_frf_comparison(f_hz: Any, curves: dict[str, Any], band_hz: Any | None = None,
                        ylabel: str = "|y₀ / f| [m/N]") -> Figure:
    """Several receptances on one log-log plot (first curve dashed: the open loop)."""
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
    fig.tight_layout()
    return fig


def plot_noncollocated(f_hz: Any, ideal: dict[str, Any], reflection: dict[str, Any]) -> Figure:
    """Ideal compensator phase (normalised by s^{3/2}) and closed-loop |reflection| per sensor."""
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
    fig.tight_layout()
    return fig


def plot_cell_convergence(m: Any, errors: dict[str, Any], slope: float | None = None,
                          ylabel: str = "|λ1 − e^{−jkl}|") -> Figure:
    """Error against the number of elements per cell, log-log, with a reference slope."""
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
    fig.tight_layout()
    return fig


def plot_parameter_study(k_values: Any, n_values: Any, attenuation_db: Any) -> Figure:
    """Closed-loop peak attenuation [dB] against support stiffness, one line per span count."""
    fig = Figure(figsize=(6.4, 3.8))
    ax = fig.subplots()
    for j, n in enumerate(n_values):
        ax.semilogx(k_values, attenuation_db[:, j], "o-", ms=3.5, label=f"N = {n}")
    ax.set_xlabel("support stiffness k1 = k2 [N/m, N m/rad]")
    ax.set_ylabel("peak attenuation [dB]")
    ax.legend(loc="best")
    fig.tight_layout()
    return fig


__all__ += ["plot_rational_approximation", "plot_controller_comparison", "plot_frf_comparison",
            "plot_noncollocated", "plot_cell_convergence", "plot_parameter_study"]
