"""Figure style and byte-reproducible saving (matplotlib is imported only by this module and
the paper's figure functions).

Call :func:`use_style` once before plotting and save with :func:`save_figure`, which writes
``<stem>.png`` and ``<stem>.pdf`` atomically with fixed metadata, so that rerunning a
notebook gives identical files.  The figure functions of the workbook are in
:mod:`wavenb.paper.figures`.
"""

from __future__ import annotations

import io
import os
from pathlib import Path
from typing import Any

import matplotlib as mpl
from matplotlib.figure import Figure

from .io import atomic_write_bytes, figure_directory

__all__ = ["DPI", "FIGURE_FORMATS", "STYLE", "figure_digest", "save_figure", "show_figure",
           "use_style"]

#: Resolution of saved raster figures (and of the on-screen figure).
DPI = 150

#: Formats written by :func:`save_figure`, in the order of the returned paths.
FIGURE_FORMATS = ("png", "pdf")

#: Fixed metadata per format; ``None`` removes an entry matplotlib would otherwise add.
_METADATA: dict[str, dict[str, Any]] = {
    "png": {"Software": None},
    "pdf": {"Creator": None, "Producer": None, "CreationDate": None},
}

#: rcParams applied by :func:`use_style`.
STYLE: dict[str, Any] = {
    "font.family": "sans-serif",
    "font.sans-serif": ["DejaVu Sans"],
    "mathtext.fontset": "dejavusans",
    "text.usetex": False,
    "font.size": 9.0,
    "axes.titlesize": 10.0,
    "axes.labelsize": 9.0,
    "legend.fontsize": 8.0,
    "xtick.labelsize": 8.0,
    "ytick.labelsize": 8.0,
    "lines.linewidth": 1.2,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "figure.figsize": (6.4, 4.0),
    "figure.dpi": DPI,
    "savefig.dpi": DPI,
    "savefig.format": "png",
    "savefig.bbox": None,
    "svg.hashsalt": "wavenb",
    "svg.fonttype": "path",
    "pdf.compression": 6,
    "pdf.fonttype": 42,
    "ps.fonttype": 42,
}


def use_style() -> None:
    """Apply the workbook's deterministic matplotlib settings (:data:`STYLE`) globally.

    Fixed fonts (DejaVu Sans, no TeX), sizes, resolution :data:`DPI` and the SVG/PDF options
    that make saved files byte-reproducible; call it once before building figures.

    Examples
    --------
    >>> import matplotlib as mpl
    >>> from wavenb import plotting
    >>> plotting.use_style()
    >>> mpl.rcParams["figure.dpi"] == plotting.DPI, mpl.rcParams["font.sans-serif"][0]
    (True, 'DejaVu Sans')
    """
    mpl.rcParams.update(STYLE)


