"""Tests for wavenb.figures: style and byte-identical PNG/PDF output."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap
from pathlib import Path

import matplotlib
import matplotlib.pyplot as plt
import numpy as np
import pytest
from matplotlib.figure import Figure

from wavenb import io as wio
from wavenb import plotting

matplotlib.use("Agg")


def _small_figure() -> Figure:
    """Two small panels with titles and labels: enough for a layout to move them."""
    fig = Figure(figsize=(2.4, 2.0))
    top, bottom = fig.subplots(2, 1)
    top.plot([1.0, 2.0, 3.0], [3.0, 1.0, 2.0])
    top.set_title("a title")
    bottom.semilogy([1.0, 2.0, 3.0], [1.0, 10.0, 100.0])
    bottom.set_xlabel("x label")
    bottom.set_ylabel("y")
    return fig


def _make_figure() -> plt.Figure:
    """The style's fonts, a legend, mathtext and non-ASCII text, on log axes; small (two
    decades, 40 points), since each save draws it again."""
    plotting.use_style()
    fig, (ax1, ax2) = plt.subplots(2, 1, sharex=True, figsize=(3.2, 2.4))
    f = np.geomspace(1.0, 100.0, 40)
    h = 1.0 / (1.0 - (f / 30.0) ** 2 + 0.02j * f / 30.0)
    ax1.loglog(f, np.abs(h), label=r"$|y_0/f|$")
    ax1.legend()
    ax2.semilogx(f, np.degrees(np.angle(h)))
    ax2.set_xlabel("frequency / Hz  (µ, −, ω)")
    ax1.set_title("Receptance")
    return fig


def test_use_style_sets_deterministic_params() -> None:
    plotting.use_style()
    rc = matplotlib.rcParams
    assert rc["font.sans-serif"][0] == "DejaVu Sans"
    assert rc["svg.hashsalt"] == plotting.STYLE["svg.hashsalt"]
    assert rc["figure.dpi"] == 150 and rc["savefig.dpi"] == 150
    assert rc["pdf.compression"] == plotting.STYLE["pdf.compression"]


def test_save_figure_writes_png_and_pdf_byte_identical_in_process(tmp_path: Path) -> None:
    # One figure saved twice, and the same figure built again: the same bytes each time, and
    # files that name no software, carry no date and leave nothing else behind.
    fig = _make_figure()
    try:
        paths = plotting.save_figure(fig, "demo", tmp_path / "out")
        first = [p.read_bytes() for p in paths]
        second = [p.read_bytes() for p in plotting.save_figure(fig, "demo", tmp_path / "out")]
    finally:
        plt.close(fig)
    assert paths == [tmp_path / "out" / "demo.png", tmp_path / "out" / "demo.pdf"]
    png, pdf = first
    assert png.startswith(b"\x89PNG\r\n\x1a\n")
    assert pdf.startswith(b"%PDF-")
    assert b"Software" not in png and b"matplotlib" not in png.lower()
    assert b"/CreationDate" not in pdf and b"/Producer" not in pdf and b"/Creator" not in pdf
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == ["demo.pdf", "demo.png"]
    fig = _make_figure()
    try:
        third = [p.read_bytes() for p in plotting.save_figure(fig, "b", tmp_path)]
    finally:
        plt.close(fig)
    assert first == second
    assert first == third


_SCRIPT = textwrap.dedent(
    """
    import sys
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    from wavenb import plotting

    plotting.use_style()
    fig, ax = plt.subplots(figsize=(3.2, 2.4))
    f = np.geomspace(1.0, 100.0, 30)
    ax.loglog(f, 1.0 / np.abs(1.0 - (f / 25.0) ** 2 + 1e-3j), label="open")
    ax.set_xlabel("frequency / Hz")
    ax.set_ylabel(r"$|y_0/f|$ / m N$^{-1}$")
    ax.legend()
    plotting.save_figure(fig, "proc", sys.argv[1])
    plt.close(fig)
    """
)


def test_save_figure_byte_identical_across_processes(tmp_path: Path, monkeypatch) -> None:
    # The same script in another process, with another hash seed and no SOURCE_DATE_EPOCH,
    # and in this one (matplotlib's defaults restored, as a fresh process has them).
    env = dict(os.environ, PYTHONHASHSEED="1" if os.environ.get("PYTHONHASHSEED") != "1"
               else "2", MPLBACKEND="Agg")
    env.pop("SOURCE_DATE_EPOCH", None)
    subprocess.run([sys.executable, "-c", _SCRIPT, str(tmp_path / "there")], check=True,
                   env=env)
    monkeypatch.setattr(sys, "argv", ["-c", str(tmp_path / "here")])
    with matplotlib.rc_context():
        matplotlib.rcdefaults()
        exec(compile(_SCRIPT, "<script>", "exec"), {"__name__": "__script__"})
    for ext in ("png", "pdf"):
        there, here = ((tmp_path / d / f"proc.{ext}").read_bytes() for d in ("there", "here"))
        assert there == here, ext


@pytest.mark.parametrize("stem", ["", "a/b", "../x", "fig.png", "fig.PDF", "."])
def test_save_figure_rejects_bad_stem(tmp_path: Path, stem: str) -> None:
    fig = plt.figure()
    try:
        with pytest.raises(ValueError, match=r"stem must be a plain file name|stem must not carry"):
            plotting.save_figure(fig, stem, tmp_path)
    finally:
        plt.close(fig)
    assert list(tmp_path.iterdir()) == []


def test_save_figure_needs_a_directory_without_the_paper_layer(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """plotting knows no repository: with no figure directory set, save_figure asks for one;
    wavenb.io.set_figure_directory (a path or a function) says where figures go."""
    from wavenb import io

    monkeypatch.setattr(io, "_FIGURE_DIRECTORY", None)
    fig = plt.figure()
    try:
        with pytest.raises(ValueError, match=r"^directory: none given and no figure directory"):
            plotting.save_figure(fig, "nowhere")
        io.set_figure_directory(tmp_path / "set")
        assert plotting.save_figure(fig, "a")[0] == tmp_path / "set" / "a.png"
        io.set_figure_directory(lambda: tmp_path / "late")
        assert plotting.save_figure(fig, "b")[0] == tmp_path / "late" / "b.png"
        with pytest.raises(ValueError, match=r"^directory must be a path, a function"):
            io.set_figure_directory(3)
    finally:
        plt.close(fig)


def test_save_figure_default_directory(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Importing the paper layer makes figures/ under the repository root the default."""
    import importlib

    from wavenb import io, paper

    monkeypatch.setattr(io, "_FIGURE_DIRECTORY", None)
    importlib.reload(paper)  # its import sets the default
    root = tmp_path / "checkout"
    (root / "src" / "wavenb").mkdir(parents=True)
    (root / "pyproject.toml").write_text("")
    monkeypatch.chdir(root)
    fig = plt.figure()
    try:
        paths = plotting.save_figure(fig, "default")
    finally:
        plt.close(fig)
    assert paths[0] == root.resolve() / "figures" / "default.png"
    assert paths[1].is_file()


