"""Tests for wavenb.io: exact CSV round trip, deterministic bytes, refusal, atomicity."""

from __future__ import annotations

import json
import os
import re
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from wavenb import io as wio
from wavenb import paper

EXTREMES = np.array(
    [
        0.0,
        -0.0,
        5e-324,  # smallest subnormal
        -5e-324,
        2.2250738585072014e-308,  # smallest normal
        1.7976931348623157e308,  # largest finite
        -1.7976931348623157e308,
        0.1,
        1.0 / 3.0,
        np.nextafter(1.0, 2.0),
        2.0**53 + 2.0,
        1e-300,
        123456789.12345679,
    ]
)


def _bits(a: np.ndarray) -> np.ndarray:
    return np.ascontiguousarray(a, dtype=np.float64).view(np.uint64)


def _files(directory: Path) -> list[str]:
    return sorted(p.name for p in directory.iterdir())


# ---------------------------------------------------------------------- CSV round trip


def test_csv_roundtrip_extremes_bit_exact(tmp_path: Path) -> None:
    path = tmp_path / "x.csv"
    wio.write_csv(path, {"a": EXTREMES, "b": EXTREMES[::-1].copy()})
    back = wio.read_csv(path)
    assert list(back) == ["a", "b"]
    np.testing.assert_array_equal(_bits(back["a"]), _bits(EXTREMES))
    np.testing.assert_array_equal(_bits(back["b"]), _bits(EXTREMES[::-1]))


def test_csv_roundtrip_random_bit_exact(tmp_path: Path) -> None:
    rng = np.random.default_rng(20240601)
    mantissa = rng.standard_normal(3000)
    exponent = rng.integers(-300, 300, size=3000)
    values = mantissa * 10.0 ** exponent.astype(float)
    assert np.all(np.isfinite(values))
    path = tmp_path / "r.csv"
    wio.write_csv(path, {"freq_hz": np.arange(3000.0), **wio.complex_columns("z", values * 1j)})
    back = wio.read_csv(path)
    np.testing.assert_array_equal(_bits(back["z_im"]), _bits(values))
    np.testing.assert_array_equal(back["z_re"], np.zeros(3000))


@given(
    arrays(
        np.float64,
        st.integers(0, 40),
        elements=st.floats(allow_nan=False, allow_infinity=False, width=64),
    )
)
def test_csv_roundtrip_hypothesis(values: np.ndarray) -> None:
    import tempfile

    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "h.csv"
        wio.write_csv(path, {"v": values})
        back = wio.read_csv(path)["v"]
    assert back.shape == values.shape
    np.testing.assert_array_equal(_bits(back), _bits(values))


def test_csv_header_and_exact_bytes(tmp_path: Path) -> None:
    path = tmp_path / "small.csv"
    wio.write_csv(path, {"freq_hz": [1.0, 10.0], "open_re": [0.1, -2.5e-12], "n": [3, 4]})
    assert path.read_bytes() == (
        b"freq_hz,open_re,n\n1,0.10000000000000001,3\n10,-2.4999999999999998e-12,4\n"
    )


def test_csv_bytes_deterministic(tmp_path: Path) -> None:
    cols = {"a": np.linspace(0.0, 1.0, 101), "b": np.geomspace(1.0, 1e4, 101)}
    wio.write_csv(tmp_path / "1.csv", cols)
    wio.write_csv(tmp_path / "2.csv", dict(cols))
    data = (tmp_path / "1.csv").read_bytes()
    assert data == (tmp_path / "2.csv").read_bytes()
    assert b"\r" not in data and data.endswith(b"\n")


def test_csv_column_order_is_mapping_order(tmp_path: Path) -> None:
    path = tmp_path / "o.csv"
    wio.write_csv(path, {"z": [1.0], "a": [2.0], "m": [3.0]})
    assert path.read_text().splitlines()[0] == "z,a,m"
    assert list(wio.read_csv(path)) == ["z", "a", "m"]


def test_complex_columns() -> None:
    z = np.array([1 + 2j, -3.5 - 0.25j])
    cols = wio.complex_columns("S11", z)
    assert list(cols) == ["S11_re", "S11_im"]
    np.testing.assert_array_equal(cols["S11_re"], [1.0, -3.5])
    np.testing.assert_array_equal(cols["S11_im"], [2.0, -0.25])
    assert cols["S11_re"].dtype == np.float64 and cols["S11_im"].dtype == np.float64


# ---------------------------------------------------------------------- CSV refusal


