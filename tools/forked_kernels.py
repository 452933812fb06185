"""Notebook kernels forked from one warm process: ``python tools/forked_kernels.py run -- CMD``.

Every notebook of ``make workbook`` and ``make test`` starts a fresh ``python3`` kernel, and
each kernel first starts Python, imports ipykernel (0.6–0.8 s on the 2-core machine) and then
numpy, scipy, matplotlib, python-control and wavenb (1–2 s more).  Fifteen notebooks paid that
about 30 CPU-seconds a run, a quarter of the CPU of ``make workbook``.  Here one *kernel server*
imports all of it once, and each kernel is a ``fork`` of it: the same interpreter, the same
modules, already in memory.

Only the workbook's own tooling uses it, and only for the length of one command:

``run -- CMD ...``
    starts the server, then runs CMD with ``WAVENB_KERNEL_SERVER`` (the server's socket) set
    and with a ``python3`` kernel spec placed first on ``JUPYTER_PATH`` whose command is this
    script's ``launch``; stops the server when CMD ends and exits with CMD's status.  The
    notebook runner and nbval (``--nbval-kernel-name python3``) ask for that kernel by name.
``launch -f CONNECTION_FILE``
    the kernel command.  It hands the request (arguments, working directory, environment and
    its standard streams) to the server, which forks the kernel, and then stands in for that
    kernel towards the kernel manager: it forwards the manager's signals (interrupt,
    terminate) to it and exits with its exit status.  Without a server, or whenever the server
    declines, it *becomes* the ordinary kernel (``exec python -m ipykernel_launcher``), so the
    command is never worse than the kernel spec it replaces.
``serve SOCKET``
    the server itself (started by ``run``).

A forked kernel must behave as a fresh one, or the stored outputs would depend on how the
kernel was started.  So the server declines (and the launcher starts an ordinary kernel,
saying why on standard error) when the request's environment differs from the server's in
anything but the few variables listed in MAY_DIFFER: the kernel manager's, pytest's, make's
and the workbook's output mode.  A different ``PYTHONPATH``, ``make test-other-cpu``'s CPU
settings or any variable a preloaded module might have read at import all get ordinary
kernels.  So does a working directory with its own ``matplotlibrc``.  The child then takes the
request's environment, working directory and ``sys.argv`` as ``ipykernel_launcher`` would have
them (and the server's ``sys.path`` is already the launcher's), hands IPKernelApp the two
settings it reads from the environment at import, reseeds NumPy's global generator (Python's
``random`` reseeds itself after a fork), restores the default signal handlers and starts the
kernel.  A kernel exits when its launcher dies (a pipe from the launcher closes) and when the
server ends.  ``tests/test_forked_kernels.py`` checks this against an ordinary kernel; ``make
test`` (forked kernels) and ``make test-other-cpu`` (ordinary ones) check the same stored
outputs.
"""

from __future__ import annotations

import contextlib
import json
import os
import select
import signal
import socket
import sys

#: Environment variable naming the server's socket (set by ``run`` for CMD).  Set it to
#: ``off`` and ``run`` starts no server: CMD gets ordinary kernels.
SERVER_VARIABLE = "WAVENB_KERNEL_SERVER"
#: Environment variable naming the folder with the kernel spec (first on ``JUPYTER_PATH``; the
#: Makefile keeps it first when it sets ``JUPYTER_PATH`` itself, as in a sub-make).
SPECS_VARIABLE = "WAVENB_KERNEL_SPECS"
#: The only environment variables in which a kernel's request may differ from the server's:
#: what a kernel manager adds (``JPY_PARENT_PID``, which the child hands to the kernel as a
#: fresh one would read it), what pytest sets per test and worker (xdist also sets the
#: terminal size), what make and the shell pass to a recipe, and the workbook's output mode,
#: which wavenb reads only when it writes.  Any other difference gets an ordinary kernel.
MAY_DIFFER_PREFIXES = ("JPY_", "PYTEST_", "MAKE", "MFLAGS")
MAY_DIFFER = frozenset({"WAVENB_OUTPUTS", "SHLVL", "_", "PWD", "OLDPWD", "COLUMNS", "LINES"})
#: What the server imports before it forks: what the notebooks import, and the kernel itself.
PRELOAD = (
    "numpy", "scipy.linalg", "scipy.optimize", "scipy.signal", "scipy.integrate",
    "matplotlib", "matplotlib.figure", "matplotlib.backends.backend_agg",
    "sympy", "mpmath", "control",
    "wavenb", "wavenb.io", "wavenb.paper", "wavenb.paper.figures", "wavenb.plotting",
    "wavenb.reference", "wavenb.control.statespace", "wavenb.analysis.design_space",
    "IPython", "ipykernel.kernelapp", "ipykernel.ipkernel",
)
_INLINE = "module://matplotlib_inline.backend_inline"
_HERE = os.path.abspath(__file__)
_KERNEL_ARGV_PREFIX = ("-Xfrozen_modules=off",)


