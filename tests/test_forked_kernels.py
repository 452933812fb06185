"""Kernels and pytest workers forked from the workbook's servers behave as ordinary ones.

``make workbook`` and ``make test`` run under ``tools/forked_kernels.py run``, so every
notebook kernel is a fork of one process that has imported the notebooks' libraries.  A
driver script (below), run under such a server, starts kernels through jupyter_client as
nbclient and nbval do and reports what each kernel sees: two forked kernels and one whose
environment the server declines, which is therefore an ordinary kernel (the launcher execs
the kernel spec's own command).  The forked ones must agree with the ordinary one in
everything a notebook could see, must be interruptible, and must end with a clean shutdown
and with a killed launcher.  The pytest
workers of ``make test`` are checked the same way further down.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
from pathlib import Path

import pytest

from wavenb.paper.paths import repo_root

ROOT = repo_root()
TOOL = ROOT / "tools" / "forked_kernels.py"

# The start of both driver scripts (below): gone(pid, seconds) is True once the process has
# ended within that time (a zombie, not yet reaped by its parent, has ended).
PRELUDE = r'''
import json, os, signal, subprocess, sys, time


def gone(pid, seconds):
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        try:
            with open(f"/proc/{pid}/stat") as f:
                if f.read().rsplit(")", 1)[1].split()[0] == "Z":
                    return True
        except FileNotFoundError:
            return True
        time.sleep(0.05)
    return False


'''

DRIVER = PRELUDE + r'''
from jupyter_client.manager import start_new_kernel

PROBE = """
import json, os, signal, sys, warnings
import matplotlib, numpy as np
from ipykernel.kernelapp import IPKernelApp
print(json.dumps({
    "warnings": sorted(repr(f) for f in warnings.filters),
    "pid": os.getpid(), "cwd": os.getcwd(), "path": sys.path,
    "argv0": os.path.basename(sys.argv[0]), "argv_rest": sys.argv[1:2],
    "env": dict(os.environ), "backend": matplotlib.get_backend(),
    "sigint": getattr(signal.getsignal(signal.SIGINT), "__name__", "?"),
    "sigterm": str(signal.getsignal(signal.SIGTERM)),
    "sigchld": str(signal.getsignal(signal.SIGCHLD)),
    "parent_handle": IPKernelApp.instance().parent_handle, "random": np.random.rand(),
    "outputs": os.environ.get("WAVENB_OUTPUTS"),
    "frozen": __import__("gc").get_freeze_count(),
}))
"""


def run(kc, code, timeout=30):
    out = []
    reply = kc.execute_interactive(code, timeout=timeout, output_hook=lambda m: out.append(
        m["content"].get("text", "")) if m["msg_type"] == "stream" else None)
    return reply["content"], "".join(out)


def probe(km, kc):
    seen = json.loads(run(kc, PROBE)[1])
    seen["launcher_pid"] = km.provisioner.pid
    return seen


def check_lifecycle(km, kc, pid):
    # An interrupt reaches the kernel (the manager signals the launcher's process group);
    # the kernel works on, and a clean shutdown ends it and its launcher.  The cell sleeps in
    # short steps: Linux may hand a process's SIGINT to any of the kernel's threads, and then
    # Python raises KeyboardInterrupt in the main thread only when its current sleep ends (seen
    # about once in fifty kernels, forked and ordinary alike, on a loaded machine).
    out = {}
    msg_id = kc.execute("import time\nprint('sleeping', flush=True)\n"
                        "for _ in range(300):\n    time.sleep(0.1)")
    while True:  # interrupt only once the cell is asleep (under load it starts late)
        msg = kc.get_iopub_msg(timeout=30)
        if (msg["parent_header"].get("msg_id") == msg_id and msg["msg_type"] == "stream"
                and "sleeping" in msg["content"]["text"]):
            break
    km.interrupt_kernel()
    start = time.monotonic()
    reply = kc.get_shell_msg(timeout=10)
    out["interrupt"] = {"ename": reply["content"].get("ename"),
                        "seconds": time.monotonic() - start}
    # (a user expression, not printed output: a stream can be lost after an interrupt)
    # (right after an error ipykernel aborts the requests already queued: ask again then)
    for _ in range(50):
        reply = kc.execute_interactive("", user_expressions={"x": "6 * 7"}, timeout=30)
        if reply["content"]["status"] != "aborted":
            break
        time.sleep(0.1)
    content = reply["content"]
    out["after_interrupt"] = (content["user_expressions"]["x"]["data"]["text/plain"]
                              if content["status"] == "ok" else content)
    launcher = km.provisioner.process
    km.shutdown_kernel(now=False)
    out["shutdown_status"] = launcher.wait(10)
    out["kernel_gone"] = gone(pid, 10)
    return out


def check_kill(km, kc, pid):
    # A launcher killed outright takes its kernel with it.
    os.kill(km.provisioner.pid, signal.SIGKILL)
    out = {"killed_kernel_gone": gone(pid, 10)}
    km.cleanup_resources()
    return out


# Launchers that die during the exchange must cost the server nothing: one that closes at
# once, one that sends no JSON, and one that asks for a kernel and is gone before the answer.
import socket
for payload in (None, b"not json\n", "request"):
    conn = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    conn.connect(os.environ["WAVENB_KERNEL_SERVER"])
    if payload == "request":
        r, w = os.pipe()
        request = {"args": ["-f", "/nonexistent/kernel.json"], "cwd": os.getcwd(),
                   "env": dict(os.environ)}
        socket.send_fds(conn, [json.dumps(request).encode() + b"\n"], [0, 1, 2, r])
        os.close(r)
        os.close(w)
    elif payload:
        conn.sendall(payload)
    conn.close()
os.environ["WAVENB_OUTPUTS"] = "driver-set"  # a variable the caller sets, as the runner does
cwd = sys.argv[1]
# (the declined kernel is the ordinary reference: one ordinary kernel start is enough)
report = {"driver_pid": os.getpid()}
for name, env, check in (("forked", os.environ, check_lifecycle),
                         ("forked_again", os.environ, check_kill),
                         ("ordinary", dict(os.environ, WAVENB_PROBE_OTHER="1"),
                          check_lifecycle)):
    km, kc = start_new_kernel(kernel_name="python3", cwd=cwd, env=dict(env))
    report[name] = probe(km, kc)
    report[name].update(check(km, kc, report[name]["pid"]))
print("REPORT " + json.dumps(report))
'''


def _run_driver(tmp: Path, source: str, args: list[str], cwd: Path, server: str,
                own_server: dict[str, str | None], run_flags: list[str]) -> dict:
    """Run a driver script and return its report (with its standard error).

    Under make test the ``server`` variable names the server already running, and the driver
    uses it; otherwise the driver runs under a server of its own (``run RUN_FLAGS --``), with
    the environment changed as ``own_server`` says (None: removed).
    """
    driver = tmp / "driver.py"
    driver.write_text(source, encoding="utf-8")
    command = [sys.executable, str(driver), *args]
    env = dict(os.environ)
    if env.get(server, "off") == "off":
        for variable, value in own_server.items():
            if value is None:
                env.pop(variable, None)
            else:
                env[variable] = value
        command = [sys.executable, str(TOOL), "run", *run_flags, "--", *command]
    out = subprocess.run(command, capture_output=True, text=True, env=env, timeout=180, cwd=cwd)
    assert out.returncode == 0, out.stderr
    lines = [line for line in out.stdout.splitlines() if line.startswith("REPORT ")]
    assert lines, out.stdout + out.stderr
    return dict(json.loads(lines[-1].removeprefix("REPORT ")), stderr=out.stderr)


@pytest.fixture(scope="module")
def report(tmp_path_factory) -> dict:
    # The kernels start in a directory of their own, as the notebooks' do.
    tmp = tmp_path_factory.mktemp("forked")
    kernel_cwd = tmp / "kernel-cwd"
    kernel_cwd.mkdir()
    result = _run_driver(tmp, DRIVER, [str(kernel_cwd)], tmp, "WAVENB_KERNEL_SERVER",
                         {"WAVENB_KERNEL_SERVER": None, "WAVENB_KERNEL_SPECS": None,
                          "JUPYTER_PATH": str(ROOT / ".venv" / "share" / "jupyter")}, [])
    result["cwd"] = str(kernel_cwd)
    return result


FORKED = ("forked", "forked_again")


def test_the_kernels_were_forked_and_the_ordinary_one_was_not(report):
    # A forked kernel is a child of the server, not the process the manager launched; the
    # server still forks them after the three launchers that died during the exchange.
    assert all(report[k]["pid"] != report[k]["launcher_pid"] for k in FORKED)
    assert report["ordinary"]["pid"] == report["ordinary"]["launcher_pid"]
    # the server's heap is frozen out of the collector (gc.freeze), a fresh process's is not
    assert all(report[k]["frozen"] > 100_000 for k in FORKED)
    assert report["ordinary"]["frozen"] == 0


@pytest.mark.parametrize("forked", FORKED)
def test_a_forked_kernel_sees_what_an_ordinary_kernel_sees(report, forked):
    f, o = report[forked], report["ordinary"]
    for key in ("cwd", "path", "argv0", "argv_rest", "backend", "sigint", "sigterm",
                "sigchld", "parent_handle", "outputs"):
        assert f[key] == o[key], key
    # the warning filters that imports install (numpy's, for one) are kept; the preloaded
    # libraries the probe did not import add theirs
    assert set(o["warnings"]) <= set(f["warnings"])
    assert f["cwd"] == report["cwd"]
    assert f["parent_handle"] == report["driver_pid"]  # the manager's pid reaches IPKernelApp
    assert f["outputs"] == "driver-set"
    differ = {k for k in set(f["env"]) | set(o["env"]) if f["env"].get(k) != o["env"].get(k)}
    assert differ == {"WAVENB_PROBE_OTHER"}, differ  # what made the server decline


def test_forked_kernels_draw_different_random_numbers(report):
    # NumPy's global generator is reseeded in each child, as in a fresh process.
    assert report["forked"]["random"] != report["forked_again"]["random"]


@pytest.mark.parametrize("kind", ["forked", "ordinary"])
def test_interrupt_and_shutdown(report, kind):
    seen = report[kind]
    assert seen["interrupt"]["ename"] == "KeyboardInterrupt"
    assert seen["interrupt"]["seconds"] < 5.0
    assert seen["after_interrupt"] == "42"
    assert seen["shutdown_status"] == 0
    assert seen["kernel_gone"]


def test_a_killed_launcher_takes_its_kernel_with_it(report):
    # (an ordinary kernel is its launcher, exec'd: test_the_kernels_were_forked_and_...)
    assert report["forked_again"]["killed_kernel_gone"]


def test_a_different_environment_gets_an_ordinary_kernel_and_says_why(report):
    # The driver set a variable after the server started: that kernel is not forked.
    seen = report["ordinary"]
    assert seen["pid"] == seen["launcher_pid"]
    assert "forked_kernels: an ordinary kernel (WAVENB_PROBE_OTHER differs)" in report["stderr"]


def test_run_returns_the_status_of_its_command(tmp_path):
    out = subprocess.run([sys.executable, str(TOOL), "run", "--", sys.executable, "-c",
                          "import sys; sys.exit(3)"], capture_output=True, text=True, timeout=60)
    assert out.returncode == 3, out.stderr
    out = subprocess.run([sys.executable, str(TOOL), "run"], capture_output=True, text=True)
    assert out.returncode == 2
    assert "usage: python tools/forked_kernels.py run [--workers] -- COMMAND" in out.stderr


def test_ctrl_c_reaches_the_command_and_stops_it():
    # Ctrl-C signals the terminal's process group: run ignores it, its command must not (an
    # ignored signal stays ignored across exec, so run ignores it only once CMD has started).
    sleeper = "import time; print('ready', flush=True); time.sleep(60)"
    proc = subprocess.Popen([sys.executable, str(TOOL), "run", "--", sys.executable, "-c",
                             sleeper], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, start_new_session=True)
    try:
        assert proc.stdout.readline() == "ready\n"
        os.killpg(proc.pid, signal.SIGINT)
        _, err = proc.communicate(timeout=20)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    assert proc.returncode != 0
    assert "KeyboardInterrupt" in err


@pytest.mark.parametrize("address", [None, "off", "/nonexistent/server.sock"])
@pytest.mark.parametrize("worker", [False, True])
def test_without_a_server_the_launcher_becomes_the_ordinary_process(monkeypatch, address,
                                                                    worker):
    # No server, one switched off, or one that is gone: launch execs the spec's own command
    # (here the exec is replaced by a stand-in that records its arguments).
    import importlib.util

    spec = importlib.util.spec_from_file_location("forked_kernels_under_test", TOOL)
    tool = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(tool)
    calls = []

    def ordinary(args):
        calls.append(args)
        raise SystemExit(0)

    monkeypatch.setattr(tool, "_ordinary_worker" if worker else "_ordinary_kernel", ordinary)
    for variable in (tool.SERVER_VARIABLE, tool.WORKER_SERVER_VARIABLE):
        monkeypatch.delenv(variable, raising=False)
    if address is not None:
        monkeypatch.setenv(tool.WORKER_SERVER_VARIABLE if worker else tool.SERVER_VARIABLE,
                           address)
    args = ["-u", "-c", "pass"] if worker else ["-f", "kernel.json"]
    with pytest.raises(SystemExit, match="^0$"):
        tool.launch(args, worker=worker)
    assert calls == [args]


# --- pytest workers -------------------------------------------------------------------------
# make test's pytest workers are forked too, from a second server (run --workers): xdist starts
# each worker as "python -u -c CODE" through the command given in --tx, which is this script's
# launcher.  The driver below starts such workers directly (with the server of make test, or
# one of its own), with code that reports what a worker sees, and compares them with an
# ordinary worker (one whose environment the server declines).  (Where PYTHONUNBUFFERED is
# set, as on the 2-core machine, every worker's streams are unbuffered whatever the server's
# flags: there the streams' check below cannot tell a server without -u.)

WORKER_DRIVER = PRELUDE + r'''
PROBE = """
import sys
preloaded = sorted(sys.modules)   # before this code imports anything
import json, os, signal, threading, warnings
import matplotlib, numpy as np
from importlib.metadata import distributions
plugin_modules = set()
for dist in distributions():
    if any(ep.group == "pytest11" for ep in dist.entry_points):
        top = (dist.read_text("top_level.txt") or "").split()
        plugin_modules |= set(top) | {ep.module.split(".")[0] for ep in dist.entry_points
                                      if ep.group == "pytest11"}