@pytest.mark.parametrize(
    ("columns", "bad"),
    [
        ({"f": [1.0, 2.0], "h": np.array([1 + 1j, 2 + 0j])}, "h"),
        ({"f": [1.0, 2.0], "h": np.array([1.0, 2.0], dtype=complex)}, "h"),
        ({"f": [1.0, np.nan]}, "f"),
        ({"f": [1.0, 2.0], "g": [np.inf, 0.0]}, "g"),
        ({"f": [1.0, 2.0], "g": [-np.inf, 0.0]}, "g"),
        ({"f": [1.0, 2.0], "g": [1.0, 2.0, 3.0]}, "g"),
        ({"f": [1.0, 2.0], "g": [1.0]}, "g"),
        ({"f": [[1.0, 2.0]]}, "f"),
        ({"f": ["a", "b"]}, "f"),
        ({"a,b": [1.0]}, "a,b"),
    ],
)
def test_csv_refuses_bad_columns(tmp_path: Path, columns: dict, bad: str) -> None:
    path = tmp_path / "bad.csv"
    with pytest.raises(ValueError, match=re.escape(repr(bad))):
        wio.write_csv(path, columns)
    assert not path.exists()
    assert _files(tmp_path) == []


def test_csv_refuses_empty_mapping(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match=r"write_csv needs a non-empty mapping of columns"):
        wio.write_csv(tmp_path / "e.csv", {})


def test_csv_refusal_leaves_old_file(tmp_path: Path) -> None:
    path = tmp_path / "keep.csv"
    wio.write_csv(path, {"a": [1.0]})
    before = path.read_bytes()
    with pytest.raises(ValueError, match=r"column 'a' has a non-finite value np\.float"):
        wio.write_csv(path, {"a": [np.nan]})
    assert path.read_bytes() == before
    assert _files(tmp_path) == ["keep.csv"]


def test_read_csv_rejects_ragged_rows(tmp_path: Path) -> None:
    path = tmp_path / "ragged.csv"
    path.write_text("a,b\n1,2\n3\n")
    with pytest.raises(ValueError, match=":3:"):
        wio.read_csv(path)


# ---------------------------------------------------------------------- atomicity


def test_atomic_write_creates_parents_and_replaces(tmp_path: Path) -> None:
    path = tmp_path / "deep" / "er" / "f.bin"
    wio.atomic_write_bytes(path, b"one")
    wio.atomic_write_bytes(path, b"two")
    assert path.read_bytes() == b"two"
    assert _files(path.parent) == ["f.bin"]


def test_atomic_write_keeps_permissions(tmp_path: Path) -> None:
    path = tmp_path / "p.txt"
    path.write_text("old")
    os.chmod(path, 0o640)
    wio.atomic_write_text(path, "new")
    assert path.stat().st_mode & 0o777 == 0o640
    umask = os.umask(0o022)
    os.umask(umask)
    fresh = wio.atomic_write_text(tmp_path / "fresh.txt", "x")
    assert fresh.stat().st_mode & 0o777 == 0o666 & ~umask


@pytest.mark.parametrize("failing", ["replace", "fsync"])
def test_atomic_write_failure_keeps_old_file(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, failing: str
) -> None:
    path = tmp_path / "data.csv"
    wio.write_csv(path, {"a": [1.0, 2.0]})
    before = path.read_bytes()

    def boom(*args: object, **kwargs: object) -> None:
        raise OSError("simulated failure")

    monkeypatch.setattr(wio.os, failing, boom)
    with pytest.raises(OSError, match="simulated"):
        wio.write_csv(path, {"a": [3.0, 4.0]})
    monkeypatch.undo()
    assert path.read_bytes() == before
    assert _files(tmp_path) == ["data.csv"]


