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

from ._optional import needs
from .io import atomic_write_bytes, figure_directory, writes_outputs

with needs("plotting", "matplotlib", "plot"):
    import matplotlib as mpl
    from matplotlib.figure import Figure
    from matplotlib.layout_engine import TightLayoutEngine

__all__ = ["COARSE_GID", "DPI", "FIGURE_FORMATS", "ROUNDOFF_GID", "STYLE", "figure_digest",
           "save_figure", "show_figure", "tight_layout", "use_style"]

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


def _check_stem(stem: str) -> None:
    if not stem or stem != Path(stem).name or stem in {".", ".."}:
        raise ValueError(f"stem must be a plain file name without directories, got {stem!r}")
    if Path(stem).suffix.lower() in {f".{fmt}" for fmt in FIGURE_FORMATS}:
        raise ValueError(f"stem must not carry an extension, got {stem!r}")


def _figure_paths(stem: str, directory: str | os.PathLike[str] | None) -> list[Path]:
    """The files :func:`save_figure` writes for ``stem``, one per format, after checking it."""
    _check_stem(stem)
    folder = figure_directory() if directory is None else Path(directory)
    return [folder / f"{stem}.{fmt}" for fmt in FIGURE_FORMATS]


class _TightOnce(TightLayoutEngine):
    """A tight layout done once, at the figure's first draw or save (:func:`tight_layout`)."""

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self.done = False

    def execute(self, fig: Figure) -> None:
        """Lay ``fig`` out as ``fig.tight_layout()`` would, the first time only."""
        if not self.done:
            super().execute(fig)
            self.done = True


def tight_layout(fig: Figure, *, rect: tuple[float, float, float, float] | None = None
                 ) -> Figure:
    """Give ``fig`` a tight layout, computed when it is first drawn or saved.

    The same layout as ``fig.tight_layout(rect=rect)``, which is computed at once and costs as
    much as drawing the figure (2 s for the nine log-log panels of Figure 5): a figure that is
    only read, never drawn, as by :func:`figure_digest` under ``make test``'s check mode (the
    digest does not depend on the layout), then costs nothing for it.  The layout is computed
    once: later draws keep it, as after ``fig.tight_layout()``.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        A figure without a layout engine of its own.
    rect : tuple of 4 floats, optional
        ``(left, bottom, right, top)`` in figure coordinates that the axes fill (default the
        whole figure), as for ``Figure.tight_layout``.

    Returns
    -------
    matplotlib.figure.Figure
        ``fig``.

    Examples
    --------
    >>> import tempfile
    >>> from matplotlib.figure import Figure
    >>> from wavenb import plotting
    >>> fig = Figure()
    >>> ax = fig.subplots()
    >>> before = ax.get_position().bounds
    >>> _ = plotting.tight_layout(fig)
    >>> ax.get_position().bounds == before            # nothing is computed yet
    True
    >>> _ = plotting.save_figure(fig, "demo", tempfile.mkdtemp())
    >>> ax.get_position().bounds == before            # laid out when saved
    False
    """
    fig.set_layout_engine(_TightOnce(rect=(0, 0, 1, 1) if rect is None else rect))
    return fig


def _render(fig: Figure, fmt: str, dpi: float) -> bytes:
    """``fig`` as the bytes of a ``fmt`` file, drawn once.

    A layout engine's mere presence makes ``savefig`` draw the whole figure once more, without
    output, before the real draw: half the time of every save (1.3 s of 1.9 s for the nine
    log-log panels of Figure 5 as a PDF).  The placeholder that ``fig.tight_layout()`` leaves
    does nothing, and :func:`tight_layout`'s engine does nothing once it has laid the figure
    out (done here, first); for those two the engine is taken off during the save and put
    back after.  The bytes are those of a plain ``savefig`` (a test compares them).
    """
    from matplotlib.layout_engine import PlaceHolderLayoutEngine

    engine = fig.get_layout_engine()
    if isinstance(engine, _TightOnce):
        engine.execute(fig)
    idle = isinstance(engine, (PlaceHolderLayoutEngine, _TightOnce))
    buffer = io.BytesIO()
    try:
        if idle:
            fig._layout_engine = None  # no public way to clear an engine once set
        fig.savefig(buffer, format=fmt, dpi=dpi, metadata=dict(_METADATA[fmt]))
    finally:
        if idle:
            fig._layout_engine = engine
    return buffer.getvalue()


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
    paths = _figure_paths(stem, directory)
    return [atomic_write_bytes(path, _render(fig, fmt, dpi))
            for path, fmt in zip(paths, FIGURE_FORMATS, strict=True)]