def test_show_figure_in_check_mode_writes_nothing_and_shows_the_stored_png(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture) -> None:
    monkeypatch.setenv(wio.OUTPUTS_VARIABLE, "write")
    fig = _small_figure()
    written = plotting.show_figure(fig, "shown", alt="A demo.", directory=tmp_path)
    stored = [p.read_bytes() for p in written]
    line = capsys.readouterr().out
    (tmp_path / "shown.pdf").unlink()
    monkeypatch.setenv(wio.OUTPUTS_VARIABLE, "check")
    fig = _small_figure()
    again = plotting.show_figure(fig, "shown", alt="A demo.", directory=tmp_path)
    assert again == written
    assert capsys.readouterr().out == line  # the same text, digest included
    assert not (tmp_path / "shown.pdf").exists()  # nothing written
    assert (tmp_path / "shown.png").read_bytes() == stored[0]
    # a figure never written is rendered in memory for display, and still not written
    fig = _small_figure()
    plotting.show_figure(fig, "never", alt="A demo.", directory=tmp_path)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["shown.png"]


def test_show_figure_refuses_an_unknown_figures_mode(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv(wio.OUTPUTS_VARIABLE, "skip")
    fig = _make_figure()
    try:
        with pytest.raises(ValueError, match=r"WAVENB_OUTPUTS must be 'write', 'check' or unset"):
            plotting.show_figure(fig, "x", alt="A demo.", directory=tmp_path)
    finally:
        plt.close(fig)
    assert list(tmp_path.iterdir()) == []


def test_a_tight_layout_figure_is_saved_as_savefig_would_save_it(tmp_path: Path) -> None:
    # save_figure skips savefig's extra draw for the placeholder engine tight_layout leaves;
    # the files must be those of a plain savefig, and the engine must be back afterwards.
    from matplotlib.layout_engine import PlaceHolderLayoutEngine

    fig = _small_figure()
    fig.tight_layout()
    engine = fig.get_layout_engine()
    assert isinstance(engine, PlaceHolderLayoutEngine)
    paths = plotting.save_figure(fig, "tight", tmp_path)
    assert fig.get_layout_engine() is engine
    for path, fmt in zip(paths, plotting.FIGURE_FORMATS, strict=True):
        plain = tmp_path / f"plain.{fmt}"
        fig.savefig(plain, format=fmt, dpi=plotting.DPI, metadata=dict(plotting._METADATA[fmt]))
        assert path.read_bytes() == plain.read_bytes(), fmt


@pytest.mark.parametrize("rect", [None, (0.0, 0.04, 1.0, 1.0)])
def test_deferred_tight_layout_is_the_tight_layout(tmp_path: Path, rect) -> None:
    # plotting.tight_layout lays the figure out at its first save, exactly as an immediate
    # fig.tight_layout() would have (same files), and costs nothing until then.
    now, later = _small_figure(), _small_figure()
    now.tight_layout(**({} if rect is None else {"rect": rect}))
    before = [ax.get_position().bounds for ax in later.axes]
    assert plotting.tight_layout(later, rect=rect) is later
    assert [ax.get_position().bounds for ax in later.axes] == before
    a = plotting.save_figure(now, "now", tmp_path)
    b = plotting.save_figure(later, "later", tmp_path)
    assert [ax.get_position().bounds for ax in later.axes] != before
    for pa, pb in zip(a, b, strict=True):
        assert pa.read_bytes() == pb.read_bytes(), pa.suffix
    # a second save keeps the layout (done once)
    c = plotting.save_figure(later, "again", tmp_path)
    assert [p.read_bytes() for p in c] == [p.read_bytes() for p in b]
