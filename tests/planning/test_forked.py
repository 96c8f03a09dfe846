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
