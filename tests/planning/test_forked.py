"""The worker processes of --jobs and of the planner's second start (planning/forked.py): results
in task order, a task's error raised in the parent, workers that ignore Ctrl-C, and none left
when the parent's block is left by an error or an interrupt."""

from __future__ import annotations

import os
import signal
import sys
import time

import pytest

from gen2pac.planning.forked import map_ordered, workers
from procs import live

pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="fork and /proc are Linux's")


def _children() -> list[str]:
    return live(parent=os.getpid())


def _slow_square(x):
    time.sleep(0.05 * (x % 3))
    return x * x


def test_results_come_back_in_task_order():
    seen = []
    assert map_ordered(_slow_square, list(range(7)), 3, done=lambda k, r: seen.append(k)) == [x * x for x in range(7)]
    assert sorted(seen) == list(range(7))
    assert _children() == []


def test_a_task_error_is_raised_here_with_its_type_and_message():
    def fn(x):
        if x == 2:
            raise ValueError(f"bad task {x}")
        return x

    with pytest.raises(ValueError, match="bad task 2"):
        map_ordered(fn, [0, 1, 2, 3], 2)
    assert _children() == []


def test_an_interrupt_in_the_parent_leaves_no_worker():
    def done(k, r):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        map_ordered(lambda x: time.sleep(5 if x else 0), [0, 1, 2], 3, done=done)
    assert _children() == []


def test_a_worker_ignores_ctrl_c_and_still_answers():
    with workers(1, lambda x: (time.sleep(0.3), x + 1)[1]) as (w,):
        w.submit(41)
        time.sleep(0.1)
        os.kill(w.proc.pid, signal.SIGINT)  # what a Ctrl-C sends the whole process group
        assert w.result() == 42
    assert _children() == []


def test_a_worker_that_dies_is_an_error_not_a_hang():
    with workers(1, lambda x: os._exit(5)) as (w,):
        w.submit(0)
        with pytest.raises(RuntimeError, match="ended without a result"):
            w.result()


def test_workers_die_with_a_parent_that_is_killed(tmp_path):
    """SIGKILL gives the parent no clean-up; its workers end anyway (PR_SET_PDEATHSIG)."""
    import subprocess

    code = ("import sys, time\n"
            "from gen2pac.planning.forked import workers\n"
            "with workers(2, lambda x: time.sleep(60)) as ws:\n"
            "    for w in ws:\n"
            "        w.submit(0)\n"
            "    print(' '.join(str(w.proc.pid) for w in ws), flush=True)\n"
            "    time.sleep(60)\n")
    parent = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True)
    pids = [int(p) for p in parent.stdout.readline().split()]
    assert len(pids) == 2
    parent.kill()
    parent.wait()
    deadline = time.monotonic() + 2.0
    while time.monotonic() < deadline and any(os.path.exists(f"/proc/{p}") and "Z" not in _state(p) for p in pids):
        time.sleep(0.02)
    assert not any(os.path.exists(f"/proc/{p}") and "Z" not in _state(p) for p in pids)


def _state(pid: int) -> str:
    try:
        stat = open(f"/proc/{pid}/stat").read()
    except OSError:
        return "Z"
    return stat[stat.rindex(")") + 2:].split()[0]


def test_a_worker_holds_no_end_of_the_parents_pipes():
    """Else a worker whose parent died (without PR_SET_PDEATHSIG) would wait on its pipe forever."""
    def open_inodes(_):
        return {os.readlink(f"/proc/self/fd/{fd}") for fd in os.listdir("/proc/self/fd")
                if os.path.exists(f"/proc/self/fd/{fd}")}

    with workers(3, open_inodes) as ws:
        parents = {os.readlink(f"/proc/self/fd/{w.conn.fileno()}") for w in ws}
        for w in ws:
            w.submit(0)
        for w in ws:
            assert not (w.result() & parents)