#: The gid that marks an artist, or a whole axes, whose data are round-off noise (see
#: :func:`figure_digest`).
ROUNDOFF_GID = "roundoff"

#: The gid that marks an artist whose points move with round-off by more than the digest
#: resolution allows, though invisibly: an adaptively refined sampling, a curve through peaks
#: as sharp as the damping, an entry computed by cancellation (see :func:`figure_digest`).
COARSE_GID = "coarse"


#: Offset of the digest's rounding grid, in steps: the golden section, far from any fraction
#: with a small denominator.
_GRID_OFFSET = (5**0.5 - 1) / 2


def _path_vertices(collection: Any) -> Any:
    """The vertices of each path of ``collection``: a list of ``(V_i, 2)`` arrays, or, for a
    mesh (``QuadMesh``, one closed quadrilateral a cell), one ``(P, 5, 2)`` array.

    A mesh of P cells would otherwise be read as P ``Path`` objects (81 418 of them, 8 s of
    hashing, for notebook 09's space-time map); the quadrilaterals are formed here from the
    mesh coordinates in the order ``QuadMesh.get_paths`` gives them (a test checks this).
    """
    import numpy as np
    from matplotlib.collections import QuadMesh

    if isinstance(collection, QuadMesh):
        c = np.ma.getdata(collection.get_coordinates())
        corners = [c[:-1, :-1], c[:-1, 1:], c[1:, 1:], c[1:, :-1], c[:-1, :-1]]
        return np.concatenate(corners, axis=2).reshape(-1, 5, 2).astype(float)
    return [path.vertices for path in collection.get_paths()]


