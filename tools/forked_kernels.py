"""Kernels and pytest workers forked from warm processes: ``forked_kernels.py run -- CMD``.

Every notebook of ``make workbook`` and ``make test`` starts a fresh ``python3`` kernel, and
each kernel first starts Python, imports ipykernel (0.6–0.8 s on the 2-core machine) and then
numpy, scipy, matplotlib, python-control and wavenb (1–2 s more).  Fifteen notebooks paid that
about 30 CPU-seconds a run, a quarter of the CPU of ``make workbook``.  Here one *kernel server*
imports all of it once, and each kernel is a ``fork`` of it: the same interpreter, the same
modules, already in memory.  ``make test``'s pytest workers paid the same again (4 s each for
the tests' imports), and are forked the same way from a second server.

Only the workbook's own tooling uses it, and only for the length of one command:

``run [--workers] -- CMD ...``
    starts the kernel server, then runs CMD with ``WAVENB_KERNEL_SERVER`` (the server's socket)
    set and with a ``python3`` kernel spec placed first on ``JUPYTER_PATH`` whose command is
    this script's ``launch``; stops the server when CMD ends and exits with CMD's status.  The
    notebook runner and nbval (``--nbval-kernel-name python3``) ask for that kernel by name.
    With ``--workers`` it also starts the workers' server (``WAVENB_WORKER_SERVER``).
``launch -f CONNECTION_FILE``
    the kernel command.  It hands the request (arguments, working directory, environment and
    its standard streams) to the server, which forks the kernel, and then stands in for that
    kernel towards the kernel manager: it forwards the manager's signals (interrupt,
    terminate) to it and exits with its exit status.  Without a server, or whenever the server
    declines, it *becomes* the ordinary kernel (``exec python -m ipykernel_launcher``), so the
    command is never worse than the kernel spec it replaces.
``worker -u -c CODE``
    the same for a pytest worker: pytest-xdist starts a worker as ``PYTHON -u -c CODE`` and
    talks to it over its standard streams, and ``--tx N*popen//python=...`` (the Makefile's
    ``TEST_TX``) names this command as PYTHON.  The ordinary worker is ``exec python -u -c CODE``.
``serve SOCKET FD [worker]``
    a server itself (started by ``run``).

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
server ends.  A worker is held to the same rules, and to two more: it must be asked for from
the server's working directory (``python -c`` puts that first on ``sys.path``, where the
server found its imports), and the server preloads nothing of pytest's plugins, whose modules
pytest must import itself to rewrite their asserts.
The servers also decline if their imports started a thread or raised a warning (which a fresh
process would have shown), and they keep the warning filters those imports installed.
``tests/test_forked_kernels.py`` checks all of this against ordinary kernels and workers;
``make test`` (forked kernels and workers) and ``make test-other-cpu`` (ordinary ones) check
the same stored outputs.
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
#: Environment variable naming the pytest workers' server's socket (set by ``run --workers``).
WORKER_SERVER_VARIABLE = "WAVENB_WORKER_SERVER"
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
#: What the pytest workers' server imports: what the tests import, without pytest and its
#: plugins (whose modules pytest must import itself, to rewrite their asserts).
WORKER_PRELOAD = (
    "numpy", "scipy.linalg", "scipy.optimize", "scipy.signal", "scipy.integrate",
    "scipy.stats", "matplotlib", "matplotlib.pyplot", "matplotlib.backends.backend_agg",
    "matplotlib.backends.backend_pdf", "sympy", "mpmath", "control",
    "wavenb", "wavenb.io", "wavenb.paper", "wavenb.paper.figures", "wavenb.plotting",
    "wavenb.reference", "wavenb.control.statespace", "wavenb.analysis.design_space",
    "wavenb.analysis.studies", "nbformat", "pytest", "execnet",
)
_INLINE = "module://matplotlib_inline.backend_inline"
_HERE = os.path.abspath(__file__)
_KERNEL_ARGV_PREFIX = ("-Xfrozen_modules=off",)


def _ordinary_kernel(args: list[str]) -> None:
    """Replace this process by the ordinary kernel (the spec's own command)."""
    os.execv(sys.executable, [sys.executable, *_KERNEL_ARGV_PREFIX, "-m", "ipykernel_launcher",
                              *args])


def _ordinary_worker(args: list[str]) -> None:
    """Replace this process by the ordinary pytest worker (``python -u -c CODE``)."""
    os.execv(sys.executable, [sys.executable, *args])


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

def launch(args: list[str], worker: bool = False) -> int:
    """Ask the server for a forked kernel and stand in for it; else become the ordinary one.

    With ``worker``, the same for a pytest worker, from the workers' server.
    """
    ordinary = _ordinary_worker if worker else _ordinary_kernel
    address = os.environ.get(WORKER_SERVER_VARIABLE if worker else SERVER_VARIABLE)
    if not address or address == "off":
        ordinary(args)
    try:
        conn = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
        conn.connect(address)
    except OSError:
        ordinary(args)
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
        what = "pytest worker" if worker else "kernel"
        print(f"forked_kernels: an ordinary {what} ({why})", file=sys.stderr, flush=True)
        ordinary(args)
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

def _declines(request: dict, worker: bool) -> str | None:
    """Why a forked kernel (or worker) would not be a fresh one for ``request``, or None."""
    env, here = request["env"], os.environ
    for key in sorted(set(env) | set(here)):
        if (env.get(key) != here.get(key) and key not in MAY_DIFFER
                and not key.startswith(MAY_DIFFER_PREFIXES)):
            return f"{key} differs"
    if worker:
        # python -c puts the working directory first on sys.path: the server's, when it
        # imported the preloaded modules
        if request["cwd"] != os.getcwd():
            return "another working directory"
        args = request["args"]
        if len(args) != 3 or args[:2] != ["-u", "-c"]:
            return "arguments other than -u -c CODE"
    elif os.path.exists(os.path.join(request["cwd"], "matplotlibrc")):
        return "a matplotlibrc in the working directory"
    return None


def _take_over(request: dict, fds: list[int]) -> None:
    """In the forked child: take the request's streams, signals, directory and environment."""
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
    if "numpy" in sys.modules:
        sys.modules["numpy"].random.seed()

    import threading

    def watch() -> None:
        os.read(alive, 1)  # returns at EOF: the launcher is gone
        os._exit(1)

    threading.Thread(target=watch, name="launcher-watch", daemon=True).start()


def _exit_code(exc: SystemExit) -> int:
    return exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)


