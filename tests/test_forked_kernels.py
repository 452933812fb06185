"""Kernels forked from the workbook's kernel server behave as ordinary ones.

``make workbook`` and ``make test`` run under ``tools/forked_kernels.py run``, so every
notebook kernel is a fork of one process that has imported the notebooks' libraries.  A
driver script (below), run under such a server, starts kernels through jupyter_client as
nbclient and nbval do and reports what each kernel sees: two forked kernels, one ordinary
kernel (the server switched off for it) and one whose environment the server declines.  The
forked ones must agree with the ordinary one in everything a notebook could see, must be
interruptible, and must end with a clean shutdown and with a killed launcher.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

from wavenb.paper.paths import repo_root

ROOT = repo_root()
TOOL = ROOT / "tools" / "forked_kernels.py"

DRIVER = r'''
import json, os, signal, sys, time
from jupyter_client.manager import start_new_kernel

PROBE = """
import json, os, signal, sys
import matplotlib, numpy as np
from ipykernel.kernelapp import IPKernelApp
print(json.dumps({
    "pid": os.getpid(), "cwd": os.getcwd(), "path": sys.path,
    "argv0": os.path.basename(sys.argv[0]), "argv_rest": sys.argv[1:2],
    "env": dict(os.environ), "backend": matplotlib.get_backend(),
    "sigint": getattr(signal.getsignal(signal.SIGINT), "__name__", "?"),
    "sigterm": str(signal.getsignal(signal.SIGTERM)),
    "sigchld": str(signal.getsignal(signal.SIGCHLD)),
    "parent_handle": IPKernelApp.instance().parent_handle, "random": np.random.rand(),
    "outputs": os.environ.get("WAVENB_OUTPUTS"),
}))
"""


def run(kc, code, timeout=30):
    out = []
    reply = kc.execute_interactive(code, timeout=timeout, output_hook=lambda m: out.append(
        m["content"].get("text", "")) if m["msg_type"] == "stream" else None)
    return reply["content"], "".join(out)


def gone(pid, seconds):
    # True once the process has ended (a zombie, not yet reaped by its parent, has ended)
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


def probe(km, kc):
    seen = json.loads(run(kc, PROBE)[1])
    seen["launcher_pid"] = km.provisioner.pid
    return seen


def check_lifecycle(km, kc, pid):
    # An interrupt reaches the kernel (the manager signals the launcher's process group);
    # the kernel works on, and a clean shutdown ends it and its launcher.
    out = {}
    msg_id = kc.execute("import time; print('sleeping', flush=True); time.sleep(30)")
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
ordinary_env = dict(os.environ, WAVENB_KERNEL_SERVER="off")
report = {"driver_pid": os.getpid()}
for name, env, check in (("forked", os.environ, check_lifecycle),
                         ("forked_again", os.environ, check_kill),
                         ("ordinary", ordinary_env, check_lifecycle),
                         ("declined", dict(os.environ, WAVENB_PROBE_OTHER="1"), check_kill)):
    km, kc = start_new_kernel(kernel_name="python3", cwd=cwd, env=dict(env))
    report[name] = probe(km, kc)
    report[name].update(check(km, kc, report[name]["pid"]))
print("REPORT " + json.dumps(report))
'''


@pytest.fixture(scope="module")
def report(tmp_path_factory) -> dict:
    # Under make test a kernel server already runs (WAVENB_KERNEL_SERVER names it): the driver
    # uses that one, as the notebooks do.  Otherwise the driver runs under a server of its own.
    tmp = tmp_path_factory.mktemp("forked")
    driver = tmp / "driver.py"
    driver.write_text(DRIVER, encoding="utf-8")
    kernel_cwd = tmp / "kernel-cwd"
    kernel_cwd.mkdir()
    command = [sys.executable, str(driver), str(kernel_cwd)]
    env = dict(os.environ)
    if env.get("WAVENB_KERNEL_SERVER", "off") == "off":
        env.pop("WAVENB_KERNEL_SERVER", None)
        env.pop("WAVENB_KERNEL_SPECS", None)
        env["JUPYTER_PATH"] = str(ROOT / ".venv" / "share" / "jupyter")
        command = [sys.executable, str(TOOL), "run", "--", *command]
    out = subprocess.run(command, capture_output=True, text=True, env=env, timeout=180, cwd=tmp)
    assert out.returncode == 0, out.stderr
    lines = [line for line in out.stdout.splitlines() if line.startswith("REPORT ")]
    assert lines, out.stdout + out.stderr
    result = json.loads(lines[-1].removeprefix("REPORT "))
    result["stderr"] = out.stderr
    result["cwd"] = str(kernel_cwd)
    return result


FORKED = ("forked", "forked_again")


def test_the_kernels_were_forked_and_the_ordinary_one_was_not(report):
    # A forked kernel is a child of the server, not the process the manager launched; the
    # server still forks them after the three launchers that died during the exchange.
    assert all(report[k]["pid"] != report[k]["launcher_pid"] for k in FORKED)
    assert report["ordinary"]["pid"] == report["ordinary"]["launcher_pid"]


@pytest.mark.parametrize("forked", FORKED)
def test_a_forked_kernel_sees_what_an_ordinary_kernel_sees(report, forked):
    f, o = report[forked], report["ordinary"]
    for key in ("cwd", "path", "argv0", "argv_rest", "backend", "sigint", "sigterm",
                "sigchld", "parent_handle", "outputs"):
        assert f[key] == o[key], key
    assert f["cwd"] == report["cwd"]
    assert f["parent_handle"] == report["driver_pid"]  # the manager's pid reaches IPKernelApp
    assert f["outputs"] == "driver-set"
    differ = {k for k in set(f["env"]) | set(o["env"]) if f["env"].get(k) != o["env"].get(k)}
    assert differ == {"WAVENB_KERNEL_SERVER"}, differ  # "off" for the ordinary ones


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


@pytest.mark.parametrize("kind", ["forked_again", "declined"])
def test_a_killed_launcher_takes_its_kernel_with_it(report, kind):
    assert report[kind]["killed_kernel_gone"]


def test_a_different_environment_gets_an_ordinary_kernel_and_says_why(report):
    # The driver set a variable after the server started: that kernel is not forked.
    seen = report["declined"]
    assert seen["pid"] == seen["launcher_pid"]
    assert "forked_kernels: an ordinary kernel (WAVENB_PROBE_OTHER differs)" in report["stderr"]


def test_run_returns_the_status_of_its_command(tmp_path):
    out = subprocess.run([sys.executable, str(TOOL), "run", "--", sys.executable, "-c",
                          "import sys; sys.exit(3)"], capture_output=True, text=True, timeout=60)
    assert out.returncode == 3, out.stderr
    out = subprocess.run([sys.executable, str(TOOL), "run"], capture_output=True, text=True)
    assert out.returncode == 2
    assert "usage: python tools/forked_kernels.py run -- COMMAND" in out.stderr