def save_figure(
    fig: Figure,
    stem: str,
    directory: str | os.PathLike[str] | None = None,
    *,
    dpi: float = DPI,
) -> list[Path]:
    """Save ``fig`` as ``<stem>.png`` and ``<stem>.pdf``, reproducibly and atomically.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure to save.
    stem : str
        File name without extension, e.g. ``"fig6_frf"``. Must not contain a path separator.
    directory : str or os.PathLike, optional
        Target folder, created if missing; defaults to :func:`wavenb.io.figure_directory`
        (which ``from wavenb import paper`` sets to the workbook's ``figures/``).
    dpi : float, optional
        Resolution of the PNG (and of images embedded in the PDF) [dots per inch], default
        :data:`DPI`.

    Returns
    -------
    list of pathlib.Path
        The files written, PNG first, then PDF.

    Raises
    ------
    ValueError
        If ``stem`` contains a directory or carries a ``.png``/``.pdf`` extension, or no
        ``directory`` is given and none is set.

    Notes
    -----
    Each format is rendered into memory first and then written with
    :func:`wavenb.io.atomic_write_bytes`, so a failure never leaves a half-written file.
    Metadata that would change between runs (software version, creation date) is left out,
    so the same figure gives byte-identical files in any process.

    Examples
    --------
    >>> import tempfile
    >>> from matplotlib.figure import Figure
    >>> from wavenb import plotting
    >>> fig = Figure(figsize=(2.0, 1.5))
    >>> _ = fig.subplots().plot([1, 2, 3])
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     paths = plotting.save_figure(fig, "demo", tmp, dpi=50)
    ...     png, pdf = (p.read_bytes() for p in paths)
    ...     print([p.name for p in paths], png[1:4], b"CreationDate" in pdf)
    ['demo.png', 'demo.pdf'] b'PNG' False
    """
    if not stem or stem != Path(stem).name or stem in {".", ".."}:
        raise ValueError(f"stem must be a plain file name without directories, got {stem!r}")
    if Path(stem).suffix.lower() in {f".{fmt}" for fmt in FIGURE_FORMATS}:
        raise ValueError(f"stem must not carry an extension, got {stem!r}")
    folder = figure_directory() if directory is None else Path(directory)

    written: list[Path] = []
    for fmt in FIGURE_FORMATS:
        buffer = io.BytesIO()
        fig.savefig(buffer, format=fmt, dpi=dpi, metadata=dict(_METADATA[fmt]))
        written.append(atomic_write_bytes(folder / f"{stem}.{fmt}", buffer.getvalue()))
    return written


def figure_digest(fig: Figure, digits: int = 6) -> str:
    """A short hash of what ``fig`` plots: its data, rounded, and its texts.

    Lines, collections (markers, shaded areas), images, axis limits and scales, titles,
    axis labels, legend entries and annotations are read from every axes and hashed
    together, with each number rounded to ``digits`` significant digits.  Two figures that
    plot the same numbers with the same words give the same digest, whatever the renderer;
    a changed curve, limit or label changes it.  Printed beside a figure in a notebook, it
    lets nbval, which does not compare images, notice a changed plot.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure to read.
    digits : int, optional
        Significant digits kept of every number before hashing.

    Returns
    -------
    str
        Twelve hexadecimal digits.

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> def line(y):
    ...     fig = Figure()
    ...     fig.subplots().plot([0.0, 1.0], y)
    ...     return figure_digest(fig)
    >>> line([0.0, 1.0]) == line([0.0, 1.0 + 1e-12]), line([0.0, 1.0]) == line([0.0, 1.001])
    (True, False)
    """
    import hashlib

    import numpy as np

    if not isinstance(digits, int) or isinstance(digits, bool) or digits < 1:
        raise ValueError(f"digits must be a positive integer, got {digits!r}")
    h = hashlib.sha256()

    def numbers(values: Any) -> None:
        # Vectorised: each number as (kind, mantissa rounded to ``digits`` significant
        # digits, decimal exponent); kinds 0 zero, 1 finite, 2 NaN, 3 +inf, 4 −inf.
        arr = np.ma.filled(np.ma.asarray(values, dtype=float), np.nan).ravel()
        kind = np.select([arr == 0, np.isfinite(arr), np.isnan(arr), arr > 0], [0, 1, 2, 3], 4)
        ok = kind == 1
        expo = np.zeros(arr.shape, dtype=np.int64)
        mant = np.zeros(arr.shape)
        e = np.floor(np.log10(np.abs(arr[ok])))
        m = np.round(arr[ok] / 10.0**e, digits - 1)
        carry = np.abs(m) >= 10.0
        e[carry] += 1
        m[carry] = np.round(m[carry] / 10.0, digits - 1)
        mant[ok], expo[ok] = m + 0.0, e.astype(np.int64)
        for part in (kind.astype(np.int8), mant, expo):
            h.update(np.ascontiguousarray(part).tobytes())
        h.update(b";")

    def words(*texts: str) -> None:
        h.update("|".join(texts).encode("utf-8"))
        h.update(b";")

    words(fig._suptitle.get_text() if fig._suptitle is not None else "")
    for ax in fig.axes:
        words(ax.get_title(), ax.get_xlabel(), ax.get_ylabel(), ax.get_xscale(), ax.get_yscale())
        numbers(ax.get_xlim())
        numbers(ax.get_ylim())
        for ln in ax.get_lines():
            numbers(ln.get_xydata())
            words(ln.get_label(), str(ln.get_linestyle()), str(ln.get_marker()))
        for coll in ax.collections:
            numbers(coll.get_offsets())
            for path in coll.get_paths():
                numbers(path.vertices)
        for img in ax.get_images():
            numbers(img.get_array())
        for patch in ax.patches:
            numbers(patch.get_path().vertices)
            numbers(patch.get_patch_transform().get_matrix())
        for text in ax.texts:
            words(text.get_text())
        legend = ax.get_legend()
        if legend is not None:
            words(*(t.get_text() for t in legend.get_texts()))
    return h.hexdigest()[:12]