def _ordinary_kernel(args: list[str]) -> None:
    """Replace this process by the ordinary kernel (the spec's own command)."""
    os.execv(sys.executable, [sys.executable, *_KERNEL_ARGV_PREFIX, "-m", "ipykernel_launcher",
                              *args])


def _send(conn: socket.socket, message: dict, fds: list[int] = ()) -> None:
    data = json.dumps(message).encode() + b"\n"
    if fds:
        socket.send_fds(conn, [data], list(fds))
    else:
        conn.sendall(data)


def _receive(conn: socket.socket, maxfds: int = 0) -> tuple[dict | None, list[int]]:
    data, fds = b"", []
    while not data.endswith(b"\n"):
        chunk, more, _flags, _addr = socket.recv_fds(conn, 1 << 20, maxfds)
        fds += more
        if not chunk:
            return None, fds
        data += chunk
    return json.loads(data), fds


# --- launch: the kernel command -------------------------------------------------------------

def launch(args: list[str]) -> int:
    """Ask the server for a forked kernel and stand in for it; else become the ordinary one."""
    address = os.environ.get(SERVER_VARIABLE)
    if not address or address == "off":
        _ordinary_kernel(args)
    try:
        conn = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
        conn.connect(address)
    except OSError:
        _ordinary_kernel(args)
    alive_r, alive_w = os.pipe()  # the kernel exits when this process's end closes
    request = {"args": args, "cwd": os.getcwd(), "env": dict(os.environ)}
    try:
        _send(conn, request, [0, 1, 2, alive_r])
        reply, _ = _receive(conn)
    except OSError:  # the server ended before it answered
        reply = None
    os.close(alive_r)
    if not reply or "pid" not in reply:
        conn.close()
        why = (reply or {}).get("declined", "no answer")
        print(f"forked_kernels: an ordinary kernel ({why})", file=sys.stderr, flush=True)
        _ordinary_kernel(args)
    pid = reply["pid"]

    def forward(signum: int, frame: object) -> None:
        with contextlib.suppress(ProcessLookupError):
            os.kill(pid, signum)

    for name in ("SIGINT", "SIGTERM", "SIGHUP", "SIGQUIT", "SIGUSR1", "SIGUSR2"):
        signal.signal(getattr(signal, name), forward)
    parent = os.getppid()
    while True:
        try:
            ready, _, _ = select.select([conn], [], [], 0.5)
        except InterruptedError:
            continue
        if ready:
            try:
                status, _ = _receive(conn)
            except OSError:  # the server ended without a word
                status = None
            return int(status["exit"]) if status else 1
        if os.getppid() != parent:  # the kernel manager is gone: so is its kernel
            forward(signal.SIGTERM, None)
            return 1


# --- serve: the warm process that forks the kernels ------------------------------------------

def _declines(request: dict) -> str | None:
    """Why a forked kernel would not be a fresh one for ``request``, or None."""
    env, here = request["env"], os.environ
    for key in sorted(set(env) | set(here)):
        if (env.get(key) != here.get(key) and key not in MAY_DIFFER
                and not key.startswith(MAY_DIFFER_PREFIXES)):
            return f"{key} differs"
    if os.path.exists(os.path.join(request["cwd"], "matplotlibrc")):
        return "a matplotlibrc in the working directory"
    return None


