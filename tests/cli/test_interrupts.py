"""Interrupts of a real ``gen2pac plan --job`` while its moves are planned on the process pool:
Ctrl-C (SIGINT to the whole process group, as a terminal sends it), a second Ctrl-C, SIGTERM to
the parent alone (``kill PID``) and to the group. Each must end within about a second with its exit
code (130 for SIGINT, 143 for SIGTERM), one ``error:`` line on stderr and no traceback text (no
``Process ForkPoolWorker-1:``), no process of the command left, and no output folder."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from paths import REPO
from procs import live

JOB = REPO / "fixtures" / "jobs" / "pickplace.toml"
# the installed command itself (``python -m gen2pac.cli`` can end by SIGINT, -2, where a Ctrl-C
# interrupted an exec() of a string, e.g. in dataclasses, even though the exception was handled:
# CPython's runpy path re-raises it; the shell shows 130 for both)
SCRIPT = Path(sys.executable).with_name("gen2pac")
GRACE_S = 1.5  # "about a second": the signal to the exit of the last process of the command


def _group(pgid: int) -> list[str]:
    return live(group=pgid)


def _as_from_a_terminal() -> None:
    """A command started from a shell's foreground: SIGINT has its default action (a background
    job, e.g. ``pytest &``, would hand its ignored SIGINT down)."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def interrupt(tmp_path: Path, delay: float, sig: int, *, group: bool = True, twice: float | None = None, extra=(),
              what=("plan", "--job", str(JOB), "--jobs", "2"), exe=(str(SCRIPT),), cwd=REPO):
    """Start ``gen2pac <what>`` (default: plan the job on the pool) in its own session, send ``sig``
    after ``delay`` s (to the group or the leader alone; again ``twice`` s later); the exit code,
    seconds from the (first) signal to
    the exit of every process of the group (-1: it ended before the signal), stderr, and the
    processes left (bench/interrupts.py
    runs another tree's code with ``exe`` ``python -m gen2pac.cli`` and ``cwd`` that tree)."""
    out = tmp_path / "out"
    cmd = [*exe, *what, "--out", str(out), "-q", *extra]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, start_new_session=True, cwd=cwd,
                            env={**os.environ, "PYTHONUNBUFFERED": "1"}, preexec_fn=_as_from_a_terminal)
    time.sleep(delay)
    if proc.poll() is not None:  # it ended before the signal: elapsed -1
        return proc.returncode, -1.0, proc.communicate()[1].decode(errors="replace"), _group(proc.pid)
    send = (lambda s: os.killpg(proc.pid, s)) if group else proc.send_signal
    t0 = time.monotonic()
    send(sig)
    if twice is not None:
        time.sleep(twice)
        try:
            send(sig)
        except ProcessLookupError:
            pass
    try:
        _, err = proc.communicate(timeout=30)
    except subprocess.TimeoutExpired:
        left = _group(proc.pid)
        os.killpg(proc.pid, signal.SIGKILL)
        proc.communicate()
        return None, 30.0, "", left
    while _group(proc.pid) and time.monotonic() - t0 < 10:
        time.sleep(0.02)
    elapsed = time.monotonic() - t0
    left = _group(proc.pid)
    if left:
        os.killpg(proc.pid, signal.SIGKILL)
    return proc.returncode, elapsed, err.decode(errors="replace"), left


LATEST = 0.7  # the latest moment of a signal, as a share of the command's uninterrupted time
_UNINTERRUPTED: dict[tuple, float] = {}


def uninterrupted_s(what: tuple, tmp_path: Path) -> float:
    """Wall time (s) of ``gen2pac <what>`` run to its end on this machine now (once per test run)."""
    if what not in _UNINTERRUPTED:
        out = tmp_path / "uninterrupted"
        t0 = time.monotonic()
        r = subprocess.run([str(SCRIPT), *what, "--out", str(out), "-q", "--force"], capture_output=True, cwd=REPO,
                           timeout=600)
        assert r.returncode == 0, r.stderr
        _UNINTERRUPTED[what] = time.monotonic() - t0
        import shutil

        shutil.rmtree(out, ignore_errors=True)
    return _UNINTERRUPTED[what]