class _ShownFigure:
    """The saved PNG, with alt text and a plain-text line naming the file and its digest."""

    def __init__(self, png: bytes, alt: str, text: str) -> None:
        self.png, self.alt, self.text = png, alt, text

    def __repr__(self) -> str:
        return self.text

    def _repr_mimebundle_(self, include: Any = None, exclude: Any = None) -> tuple[dict, dict]:
        import base64

        data = {"image/png": base64.b64encode(self.png).decode("ascii"), "text/plain": self.text}
        return data, {"image/png": {"alt": self.alt}}


def show_figure(
    fig: Figure,
    stem: str,
    *,
    alt: str,
    directory: str | os.PathLike[str] | None = None,
    dpi: float = DPI,
    digest: bool = True,
) -> list[Path]:
    """Save ``fig`` with :func:`save_figure` and display the saved PNG once, with alt text.

    This is how a notebook publishes a figure: the image shown in the notebook is the very
    PNG written to ``figures/``, byte for byte, and it carries ``alt`` as its text
    alternative (stored in the output's ``image/png`` metadata, which the HTML export turns
    into the ``alt`` attribute).  Its plain-text form names the file and the
    :func:`figure_digest` of what it plots, so that nbval, which compares text but not
    images, fails when the plotted data change.  The figure is then closed, so the inline
    backend does not show it a second time.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure to save and show.
    stem : str
        File name without extension, as for :func:`save_figure`.
    alt : str
        A sentence that says what the figure shows, for readers who cannot see it.  Must not
        be empty.
    directory : str or os.PathLike, optional
        Target folder, as for :func:`save_figure`.
    dpi : float, optional
        Resolution of the PNG.
    digest : bool, optional
        Print the data digest (default).  Pass ``False`` only for a figure whose data are
        round-off noise, which differs in the last bits between machines; the text then says
        so.

    Returns
    -------
    list of pathlib.Path
        The files written, PNG first, then PDF.

    Raises
    ------
    ValueError
        If ``alt`` is empty, or ``stem`` is not a plain file name.

    Examples
    --------
    >>> import tempfile
    >>> from matplotlib.figure import Figure
    >>> fig = Figure()
    >>> _ = fig.subplots().plot([0, 1], [0, 1])
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     paths = show_figure(fig, "line", alt="A straight line.", directory=tmp)
    ...     print([p.name for p in paths])
    figure line.png, data digest d162fa775cf5
    ['line.png', 'line.pdf']
    """
    if not isinstance(alt, str) or not alt.strip():
        raise ValueError("alt must be a non-empty sentence describing the figure")
    text = (f"figure {stem}.png, data digest {figure_digest(fig)}" if digest
            else f"figure {stem}.png (round-off data, no digest)")
    written = save_figure(fig, stem, directory, dpi=dpi)
    from IPython.display import display

    display(_ShownFigure(written[0].read_bytes(), alt.strip(), text))
    import matplotlib.pyplot as plt

    plt.close(fig)
    return written
