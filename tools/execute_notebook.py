"""Execute one notebook and replace it atomically.

Usage: ``python tools/execute_notebook.py NB.ipynb [--reproduced STAMP]``.

The notebook is executed in memory (a fresh ``python3`` kernel started in the notebook's
folder), its printed streams are coalesced so that the stored text does not depend on how a
kernel split it into messages, and only then is the result written: to a temporary file beside
the notebook, flushed to disk and renamed over it (:func:`wavenb.io.atomic_write_text`).  So a
failed cell, a full disk or Ctrl-C leaves the notebook exactly as it was, never half-written.

When the executed notebook is byte for byte the stored one, the file is left untouched (its
modification time too), and with ``--reproduced STAMP`` the file ``STAMP`` is touched: the
stored outputs were just reproduced exactly by a fresh kernel, which is what nbval would check
(more strictly: nbval compares sanitized text).  ``make workbook`` passes the notebook's nbval
stamp, so that ``make test`` after it does not execute the notebook a second time.

Exit status: 0 on success; 1 if a cell fails or the file cannot be written (one line on
stderr saying which); 130 on Ctrl-C.
"""

from __future__ import annotations

import contextlib
import os
import signal
import sys
import tempfile
import time
from pathlib import Path

USAGE = "usage: python tools/execute_notebook.py NOTEBOOK.ipynb [--reproduced STAMP]"


def execute(path: Path, timeout: int = 1200) -> tuple[float, bool]:
    """Execute ``path`` and write it back atomically.

    Returns the wall time in seconds and whether the executed notebook was byte for byte the
    stored one (then nothing was written).
    """
    import nbformat
    from nbconvert.preprocessors import CoalesceStreamsPreprocessor, ExecutePreprocessor
    from traitlets.config import Config

    from wavenb.io import atomic_write_text

    start = time.perf_counter()
    # The workbook writes every figure and data file, whatever the calling shell exported
    # (make test sets WAVENB_OUTPUTS=check for nbval, which writes none).
    os.environ["WAVENB_OUTPUTS"] = "write"
    stored = path.read_text(encoding="utf-8")
    nb = nbformat.reads(stored, as_version=4)
    # IPC transport (Unix sockets) rather than TCP on localhost: the kernel is local either
    # way, and over TCP ipykernel warns on every start that the traffic is unencrypted.
    # The sockets' path is absolute: the kernel runs in the notebook's folder, not ours.
    # The connection file goes there too, so that one folder holds all the kernel leaves in
    # the temporary folder; Ctrl-C removes it before exiting (_Interrupt.stop).
    with tempfile.TemporaryDirectory(prefix="wavenb-kernel-") as sockets:
        _INTERRUPT.folders.append(sockets)
        config = Config({"KernelManager": {
            "transport": "ipc", "ip": os.path.join(sockets, "kernel"),
            "connection_file": os.path.join(sockets, "kernel.json")}})
        runner = ExecutePreprocessor(timeout=timeout, kernel_name="python3",
                                     record_timing=False, config=config)
        try:
            runner.preprocess(nb, {"metadata": {"path": str(path.parent)}})
        finally:
            _INTERRUPT.folders.remove(sockets)
    CoalesceStreamsPreprocessor().preprocess(nb, {})
    # The same bytes as 'jupyter nbconvert --to notebook': nbformat's JSON and a final newline.
    # An interrupt during the write waits for it to finish (see _Interrupt).
    # A notebook that already holds these bytes is left untouched, time included (the writers
    # of wavenb.io never rewrite a file with its own content).
    text = nbformat.writes(nb) + "\n"
    with _INTERRUPT.deferred():
        atomic_write_text(path, text)
    return time.perf_counter() - start, text == stored


class _Interrupt:
    """Ctrl-C ends the runner at once, with exit status 130 and the notebook unchanged.

    Letting KeyboardInterrupt unwind through nbclient could hang: its kernel clean-up runs
    on the asyncio loop the interrupt had just broken (seen under load: no exit within 60 s).
    The notebook is written only at the very end, so stopping at once loses nothing.  The
    kernel, in the same process group, gets the same SIGINT, and exits by itself when it
    sees its parent gone.  During the final write the interrupt is held until the write
    has finished, so the notebook is never left half-written.
    """

    def __init__(self) -> None:
        self.path: Path | None = None
        self.pending = False
        self.writing = False
        self.folders: list[str] = []  # the kernel's temporary folders, removed on Ctrl-C

    def install(self, path: Path) -> None:
        self.path = path
        signal.signal(signal.SIGINT, self.handle)

    def handle(self, signum: int, frame: object) -> None:
        if self.writing:
            self.pending = True
            return
        self.stop("the notebook is unchanged")

    def stop(self, what: str) -> None:
        import shutil

        for folder in self.folders:  # os._exit skips the TemporaryDirectory's clean-up
            shutil.rmtree(folder, ignore_errors=True)
        print(f"execute_notebook: {self.path}: interrupted; {what}", file=sys.stderr, flush=True)
        os._exit(130)

    @contextlib.contextmanager
    def deferred(self):
        self.writing = True
        try:
            yield
        finally:
            self.writing = False
        if self.pending:
            self.stop("the notebook was written completely first")


_INTERRUPT = _Interrupt()


def main(argv: list[str]) -> int:
    stamp = None
    if len(argv) == 3 and argv[1] == "--reproduced":
        argv, stamp = argv[:1], Path(argv[2])
    if len(argv) != 1 or not argv[0].endswith(".ipynb"):
        print(USAGE, file=sys.stderr)
        return 2
    path = Path(argv[0])
    if not path.is_file():
        print(f"execute_notebook: {path}: no such notebook", file=sys.stderr)
        return 2
    _INTERRUPT.install(path)
    try:
        seconds, reproduced = execute(path)
    except KeyboardInterrupt:  # only if SIGINT's handler was replaced by someone else
        print(f"execute_notebook: {path}: interrupted; the notebook is unchanged", file=sys.stderr)
        return 130
    except Exception as exc:  # a failing cell or a failed write: say which, keep the file
        from nbclient.exceptions import CellExecutionError

        if isinstance(exc, CellExecutionError):
            print(str(exc), file=sys.stderr)
            print(f"execute_notebook: {path}: a cell failed; the notebook is unchanged",
                  file=sys.stderr)
        else:
            print(f"execute_notebook: {path}: {type(exc).__name__}: {exc}; "
                  "the notebook is unchanged", file=sys.stderr)
        return 1
    if reproduced:
        print(f"workbook: {path} executed in {seconds:.1f} s, its stored outputs reproduced "
              "byte for byte")
        if stamp is not None:
            stamp.parent.mkdir(parents=True, exist_ok=True)
            stamp.touch()
    else:
        print(f"workbook: {path} executed in {seconds:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
