"""Forked worker processes that end with the command: the process pool of ``--jobs`` and the
planner's second start (timeopt.run_both) both run their work in :class:`Worker` processes.

A worker ignores SIGINT: a Ctrl-C reaches the whole process group, and only the parent acts on it
(a worker that raised KeyboardInterrupt would print a ``Process ForkProcess-1:`` traceback, or die
while holding a lock or half-way through writing its result). The parent ends its workers
itself: :func:`workers` kills and reaps every worker it started when its block is left, for
whatever reason (a result, an error, KeyboardInterrupt, SIGTERM raised as
:class:`gen2pac.errors.Terminated`), with SIGINT and SIGTERM held back meanwhile so a second
Ctrl-C cannot cut the clean-up short; it is delivered as soon as the workers are gone. SIGTERM has
its default action in a worker (it ends it), and a worker dies with its parent (Linux's
PR_SET_PDEATHSIG), so none is left behind even if the parent is killed, or if a signal taken by
another thread of the parent (a BLAS thread does not hold it back) still cuts the clean-up short.

There are no shared queues, locks or helper threads (what multiprocessing.Pool uses, and where an
interrupt could leave a worker blocked writing its result with nobody reading): each worker has
its own pipe, is sent one task at a time and sends back one result; the parent waits on the pipes.
An exception raised by the task is sent back and raised again in the parent.
"""

from __future__ import annotations

import contextlib
import os
import signal
import sys
from typing import Any, Callable, Iterator

_HELD = {signal.SIGINT, signal.SIGTERM}


class WorkerDied(RuntimeError):
    """A worker process ended without sending its result."""


@contextlib.contextmanager
def signals_held() -> Iterator[None]:
    """SIGINT and SIGTERM wait (noted, not lost) until the block is left, then the first one
    noted is handled as it would have been (KeyboardInterrupt, Terminated). Their handlers are
    swapped, not the thread's signal mask: whichever thread of the process the kernel hands a
    signal to (a BLAS thread does not block it), it is only noted. Outside the main thread, where
    handlers cannot be set, the thread's mask holds them instead."""
    import threading

    if threading.current_thread() is not threading.main_thread():
        mask = signal.pthread_sigmask(signal.SIG_BLOCK, _HELD)
        try:
            yield
        finally:
            signal.pthread_sigmask(signal.SIG_SETMASK, mask)
        return
    noted: list[int] = []
    old = {s: signal.signal(s, lambda signum, frame: noted.append(signum)) for s in _HELD}
    try:
        yield
    finally:
        for s, handler in old.items():
            signal.signal(s, handler)
        if noted:
            handler = old[noted[0]]
            if callable(handler):
                handler(noted[0], None)
            elif handler == signal.SIG_DFL:
                os.kill(os.getpid(), noted[0])


def _die_with_parent(parent: int) -> None:
    try:
        import ctypes

        ctypes.CDLL(None, use_errno=True).prctl(1, int(signal.SIGKILL))  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):  # not Linux: the pipe's end still ends an idle worker
        pass
    if os.getppid() != parent:  # the parent died before the line above
        os._exit(1)


def _serve(conn, fn: Callable[[Any], Any], parent: int, parents_ends: tuple = ()) -> None:
    """A worker's life: tasks from ``conn`` until it is closed; never raises (nothing printed).
    ``parents_ends``: the parent's ends of this worker's pipe and of the workers forked before
    it, inherited by the fork: closed, so that a pipe ends when the parent does."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    for end in parents_ends:
        end.close()
    _die_with_parent(parent)
    signal.pthread_sigmask(signal.SIG_UNBLOCK, _HELD)  # if held by the parent's mask (signals_held)
    try:
        while True:
            try:
                task = conn.recv()
            except (EOFError, OSError):
                break
            try:
                reply = ("ok", fn(task))
            except BaseException as exc:  # noqa: BLE001 - raised again in the parent
                reply = ("error", exc)
            try:
                conn.send(reply)
            except (OSError, EOFError):  # the parent is gone
                break
            except Exception as exc:  # noqa: BLE001 - an unpicklable result or exception
                conn.send(("error", WorkerDied(f"the worker's result could not be sent back: {exc!r}")))
    except BaseException:  # noqa: BLE001 - a worker prints nothing; the parent reports
        pass
    finally:
        os._exit(0)  # no exit handlers, no buffers flushed: they are the parent's


class Worker:
    """One forked process running ``fn(task)`` for each task it is sent. Made by :func:`workers`."""

    def __init__(self, ctx, fn: Callable[[Any], Any], before: tuple["Worker", ...] = ()):
        self.conn, child = ctx.Pipe(duplex=True)
        with signals_held():  # the child starts with them only noted: it ignores SIGINT before one counts
            ends = (self.conn, *(w.conn for w in before))
            self.proc = ctx.Process(target=_serve, args=(child, fn, os.getpid(), ends), daemon=True)
            self.proc.start()
        child.close()
        self.busy = False

    def submit(self, task: Any) -> None:
        self.conn.send(task)
        self.busy = True

    def result(self) -> Any:
        """The result of the task submitted last (waits for it), or its exception raised here."""
        try:
            status, value = self.conn.recv()
        except (EOFError, OSError):
            raise WorkerDied(f"a worker process ended without a result (exit code {self.proc.exitcode})") from None
        finally:
            self.busy = False
        if status != "ok":
            raise value
        return value

    def end(self) -> None:
        """Kill the process and reap it (at once: a worker holds nothing that needs saving)."""
        if self.proc.is_alive():
            self.proc.kill()
        self.proc.join()
        self.conn.close()


@contextlib.contextmanager
def workers(n: int, fn: Callable[[Any], Any]) -> Iterator[list[Worker]]:
    """``n`` forked workers running ``fn``; all killed and reaped when the block is left."""
    import multiprocessing as mp

    ctx = mp.get_context("fork")
    for stream in (sys.stdout, sys.stderr):  # else the workers would flush the parent's buffers too
        stream.flush()
    started: list[Worker] = []
    try:
        for _ in range(n):
            started.append(Worker(ctx, fn, tuple(started)))
        yield started
    finally:
        with signals_held():
            for w in started:
                w.end()


def map_ordered(fn: Callable[[Any], Any], tasks: list, procs: int,
                done: Callable[[int, Any], None] | None = None) -> list:
    """``[fn(t) for t in tasks]`` on ``procs`` worker processes, each sent the next task as it
    finishes one; ``done(k, result)`` is called here as each result arrives (in any order)."""
    from multiprocessing.connection import wait

    results: list = [None] * len(tasks)
    with workers(min(procs, len(tasks)), fn) as pool:
        todo = iter(range(len(tasks)))
        which: dict[Worker, int] = {}
        for w in pool:
            k = next(todo, None)
            if k is None:
                break
            w.submit(tasks[k])
            which[w] = k
        while which:
            ready = wait([w.conn for w in which])
            for w in [w for w in which if w.conn in ready]:
                k = which.pop(w)
                results[k] = w.result()
                if done is not None:
                    done(k, results[k])
                nxt = next(todo, None)
                if nxt is not None:
                    w.submit(tasks[nxt])
                    which[w] = nxt
    return results