def _run_child(request: dict, fds: list[int], main) -> None:
    """In the forked child: take the request's process state, run ``main()`` and exit with the
    status a fresh process would have (0, or its ``SystemExit``'s); never return."""
    code = 1
    try:
        _take_over(request, fds)
        try:
            main()
            code = 0
        except SystemExit as exc:
            code = _exit_code(exc)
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


def _become_kernel(request: dict, fds: list[int]) -> None:
    """In the forked child: run the kernel (``python -m ipykernel_launcher ARGS``)."""

    def main() -> None:
        import ipykernel_launcher

        sys.argv = [ipykernel_launcher.__file__, *request["args"]]
        from ipykernel import kernelapp

        # Two settings whose defaults IPKernelApp read from the environment when the server
        # imported it, given as the fresh kernel would have read them.
        inherited = {trait: int(os.environ.get(variable) or 0) for trait, variable in
                     (("parent_handle", "JPY_PARENT_PID"), ("interrupt", "JPY_INTERRUPT_EVENT"))}
        kernelapp.IPKernelApp.launch_instance(**inherited)

    _run_child(request, fds, main)


def _become_worker(request: dict, fds: list[int]) -> None:
    """In the forked child: run ``python -u -c CODE`` (a pytest worker)."""

    def main() -> None:
        import importlib.machinery
        import types

        source = request["args"][2]
        sys.argv = ["-c"]
        main_module = types.ModuleType("__main__")  # __main__ as python -c makes it
        main_module.__dict__.update(__builtins__=__builtins__, __annotations__={},
                                    __loader__=importlib.machinery.BuiltinImporter)
        sys.modules["__main__"] = main_module
        exec(compile(source, "<string>", "exec"), main_module.__dict__)

    _run_child(request, fds, main)


def serve(address: str, bound_fd: int, worker: bool = False) -> int:
    """Fork a kernel (with ``worker``, a pytest worker) for every request on ``address``.

    Runs until SIGTERM.  The socket is bound first (``bound_fd`` is told), so the command can
    start at once; the requests that arrive while PRELOAD is imported wait in the socket's
    queue.
    """
    listener = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    listener.bind(address)
    listener.listen(64)
    os.write(bound_fd, b"bound\n")
    os.close(bound_fd)
    # sys.path as the fresh process has it, for the children to inherit; here this script's
    # folder is first.  ipykernel_launcher (python -m) leaves the working directory off it;
    # python -c puts it first, as ''.
    if worker:
        sys.path[0] = ""
    else:
        del sys.path[0]
    lend_backend = not worker and "MPLBACKEND" not in os.environ
    if lend_backend:  # as ipykernel sets it before any import in the kernel
        os.environ["MPLBACKEND"] = _INLINE
    import importlib
    import threading
    import warnings

    with warnings.catch_warnings(record=True) as warned:
        warnings.simplefilter("always")  # a fresh process would show them (pytest does)
        always = warnings.filters[0]
        for name in WORKER_PRELOAD if worker else PRELOAD:
            try:
                importlib.import_module(name)
            except ImportError:
                pass
        # the filters the imports installed (numpy's, for one), which the children must keep
        installed = [f for f in warnings.filters if f is not always]
    warnings.filters[:] = installed
    warnings._filters_mutated()
    unsafe = None
    if threading.active_count() != 1:  # forking would copy a thread's state, not the thread
        unsafe = f"the server's preloaded modules started threads: {threading.enumerate()}"
    elif warned:  # the children would not show them
        unsafe = f"the server's preloaded modules warned: {warned[0].message}"
    if unsafe:
        print(f"forked_kernels: {unsafe}; ordinary {'workers' if worker else 'kernels'}",
              file=sys.stderr)
    if lend_backend:
        del os.environ["MPLBACKEND"]  # requests are compared with what a kernel is given
    # What the imports left (some 300 000 objects) lives as long as a child does: frozen out of
    # the collector's reach, it is skipped by every full collection in a child (0.13 s each
    # here, and pytest alone makes several per worker), and the pages it shares with the
    # server stay unwritten: the gc module's advice for fork without exec.
    import gc

    gc.collect()
    gc.freeze()
    sys.stdout.flush()  # (a child must not write again what the server left in a buffer)
    sys.stderr.flush()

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
            reason = unsafe or (None if request is None or len(fds) != 4
                                else _declines(request, worker))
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
                (_become_worker if worker else _become_kernel)(request, fds)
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