def test_atomic_write_interrupt_keeps_old_file(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    path = tmp_path / "t.txt"
    wio.atomic_write_text(path, "old\n")

    def interrupt(*args: object, **kwargs: object) -> None:
        raise KeyboardInterrupt("simulated interrupt during os.replace")

    monkeypatch.setattr(wio.os, "replace", interrupt)
    with pytest.raises(KeyboardInterrupt, match=r"simulated interrupt during os\.replace"):
        wio.atomic_write_text(path, "new\n")
    monkeypatch.undo()
    assert path.read_text() == "old\n"
    assert _files(tmp_path) == ["t.txt"]


def test_atomic_write_text_no_newline_translation(tmp_path: Path) -> None:
    path = tmp_path / "n.txt"
    wio.atomic_write_text(path, "a\nb\r\nc")
    assert path.read_bytes() == b"a\nb\r\nc"


def test_atomic_write_rejects_wrong_types(tmp_path: Path) -> None:
    with pytest.raises(TypeError, match=r"data must be bytes, not str"):
        wio.atomic_write_bytes(tmp_path / "x", "text")  # type: ignore[arg-type]
    with pytest.raises(TypeError, match=r"text must be str, not bytes"):
        wio.atomic_write_text(tmp_path / "x", b"bytes")  # type: ignore[arg-type]
    assert _files(tmp_path) == []


# ---------------------------------------------------------------------- JSON


def test_json_roundtrip_and_format(tmp_path: Path) -> None:
    obj = {
        "fit": {"G": {"coefficient": 0.1 + 0.2, "exponent": 1.5}},
        "controller": {"gain": np.float64(1.2345678901234567e-3), "exponent": 1.5},
        "band": np.array([10.0, 1000.0]),
        "n": np.int64(7),
    }
    path = tmp_path / "model.json"
    wio.write_json(path, obj)
    text = path.read_text()
    assert text.endswith("}\n") and not text.endswith("\n\n")
    assert text.startswith('{\n  "fit": {\n    "G": {')
    back = wio.read_json(path)
    assert back["fit"]["G"]["coefficient"] == 0.1 + 0.2
    assert back["controller"]["gain"] == 1.2345678901234567e-3
    assert back["band"] == [10.0, 1000.0]
    assert back["n"] == 7
    assert list(back) == ["fit", "controller", "band", "n"]
    assert text == json.dumps(back, indent=2) + "\n"


@pytest.mark.parametrize(
    ("bad", "error"),
    [
        ({"x": object()}, TypeError),
        ({"x": 1 + 2j}, TypeError),
        ({"x": np.array([1j])}, TypeError),
        ({"x": float("nan")}, ValueError),
        ({"x": [float("inf")]}, ValueError),
        ({"x": np.array([np.nan])}, ValueError),
    ],
)
def test_json_failure_keeps_old_file(tmp_path: Path, bad: dict, error: type) -> None:
    path = tmp_path / "model.json"
    wio.write_json(path, {"ok": True})
    before = path.read_bytes()
    with pytest.raises(error, match=r"is not JSON serializable|not JSON compliant"):
        wio.write_json(path, bad)
    assert path.read_bytes() == before
    assert _files(tmp_path) == ["model.json"]


def test_read_json_rejects_nan(tmp_path: Path) -> None:
    path = tmp_path / "nan.json"
    path.write_text('{"x": NaN}\n')
    with pytest.raises(ValueError, match=r"non-finite JSON constant NaN is not allowed"):
        wio.read_json(path)


# ---------------------------------------------------------------------- paths


def test_repo_root_from_cwd(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    root = tmp_path / "checkout"
    (root / "src" / "wavenb").mkdir(parents=True)
    (root / "pyproject.toml").write_text("")
    sub = root / "notebooks" / "deeper"
    sub.mkdir(parents=True)
    monkeypatch.chdir(sub)
    assert paper.repo_root() == root.resolve()
    assert paper.data_path("fig6_frf.csv") == root.resolve() / "data" / "fig6_frf.csv"
    assert paper.figure_path("fig6_frf.png") == root.resolve() / "figures" / "fig6_frf.png"


def test_repo_root_falls_back_to_package(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    root = paper.repo_root()
    assert (root / "pyproject.toml").is_file()
    assert (root / "src" / "wavenb" / "io.py").is_file()


# ---------------------------------------------------------------------- streaming, links


def test_atomic_open_streams_and_writes_through_symlinks(tmp_path: Path) -> None:
    real = tmp_path / "real.csv"
    real.write_bytes(b"old\n")
    os.chmod(real, 0o640)
    link = tmp_path / "link.csv"
    link.symlink_to(real)
    with wio.atomic_open(link) as handle:
        for k in range(3):
            handle.write(f"{k}\n".encode())
        assert real.read_bytes() == b"old\n"  # nothing visible before the block ends
    assert link.is_symlink() and real.read_bytes() == b"0\n1\n2\n"
    assert real.stat().st_mode & 0o777 == 0o640
    assert _files(tmp_path) == ["link.csv", "real.csv"]


def test_atomic_open_failure_inside_the_block_keeps_old_file(tmp_path: Path) -> None:
    path = tmp_path / "f.csv"
    path.write_bytes(b"old\n")
    with pytest.raises(RuntimeError, match="half way"):
        with wio.atomic_open(path) as handle:
            handle.write(b"partial")
            raise RuntimeError("failed half way")
    assert path.read_bytes() == b"old\n" and _files(tmp_path) == ["f.csv"]


def test_atomic_open_refuses_a_directory_and_writes_devices_in_place(tmp_path: Path) -> None:
    with pytest.raises(IsADirectoryError, match="is a directory"):
        with wio.atomic_open(tmp_path):
            pass
    # A device is written in place, never replaced by a regular file (the old atomic write
    # turned /dev/null into a regular file when a test wrote "--out /dev/null").
    full = Path("/dev/full")
    assert full.is_char_device(), "this test needs Linux /dev/full"
    with pytest.raises(OSError, match="No space left on device"):
        with wio.atomic_open(full) as handle:
            handle.write(b"x" * 10)
            handle.flush()
    assert full.is_char_device()
