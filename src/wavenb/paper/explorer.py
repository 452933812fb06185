"""An interactive frequency-response explorer of the example beam (ipywidgets).

Sliders set the compensator gain ``g`` of ``P = g s^{3/2}``, the support stiffnesses ``k1``
and ``k2`` and the number of spans ``N``; the plot shows the free-end receptance ``y0/f``
without and with the compensator, computed by the wave model (one response of a few hundred
frequencies takes milliseconds, so the plot follows the sliders).

The gain is limited to ``g ≤ 0``: then ``P/s = g s^{1/2}`` is a positive-real (passive)
fractional damper at the collocated free end of a passive structure, and the closed loop is
stable for every ``k1, k2 > 0`` and every ``N`` (notebook 08 proves this for the example and
checks it with the exact fractional roots).  A positive gain destabilises the loop, and its
"response" would not be a steady state, so the explorer does not offer it.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from .._validation import check_positive_int
from ..control.compensators import fractional_compensator
from ..model.parameters import BeamParameters, SupportParameters
from ..structures import MultiSpanBeam
from .example import BEAM, COMPENSATOR_EXPONENT, N_SPANS, SUPPORT

__all__ = ["ExplorerSettings", "explorer_figure", "explorer_response", "frf_explorer"]


@dataclass(frozen=True)
class ExplorerSettings:
    """One setting of the explorer's sliders.

    Parameters
    ----------
    gain : float
        Compensator gain ``g`` of ``u = g s^{3/2} y0`` in N·s^1.5/m; must be ``≤ 0``.
    k1 : float
        Deflection spring at every interior support, N/m.
    k2 : float
        Rotational spring at every interior support, N·m/rad.
    n_spans : int
        Number of spans.

    Examples
    --------
    >>> from wavenb.paper.explorer import ExplorerSettings
    >>> s = ExplorerSettings(gain=-2300.0, k1=1e5, k2=1e5, n_spans=10)
    >>> s.n_spans
    10
    """

    gain: float
    k1: float
    k2: float
    n_spans: int

    def __post_init__(self) -> None:
        if not np.isfinite(self.gain) or self.gain > 0:
            raise ValueError(f"gain must be finite and <= 0 (a passive damper), got {self.gain!r}")
        for name in ("k1", "k2"):
            value = getattr(self, name)
            if not np.isfinite(value) or value <= 0:
                raise ValueError(f"{name} must be finite and > 0, got {value!r}")
        check_positive_int("n_spans", self.n_spans)


def explorer_response(settings: ExplorerSettings, f_hz: np.ndarray,
                      beam: BeamParameters = BEAM) -> tuple[np.ndarray, np.ndarray]:
    """Open- and closed-loop free-end receptance ``y0/f`` (m/N) for one setting.

    Parameters
    ----------
    settings : ExplorerSettings
        Gain, supports and number of spans.
    f_hz : numpy.ndarray
        Frequencies in Hz, positive, one-dimensional.
    beam : BeamParameters, optional
        The span; the example's by default.

    Returns
    -------
    open_loop, closed_loop : numpy.ndarray
        Complex receptances, one per frequency.

    Examples
    --------
    >>> import numpy as np
    >>> from wavenb.paper.explorer import ExplorerSettings, explorer_response
    >>> s = ExplorerSettings(gain=0.0, k1=1e5, k2=1e5, n_spans=10)
    >>> h_open, h_closed = explorer_response(s, np.array([10.0, 100.0]))
    >>> bool(np.allclose(h_open, h_closed, rtol=1e-14, atol=0))
    True
    """
    chain = MultiSpanBeam(int(settings.n_spans), beam,
                          SupportParameters(k1=settings.k1, k2=settings.k2))
    omega = 2 * np.pi * np.asarray(f_hz, dtype=float)
    h_open = chain.receptance(omega)
    h_closed = chain.receptance(omega, fractional_compensator(settings.gain,
                                                              COMPENSATOR_EXPONENT))
    return h_open, h_closed


def explorer_figure(settings: ExplorerSettings, f_hz: np.ndarray) -> Any:
    """The explorer's plot for one setting: ``|y0/f|`` without and with the compensator.

    Parameters
    ----------
    settings : ExplorerSettings
        Gain, supports and number of spans.
    f_hz : numpy.ndarray
        Frequencies in Hz.

    Returns
    -------
    matplotlib.figure.Figure
        One axes, two curves.

    Examples
    --------
    >>> import numpy as np
    >>> from wavenb.paper.explorer import ExplorerSettings, explorer_figure
    >>> fig = explorer_figure(ExplorerSettings(-2300.0, 1e5, 1e5, 10), np.geomspace(1, 1e3, 50))
    >>> [line.get_label() for line in fig.axes[0].get_lines()]
    ['open loop', 'closed loop']
    """
    from matplotlib.figure import Figure

    from ..plotting import tight_layout

    h_open, h_closed = explorer_response(settings, f_hz)
    fig = Figure(figsize=(6.4, 3.6))
    ax = fig.subplots()
    ax.loglog(f_hz, np.abs(h_open), color="0.55", label="open loop")
    ax.loglog(f_hz, np.abs(h_closed), color="C0", label="closed loop")
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel(r"$|y_0/f|$ (m/N)")
    ax.set_title(f"g = {settings.gain:.0f} N s$^{{1.5}}$/m, k1 = {settings.k1:.3g} N/m, "
                 f"k2 = {settings.k2:.3g} N m/rad, N = {settings.n_spans}")
    ax.legend(loc="lower left")
    tight_layout(fig)
    return fig


def frf_explorer(gain: float = -2300.0, points: int = 400,
                 band_hz: tuple[float, float] = (1.0, 1.0e3)) -> Any:
    """Sliders for ``g``, ``k1``, ``k2`` and ``N`` above a live plot of the receptance.

    Parameters
    ----------
    gain : float, optional
        Starting gain (N·s^1.5/m), ``≤ 0``; the slider spans −10⁴ to 0.
    points : int, optional
        Log-spaced frequencies of the plot.
    band_hz : tuple of float, optional
        Lowest and highest frequency of the plot, Hz.

    Returns
    -------
    ipywidgets.VBox
        The sliders and the plot; display it in a notebook.

    Examples
    --------
    Outside a notebook the plot goes to standard output, so the example silences it:

    >>> import contextlib, io
    >>> from wavenb.paper.explorer import frf_explorer
    >>> with contextlib.redirect_stdout(io.StringIO()):
    ...     box = frf_explorer(points=20)
    >>> [w.description for w in box.children[0].children]
    ['g', 'k1 (N/m)', 'k2 (N m/rad)', 'N']
    """
    import ipywidgets as widgets
    import matplotlib.pyplot as plt
    from IPython.display import display

    f_hz = np.geomspace(float(band_hz[0]), float(band_hz[1]), int(points))
    sliders = [
        widgets.FloatSlider(value=gain, min=-1.0e4, max=0.0, step=10.0, description="g",
                            continuous_update=False),
        widgets.FloatLogSlider(value=SUPPORT.k1, base=10, min=3, max=7, step=0.05,
                               description="k1 (N/m)", continuous_update=False),
        widgets.FloatLogSlider(value=SUPPORT.k2, base=10, min=3, max=7, step=0.05,
                               description="k2 (N m/rad)", continuous_update=False),
        widgets.IntSlider(value=N_SPANS, min=1, max=50, description="N",
                          continuous_update=False),
    ]
    out = widgets.Output()

    def redraw(_change: Any = None) -> None:
        g, k1, k2, n = (s.value for s in sliders)
        fig = explorer_figure(ExplorerSettings(g, k1, k2, n), f_hz)
        with out:
            out.clear_output(wait=True)
            display(fig)
        plt.close(fig)

    for s in sliders:
        s.observe(redraw, names="value")
    redraw()
    return widgets.VBox([widgets.VBox(sliders), out])