def _become_kernel(request: dict, fds: list[int]) -> None:
    """In the forked child: take the request's process state and run the kernel; never return."""
    code = 1
    try:
        for target, fd in zip((0, 1, 2), fds[:3], strict=True):
            os.dup2(fd, target)
        alive = fds[3]
        for fd in fds[:3]:
            if fd > 2:
                os.close(fd)
        os.setsid()
        for name in ("SIGTERM", "SIGHUP", "SIGQUIT", "SIGUSR1", "SIGUSR2", "SIGCHLD"):
            signal.signal(getattr(signal, name), signal.SIG_DFL)
        signal.signal(signal.SIGINT, signal.default_int_handler)
        signal.set_wakeup_fd(-1)
        os.chdir(request["cwd"])
        os.environ.clear()
        os.environ.update(request["env"])
        import ipykernel_launcher

        sys.argv = [ipykernel_launcher.__file__, *request["args"]]
        if "numpy" in sys.modules:
            sys.modules["numpy"].random.seed()

        import threading

        def watch() -> None:
            os.read(alive, 1)  # returns at EOF: the launcher is gone
            os._exit(1)

        threading.Thread(target=watch, name="launcher-watch", daemon=True).start()
        from ipykernel import kernelapp

        # Two settings whose defaults IPKernelApp read from the environment when the server
        # imported it, given as the fresh kernel would have read them.
        inherited = {trait: int(os.environ.get(variable) or 0) for trait, variable in
                     (("parent_handle", "JPY_PARENT_PID"), ("interrupt", "JPY_INTERRUPT_EVENT"))}
        try:
            kernelapp.IPKernelApp.launch_instance(**inherited)
            code = 0
        except SystemExit as exc:
            code = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)
        import atexit

        atexit._run_exitfuncs()
    except BaseException:  # noqa: BLE001  (report, and never fall back into the server loop)
        import traceback

        traceback.print_exc()
    finally:
        try:
            sys.stdout.flush()
            sys.stderr.flush()
        finally:
            os._exit(code)


def serve(address: str, bound_fd: int) -> int:
    """Fork a kernel for every request on ``address`` until SIGTERM.

    The socket is bound first (``bound_fd`` is told), so the command can start at once; the
    requests that arrive while PRELOAD is imported wait in the socket's queue.
    """
    listener = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    listener.bind(address)
    listener.listen(64)
    os.write(bound_fd, b"bound\n")
    os.close(bound_fd)
    # sys.path as ipykernel_launcher leaves it, for the children to inherit: python -m puts the
    # working directory first and the launcher removes it; here this script's folder is first.
    del sys.path[0]
    lend_backend = "MPLBACKEND" not in os.environ
    if lend_backend:  # as ipykernel sets it before any import in the kernel
        os.environ["MPLBACKEND"] = _INLINE
    import importlib
    import threading

    for name in PRELOAD:
        try:
            importlib.import_module(name)
        except ImportError:
            pass
    unsafe = None
    if threading.active_count() != 1:  # forking would copy a thread's state, not the thread
        unsafe = f"the server's preloaded modules started threads: {threading.enumerate()}"
        print(f"forked_kernels: {unsafe}; ordinary kernels", file=sys.stderr)
    if lend_backend:
        del os.environ["MPLBACKEND"]  # requests are compared with what a kernel is given

    wake_r, wake_w = os.pipe()
    os.set_blocking(wake_w, False)
    signal.set_wakeup_fd(wake_w)
    signal.signal(signal.SIGCHLD, lambda *a: None)
    stopping = []
    signal.signal(signal.SIGTERM, lambda *a: stopping.append(1))
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the runner's command gets Ctrl-C, not us
    waiting: dict[int, socket.socket] = {}
    while not stopping:
        try:
            readable, _, _ = select.select([listener, wake_r], [], [])
        except InterruptedError:
            readable = []
        if wake_r in readable:
            os.read(wake_r, 4096)
        while waiting:
            try:
                pid, status = os.waitpid(-1, os.WNOHANG)
            except ChildProcessError:
                break
            if pid == 0:
                break
            conn = waiting.pop(pid, None)
            if conn is not None:
                try:
                    _send(conn, {"exit": os.waitstatus_to_exitcode(status)})
                except OSError:
                    pass
                conn.close()
        if listener in readable:
            # A launcher may die at any point of the exchange (its kernel manager gave up):
            # that loses its kernel, never the server and the other kernels.
            conn, _ = listener.accept()
            try:
                request, fds = _receive(conn, maxfds=4)
            except (OSError, ValueError):
                request, fds = None, []
            reason = unsafe or (None if request is None or len(fds) != 4 else _declines(request))
            if request is None or len(fds) != 4 or reason:
                with contextlib.suppress(OSError):
                    _send(conn, {"declined": reason or "bad request"})
                conn.close()
                for fd in fds:
                    os.close(fd)
                continue
            pid = os.fork()
            if pid == 0:
                listener.close()
                conn.close()
                os.close(wake_r)
                os.close(wake_w)
                for other in waiting.values():
                    other.close()
                _become_kernel(request, fds)
            for fd in fds:
                os.close(fd)
            waiting[pid] = conn
            try:
                _send(conn, {"pid": pid})
            except OSError:  # its launcher is gone already: so must the kernel be
                with contextlib.suppress(ProcessLookupError):
                    os.kill(pid, signal.SIGTERM)
    for pid in waiting:
        with contextlib.suppress(ProcessLookupError):
            os.kill(pid, signal.SIGTERM)
    return 0