plugin_modules -= {"pytest", "_pytest"}
main = sys.modules["__main__"]
streams = {name: {"buffer": type(getattr(sys, name).buffer).__name__,
                  "write_through": getattr(sys, name).write_through,
                  "encoding": getattr(sys, name).encoding, "errors": getattr(sys, name).errors,
                  "is_dunder": getattr(sys, name) is getattr(sys, "__" + name + "__")}
           for name in ("stdin", "stdout", "stderr")}
with open("/proc/%d/cmdline" % os.getppid()) as f:
    parent = f.read().split(chr(0))
print(json.dumps({
    "pid": os.getpid(), "parent_is_server": "serve" in parent,
    "cwd": os.getcwd(), "path": sys.path, "argv": sys.argv, "env": dict(os.environ),
    "streams": streams,
    "main": {k: repr(v) for k, v in vars(main).items()
             if k.startswith("__") and k != "__builtins__"},
    "main_builtins": vars(main)["__builtins__"] is __builtins__,
    "signals": {s: str(signal.getsignal(getattr(signal, s)))
                for s in ("SIGINT", "SIGTERM", "SIGCHLD", "SIGHUP", "SIGPIPE", "SIGUSR1")},
    "backend": repr(matplotlib.rcParams._get_backend_or_none()),
    "warnings": sorted(repr(f) for f in warnings.filters),
    "flags": {k: getattr(sys.flags, k) for k in dir(sys.flags) if not k.startswith("_")
              and not callable(getattr(sys.flags, k))},
    "random": np.random.rand(),
    "plugins_preloaded": sorted(plugin_modules & set(preloaded)),
    "threads": sorted(t.name for t in threading.enumerate()),
    "frozen": __import__("gc").get_freeze_count(),
}), flush=True)
line = sys.stdin.readline()          # the driver's line, through the launcher's stdin
print(line.strip()[::-1], flush=True)
sys.exit(3)
"""
WAIT = "import os, sys; print(os.getpid(), flush=True); sys.stdin.read()"


def launch(code, env):
    return subprocess.Popen([sys.executable, "-S", sys.argv[1], "worker", "-u", "-c", code],
                            env=env, stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)


report = {}
declined_env = dict(os.environ, WAVENB_PROBE_OTHER="1")
for name, env in (("forked", os.environ), ("forked_again", os.environ),
                  ("declined", declined_env)):
    proc = launch(PROBE, env)
    seen = json.loads(proc.stdout.readline())
    proc.stdin.write("hello\n")
    proc.stdin.flush()
    seen["echo"] = proc.stdout.readline().strip()
    start = time.monotonic()
    rest, err = proc.communicate(timeout=30)   # ends once the worker's stdout closes
    seen.update(rest=rest, stderr=err, status=proc.returncode, launcher_pid=proc.pid,
                seconds_to_eof=time.monotonic() - start)
    report[name] = seen
proc = launch(WAIT, dict(os.environ))
pid = int(proc.stdout.readline())
proc.kill()
proc.wait()
report["killed"] = {"pid": pid, "launcher_pid": proc.pid, "gone": gone(pid, 10)}
print("REPORT " + json.dumps(report))
'''


@pytest.fixture(scope="module")
def worker_report(tmp_path_factory) -> dict:
    # Workers run in the server's directory, ROOT.
    return _run_driver(tmp_path_factory.mktemp("workers"), WORKER_DRIVER, [str(TOOL)], ROOT,
                       "WAVENB_WORKER_SERVER",
                       {"WAVENB_WORKER_SERVER": None, "WAVENB_KERNEL_SERVER": None},
                       ["--workers"])


WORKERS = ("forked", "forked_again")


def test_the_workers_were_forked_and_the_declined_one_was_not(worker_report):
    assert all(worker_report[k]["parent_is_server"] for k in WORKERS)
    assert all(worker_report[k]["pid"] != worker_report[k]["launcher_pid"] for k in WORKERS)
    declined = worker_report["declined"]
    assert declined["pid"] == declined["launcher_pid"] and not declined["parent_is_server"]
    assert all(worker_report[k]["frozen"] > 100_000 for k in WORKERS)
    assert declined["frozen"] == 0
    assert ("forked_kernels: an ordinary pytest worker (WAVENB_PROBE_OTHER differs)"
            in declined["stderr"])


@pytest.mark.parametrize("forked", WORKERS)
def test_a_forked_worker_sees_what_an_ordinary_worker_sees(worker_report, forked):
    f, o = worker_report[forked], worker_report["declined"]
    for key in ("cwd", "path", "argv", "streams", "main", "main_builtins", "signals", "backend"):
        assert f[key] == o[key], key
    assert set(o["warnings"]) <= set(f["warnings"])  # as for kernels
    assert f["path"][0] == "" and f["cwd"] == str(ROOT)
    for name in ("stdout", "stderr"):  # unbuffered (-u), as in the ordinary worker
        assert f["streams"][name]["buffer"] == "FileIO" and f["streams"][name]["write_through"]
        assert f["streams"][name]["is_dunder"]
    assert f["flags"] == o["flags"]
    differ = {k for k in set(f["env"]) | set(o["env"]) if f["env"].get(k) != o["env"].get(k)}
    assert differ == {"WAVENB_PROBE_OTHER"}, differ
    # pytest must import its plugins itself, or it cannot rewrite their asserts
    assert f["plugins_preloaded"] == [] and f["threads"] == ["MainThread", "launcher-watch"]


def test_forked_workers_draw_different_random_numbers(worker_report):
    assert worker_report["forked"]["random"] != worker_report["forked_again"]["random"]


@pytest.mark.parametrize("kind", [*WORKERS, "declined"])
def test_a_worker_has_its_launchers_streams_and_status(worker_report, kind):
    seen = worker_report[kind]
    assert seen["echo"] == "olleh" and seen["rest"] == ""
    assert seen["status"] == 3
    assert seen["seconds_to_eof"] < 5.0


def test_a_killed_launcher_takes_its_worker_with_it(worker_report):
    killed = worker_report["killed"]
    assert killed["pid"] != killed["launcher_pid"] and killed["gone"]