def figure_digest(fig: Figure, resolution: float = 1e-3) -> str:
    """A short hash of what ``fig`` shows: its data as placed in each axes, and its texts.

    Lines, collections (markers, shaded areas, meshes and their colours), images, patches,
    axis limits and scales, titles, axis labels, legend entries and annotations are read from
    every axes and hashed together.  Every point is first mapped to axes coordinates (the
    artist's own transform, then the inverse of ``ax.transAxes``: 0 and 1 are the axes'
    edges, on linear and log axes alike) and rounded to ``resolution`` of the axes, clipped
    to the band from -1 to 2 axes widths; colour values are taken through the artist's norm
    and rounded the same way; the limits are read in the scale's own space (decades on a log
    axis) and rounded to ``resolution`` of their span.  So the digest follows what is
    visible: two figures that look the same at ``resolution`` give the same digest, however
    the last bits of their data were rounded on the machine that computed them, while a
    changed curve, limit or label changes it.  Printed beside a figure in a notebook, it lets
    nbval, which does not compare images, notice a changed plot on any CPU.

    Data that *are* round-off (an error curve at 1e-16) differ between machines by factors,
    visibly; an artist whose gid is :data:`ROUNDOFF_GID` contributes only its kind and label,
    and an axes with that gid only its texts and scales (not its limits, which autoscaling
    takes from the noise).  A curve of a few thousand points whose points move by more than
    about ``1e-7`` of the axes between machines (still invisible) crosses a rounding boundary
    somewhere; an artist whose gid is :data:`COARSE_GID` contributes, besides its kind and
    label, only its bounding box within the axes, rounded to 20 times ``resolution``.  The
    notebook text says which curves are left out or coarsened.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure to read.
    resolution : float, optional
        Grid, as a fraction of the axes (or of a colour norm's range), to which positions and
        colour values are rounded before hashing; between 0 and 0.1.

    Returns
    -------
    str
        Twelve hexadecimal digits.

    Raises
    ------
    ValueError
        If ``resolution`` is not a number in (0, 0.1].

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> def line(y, yscale="linear", gid=None):
    ...     fig = Figure()
    ...     ax = fig.subplots()
    ...     ax.plot([1.0, 2.0, 3.0], y, gid=gid)
    ...     ax.set_yscale(yscale)
    ...     ax.set_ylim(1e-17, 10.0)
    ...     return figure_digest(fig)
    >>> line([1.0, 2.0, 3.0]) == line([1.0, 2.0, 3.0 * (1 + 1e-9)])
    True
    >>> line([1.0, 2.0, 3.0]) == line([1.0, 2.0, 3.1])
    False
    >>> line([1e-16, 2e-16, 1e-16], "log") == line([3e-16, 1e-16, 1e-16], "log")
    False
    >>> line([1e-16, 2e-16, 1e-16], "log", ROUNDOFF_GID) == line([3e-16, 1e-16, 1e-16], "log",
    ...                                                           ROUNDOFF_GID)
    True
    >>> line([1.0, 2.0, 3.0], gid=COARSE_GID) == line([1.0, 2.0004, 3.0], gid=COARSE_GID)
    True
    >>> line([1.0, 2.0, 3.0], gid=COARSE_GID) == line([1.0, 2.0, 4.0], gid=COARSE_GID)
    False
    """
    import hashlib

    import numpy as np

    if (isinstance(resolution, bool) or not isinstance(resolution, (int, float))
            or not 0.0 < resolution <= 0.1):
        raise ValueError(f"resolution must be a number in (0, 0.1], got {resolution!r}")
    h = hashlib.sha256()

    def quantised(arr: Any, clip: bool = True) -> tuple[Any, Any]:
        # Each number as (kind, integer grid index); kinds 0 finite, 1 NaN, 2 +inf, 3 -inf.
        # Finite values are clipped to [-1, 2] (what lies far outside the axes is not seen).
        kind = np.select([np.isfinite(arr), np.isnan(arr), arr > 0], [0, 1, 2], 3)
        grid = np.zeros(arr.shape, dtype=np.int64)
        ok = kind == 0
        kept = np.clip(arr[ok], -1.0, 2.0) if clip else arr[ok]
        # The grid is offset by an irrational fraction of a step, so that regular positions
        # (k/256 of a colour bar, 0.25 of the axes) never sit on a rounding boundary, where
        # round-off alone would decide between two grid points.
        grid[ok] = np.rint(kept / resolution + _GRID_OFFSET).astype(np.int64)
        return kind.astype(np.int8), grid

    def numbers(values: Any, scale: float = 1.0, clip: bool = True) -> None:
        arr = np.ma.filled(np.ma.asarray(values, dtype=float), np.nan).ravel() / scale
        for part in quantised(arr, clip):
            h.update(np.ascontiguousarray(part).tobytes())
        h.update(b";")

    def placed_rows(vertices: Any, transform: Any, ax: Any) -> None:
        # placed() of each of the P equal-length vertex lists in vertices (P, V, 2), in one
        # transform and one hash update: the hash is fed the same bytes, in the same order,
        # as P calls of placed() would feed it (a streaming hash cannot tell the difference).
        rows = vertices.shape[0]
        with np.errstate(all="ignore"):
            axes_xy = (transform + ax.transAxes.inverted()).transform(vertices.reshape(-1, 2))
        kind, grid = (part.reshape(rows, -1) for part in quantised(axes_xy.ravel()))
        record = np.concatenate([kind.view(np.uint8), grid.view(np.uint8),
                                 np.full((rows, 1), ord(";"), dtype=np.uint8)], axis=1)
        h.update(record.tobytes())

    def words(*texts: str) -> None:
        h.update("|".join(texts).encode("utf-8"))
        h.update(b";")

    def placed(xy: Any, transform: Any, ax: Any, coarse: bool = False) -> None:
        pts = np.ma.filled(np.ma.asarray(xy, dtype=float), np.nan).reshape(-1, 2)
        with np.errstate(all="ignore"):
            axes_xy = (transform + ax.transAxes.inverted()).transform(pts)
        if coarse:  # the bounding box of what lies within the axes
            inside = np.clip(axes_xy[np.all(np.isfinite(axes_xy), axis=1)], 0.0, 1.0)
            box = (np.concatenate([inside.min(axis=0), inside.max(axis=0)]) if inside.size
                   else np.full(4, np.nan))
            numbers(box, scale=20.0)
        else:
            numbers(axes_xy)

    def limits(lo_hi: Any, axis: Any) -> None:
        with np.errstate(all="ignore"):
            lo, hi = axis.get_transform().transform(np.asarray(lo_hi, dtype=float))
        span = abs(hi - lo) if np.isfinite(hi - lo) and hi != lo else 1.0
        numbers([lo, hi], scale=span)

    def colours(artist: Any) -> None:
        arr = artist.get_array()
        if arr is not None:
            with np.errstate(all="ignore"):
                numbers(artist.norm(np.ma.masked_invalid(np.ma.asarray(arr, dtype=float))))

    def roundoff(artist: Any) -> bool:
        return artist.get_gid() == ROUNDOFF_GID

    words(fig._suptitle.get_text() if fig._suptitle is not None else "")
    for ax in fig.axes:
        words(ax.get_title(), ax.get_xlabel(), ax.get_ylabel(), ax.get_xscale(), ax.get_yscale())
        if roundoff(ax):
            words(ROUNDOFF_GID, *(ln.get_label() for ln in ax.get_lines()))
        else:
            limits(ax.get_xlim(), ax.xaxis)
            limits(ax.get_ylim(), ax.yaxis)
            for ln in ax.get_lines():
                words(ln.get_label(), str(ln.get_linestyle()), str(ln.get_marker()),
                      str(ln.get_gid()))
                if not roundoff(ln):
                    placed(ln.get_xydata(), ln.get_transform(), ax, ln.get_gid() == COARSE_GID)
            for coll in ax.collections:
                words(type(coll).__name__, str(coll.get_label()))
                if roundoff(coll):
                    words(ROUNDOFF_GID)
                    continue
                if coll.get_transform().contains_branch(ax.transData):
                    # areas, meshes, line sets: in data units, path by path
                    vertices = _path_vertices(coll)
                    if isinstance(vertices, np.ndarray):
                        placed_rows(vertices, coll.get_transform(), ax)
                    else:
                        for xy in vertices:
                            placed(xy, coll.get_transform(), ax)
                else:  # markers: shapes in points, placed at offsets in data units
                    placed(coll.get_offsets(), coll.get_offset_transform(), ax)
                    for path in coll.get_paths():
                        numbers(path.vertices, clip=False)
                    numbers(coll.get_sizes(), clip=False)
                colours(coll)
            for img in ax.get_images():
                words(type(img).__name__)
                if roundoff(img):
                    words(ROUNDOFF_GID)
                    continue
                x0, x1, y0, y1 = img.get_extent()
                placed([[x0, y0], [x1, y1]], img.get_transform(), ax)
                colours(img)
            for patch in ax.patches:
                if not roundoff(patch):
                    placed(patch.get_path().vertices, patch.get_transform(), ax)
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

    With the environment variable ``WAVENB_OUTPUTS=check`` (``make test`` sets it for nbval;
    see :func:`wavenb.io.writes_outputs`), nothing is rendered or written: the text line is
    computed as always, from the figure's data, and the image shown is the PNG already in
    the folder.  Re-rendering some forty
    figures as PNG and PDF was about half of nbval's time, and nbval compares only the text.
    ``make workbook`` renders and writes every figure.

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
        Print the data digest (default).  Pass ``False`` only for a figure all of whose data
        are round-off noise, which differs visibly between machines; the text then says so.
        Where only some curves are round-off, give them the gid :data:`ROUNDOFF_GID` instead
        (see :func:`figure_digest`).

    Returns
    -------
    list of pathlib.Path
        The files written, PNG first, then PDF (in ``check`` mode, the files it would write).

    Raises
    ------
    ValueError
        If ``alt`` is empty, ``stem`` is not a plain file name, or ``WAVENB_OUTPUTS`` is set
        to something other than ``write`` or ``check``.

    Examples
    --------
    >>> import tempfile
    >>> from matplotlib.figure import Figure
    >>> fig = Figure()
    >>> _ = fig.subplots().plot([0, 1], [0, 1])
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     paths = show_figure(fig, "line", alt="A straight line.", directory=tmp)
    ...     print([p.name for p in paths])
    figure line.png, data digest 227d15f4cd56
    ['line.png', 'line.pdf']
    """
    if not isinstance(alt, str) or not alt.strip():
        raise ValueError("alt must be a non-empty sentence describing the figure")
    text = (f"figure {stem}.png, data digest {figure_digest(fig)}" if digest
            else f"figure {stem}.png (round-off data, no digest)")
    if not writes_outputs():
        written = _figure_paths(stem, directory)
        png = written[0].read_bytes() if written[0].exists() else _render(fig, "png", dpi)
    else:
        written = save_figure(fig, stem, directory, dpi=dpi)
        png = written[0].read_bytes()
    from IPython.display import display

    display(_ShownFigure(png, alt.strip(), text))
    import matplotlib.pyplot as plt

    plt.close(fig)
    return written