CASES = [  # (delay s, signal, to the group, second signal after s)
    *[(d, signal.SIGINT, True, None) for d in (0.15, 0.3, 0.5, 0.8, 1.5, 2.0, 2.6, 3.2, 4.0, 5.0, 6.0)],
    *[(d, signal.SIGINT, True, 0.1) for d in (2.2, 3.5, 5.0)],
    *[(d, signal.SIGINT, True, 0.6) for d in (2.5, 4.5)],
    *[(d, signal.SIGTERM, False, None) for d in (2.0, 3.0, 4.5)],
    *[(d, signal.SIGTERM, True, None) for d in (2.4, 4.0)],
]


ONE_MOVE = ("plan", "--robot", "vs6556g")  # one move: its two planner starts run in two processes (timeopt.run_both)
IMPORT = ("import", str(REPO / "tests" / "fixtures" / "programs" / "kuka" / "PALLET.src"), "--robot", "kr6r900",
          "--jobs", "2")  # a program of 16 motions, its moves planned on the pool


@pytest.mark.slow
@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="the process pool and /proc are Linux's")
@pytest.mark.parametrize("delay, sig, group, twice, what", [
    *[(*case, ("plan", "--job", str(JOB), "--jobs", "2")) for case in CASES],
    *[(d, signal.SIGINT, True, None, ONE_MOVE) for d in (0.8, 1.2, 1.5)],  # it ends after some 2.5 s
    (1.0, signal.SIGTERM, False, None, ONE_MOVE),
    *[(d, signal.SIGINT, True, None, IMPORT) for d in (1.0, 3.0, 6.0, 9.0)],
    (4.0, signal.SIGINT, True, 0.2, IMPORT),
    (5.0, signal.SIGTERM, False, None, IMPORT),
])
def test_an_interrupt_while_the_pool_plans_ends_at_once_and_cleanly(tmp_path, delay, sig, group, twice, what):
    # the delays were chosen on a busy machine; on an idle one the command ends sooner: each signal
    # comes at the latest at LATEST of the command's own uninterrupted time measured here
    delay = min(delay, LATEST * uninterrupted_s(what, tmp_path))
    code, elapsed, err, left = interrupt(tmp_path, delay, sig, group=group, twice=twice, what=what)
    assert code is not None, f"still running 30 s after the signal: {left}"
    assert elapsed >= 0, f"the command ended (exit {code}) before the signal at {delay} s: send it earlier"
    assert left == [], f"processes left after the command ended: {left}"
    assert elapsed < GRACE_S, f"{elapsed:.2f} s from the signal to the end"
    want, word = (130, "interrupted") if sig == signal.SIGINT else (143, "terminated")
    assert code == want, (code, err)
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1, err
    assert lines[0].startswith(f"error: {word}"), err
    assert "Traceback" not in err and "Process " not in err
    assert not (tmp_path / "out").exists()
    assert [n for n in os.listdir(tmp_path) if "gen2pac-" in n] == []


@pytest.mark.parametrize("name, raises", [("plan", True), ("import", True), ("stream", False)])
def test_sigterm_raises_terminated_in_every_command_but_stream(name, raises):
    """The stream keeps SIGTERM's default (its stop is its own: targets/denso/stream/session.py);
    every other command ends on SIGTERM as on Ctrl-C, and the handler is put back after it."""
    import click

    from gen2pac.cli.common import _raise_terminated, _sigterm_raises

    before = signal.getsignal(signal.SIGTERM)
    with click.Context(click.Command(name), info_name=name):
        with _sigterm_raises():
            during = signal.getsignal(signal.SIGTERM)
    assert (during is _raise_terminated) == raises
    assert signal.getsignal(signal.SIGTERM) is before


def test_an_interrupt_while_native_modules_load_waits_until_they_are_loaded(tmp_path):
    """cli.common.load_native: a SIGINT that arrives while a module is being imported is held back
    until the import is complete, then acts (KeyboardInterrupt): the module is whole, not half-made."""
    (tmp_path / "slow_native.py").write_text(
        "import os, signal, time\nos.kill(os.getpid(), signal.SIGINT)\ntime.sleep(0.05)\nLOADED = True\n")
    code = ("import sys\nfrom gen2pac.cli.common import load_native\ntry:\n    load_native(('slow_native',))\n"
            "except KeyboardInterrupt:\n    print('interrupted after', sys.modules['slow_native'].LOADED)\n")
    r = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, timeout=60,
                       env={**os.environ, "PYTHONPATH": str(tmp_path)})
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == "interrupted after True"