def _start_server(address: str, env: dict, worker: bool):
    """Start a server on ``address``; return it once its socket is bound, or None."""
    import subprocess

    bound_r, bound_w = os.pipe()
    # a kernel's interpreter flags, or a worker's (python -u -c CODE: the children inherit the
    # unbuffered standard streams, and the launcher accepts no other flags)
    flags = ["-u"] if worker else list(_KERNEL_ARGV_PREFIX)
    server = subprocess.Popen(
        [sys.executable, *flags, _HERE, "serve", address, str(bound_w),
         *(["worker"] if worker else [])],
        pass_fds=[bound_w], start_new_session=True, env=env)
    os.close(bound_w)
    with os.fdopen(bound_r) as bound:
        if bound.readline() == "bound\n":
            return server
    server.wait()
    return None


def run(command: list[str], workers: bool = False) -> int:
    """Run ``command`` with a kernel server (and a workers' one) beside it; return its status."""
    import subprocess
    import tempfile

    if os.environ.get(SERVER_VARIABLE) == "off":  # asked for ordinary kernels and workers
        return subprocess.call(command)

    with tempfile.TemporaryDirectory(prefix="wavenb-kernels-") as tmp:
        addresses = {SERVER_VARIABLE: os.path.join(tmp, "server.sock")}
        if workers:
            addresses[WORKER_SERVER_VARIABLE] = os.path.join(tmp, "workers.sock")
        specs = os.path.join(tmp, "jupyter")
        spec_dir = os.path.join(specs, "kernels", "python3")
        os.makedirs(spec_dir)
        spec = dict(_SPEC, argv=[sys.executable, "-S", _HERE, "launch", "-f",
                                 "{connection_file}"])
        with open(os.path.join(spec_dir, "kernel.json"), "w") as f:
            json.dump(spec, f, indent=1)
        env = dict(os.environ, **addresses, **{SPECS_VARIABLE: specs})
        env["JUPYTER_PATH"] = os.pathsep.join([specs, *filter(None, [env.get("JUPYTER_PATH")])])
        servers = []
        for variable, address in addresses.items():
            server = _start_server(address, env, worker=variable == WORKER_SERVER_VARIABLE)
            if server is None:
                print(f"forked_kernels: the server for {variable} did not start; ordinary "
                      "processes", file=sys.stderr)
                env[variable] = "off"  # the launcher then execs the ordinary process
            else:
                servers.append(server)
        try:
            proc = subprocess.Popen(command, env=env)
            # CMD gets Ctrl-C and exits; this process waits for it.  (Ignored only once CMD
            # runs: an ignored signal stays ignored across exec, and CMD would not stop.)
            previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
            try:
                status = proc.wait()
            finally:
                signal.signal(signal.SIGINT, previous)
        finally:
            for server in servers:
                server.terminate()
            for server in servers:
                server.wait()
        return status


_USAGE = """usage: python tools/forked_kernels.py run [--workers] -- COMMAND [ARG ...]"""


def main(argv: list[str]) -> int:
    if argv[:1] == ["launch"]:
        return launch(argv[1:])
    if argv[:1] == ["worker"]:
        return launch(argv[1:], worker=True)
    if argv[:1] == ["serve"] and len(argv) in (3, 4) and argv[3:] in ([], ["worker"]):
        return serve(argv[1], int(argv[2]), worker=argv[3:] == ["worker"])
    if argv[:1] == ["run"]:
        workers = argv[1:2] == ["--workers"]
        rest = argv[2:] if workers else argv[1:]
        if rest[:1] == ["--"] and len(rest) > 1:
            return run(rest[1:], workers=workers)
    print(_USAGE, file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