# --- run: a command with the server beside it -----------------------------------------------

_SPEC = {
    "display_name": "Python 3 (ipykernel, forked from the workbook's kernel server)",
    "language": "python",
    "metadata": {"debugger": True},
    "kernel_protocol_version": "5.5",
}


def run(command: list[str]) -> int:
    """Run ``command`` with a kernel server beside it; return its exit status."""
    import subprocess
    import tempfile

    if os.environ.get(SERVER_VARIABLE) == "off":  # asked for ordinary kernels
        return subprocess.call(command)

    with tempfile.TemporaryDirectory(prefix="wavenb-kernels-") as tmp:
        address = os.path.join(tmp, "server.sock")
        specs = os.path.join(tmp, "jupyter")
        spec_dir = os.path.join(specs, "kernels", "python3")
        os.makedirs(spec_dir)
        spec = dict(_SPEC, argv=[sys.executable, "-S", _HERE, "launch", "-f",
                                 "{connection_file}"])
        with open(os.path.join(spec_dir, "kernel.json"), "w") as f:
            json.dump(spec, f, indent=1)
        env = dict(os.environ, **{SERVER_VARIABLE: address, SPECS_VARIABLE: specs})
        env["JUPYTER_PATH"] = os.pathsep.join([specs, *filter(None, [env.get("JUPYTER_PATH")])])
        bound_r, bound_w = os.pipe()
        server = subprocess.Popen(
            [sys.executable, *_KERNEL_ARGV_PREFIX, _HERE, "serve", address, str(bound_w)],
            pass_fds=[bound_w], start_new_session=True, env=env)
        os.close(bound_w)
        with os.fdopen(bound_r) as bound:
            started = bound.readline() == "bound\n"
        if not started:
            print("forked_kernels: the kernel server did not start; ordinary kernels",
                  file=sys.stderr)
            del env[SERVER_VARIABLE]  # the launcher then execs the ordinary kernel
        previous = signal.signal(signal.SIGINT, signal.SIG_IGN)  # CMD gets Ctrl-C and exits
        try:
            status = subprocess.call(command, env=env)
        finally:
            signal.signal(signal.SIGINT, previous)
            server.terminate()
            server.wait()
        return status


def main(argv: list[str]) -> int:
    if argv[:1] == ["launch"]:
        return launch(argv[1:])
    if argv[:1] == ["serve"] and len(argv) == 3:
        return serve(argv[1], int(argv[2]))
    if argv[:1] == ["run"] and argv[1:2] == ["--"] and len(argv) > 2:
        return run(argv[2:])
    print("usage: python tools/forked_kernels.py run -- COMMAND [ARG ...]", file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
