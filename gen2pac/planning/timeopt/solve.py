"""Solving the NLP: SLSQP with restarts (:func:`solve_min_time`), coarse to fine over the interval
counts (:func:`_solve_levels`), and two starts side by side on two cores (:func:`run_both`)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from gen2pac.planning.timeopt.problem import MinTimeProblem
from gen2pac.planning.timeopt.starts import convert

FEASIBLE_TOL = 1e-6  # a constraint row above -this counts as met


# ============================================================================ solving
def solve_min_time(prob: MinTimeProblem, x0: np.ndarray, maxiter: int, margin: float = 0.6,
                   range_margin: float = 0.1, rounds: int = 4):
    """SLSQP on the scaled variables z = x / scale; returns (x, duration, feasible, iterations).

    The first round uses every torque, velocity and acceleration row, and the joint-range rows
    within ``range_margin`` of a range end (as a fraction of the range). SLSQP often stalls on these
    problems; a restart from its own answer (a fresh quasi-Newton model) gets further, so later
    rounds restart with only the rows near their bound (value below ``margin``; 1 = far from the
    limit, 0 = at it; range rows below ``range_margin``; violated rows always), which also keeps
    the QPs small, until a restart gains less than 0.01 %. (Passing only the rows near their bound
    from the first round on was tried: SLSQP's own work per iteration grows with rows x variables^2,
    7.8 ms per iteration with all 496 rows of the vs6556g default move against about 3 ms with the
    110 near their bound, but the first round then overshoots rows it does not see and the extra
    rounds took as long in all.)
    """
    from scipy.optimize import minimize

    scale = prob.scale
    z = np.clip(x0 / scale, [b[0] for b in prob.bounds], [b[1] for b in prob.bounds])
    grad = np.zeros(z.size)
    grad[prob.t_cols] = scale[prob.t_cols]
    rng_rows = prob.range_rows()
    prob.keep_rows = None
    c0 = prob.constraints(z * scale)
    keep = np.ones(c0.size, dtype=bool)
    keep[rng_rows] = c0[rng_rows] < range_margin
    nit = 0
    t_prev = np.inf
    c_all = c0
    for _ in range(rounds):
        prob.keep_rows = keep
        cache: dict = {}

        def cj(zz, want_jac):
            key = zz.tobytes()
            hit = cache.get(key)
            if hit is None or (want_jac and hit[1] is None):
                if want_jac:
                    c, J = prob.constraints(zz * scale, jac=True)
                    hit = (c if hit is None else hit[0], J * scale)
                else:
                    hit = (prob.constraints(zz * scale), None)
                cache.clear()
                cache[key] = hit
            return hit

        res = minimize(
            lambda zz: float(zz @ grad), z, jac=lambda zz: grad, method="SLSQP", bounds=prob.bounds,
            constraints=[{"type": "ineq", "fun": lambda zz: cj(zz, False)[0], "jac": lambda zz: cj(zz, True)[1]}],
            options={"maxiter": maxiter, "ftol": 1e-7},  # 1e-7 s on t_F: tighter only costs time
        )
        nit += int(res.nit)
        z = res.x
        prob.keep_rows = None
        c_all = prob.constraints(z * scale)
        t_now = float(z @ grad)
        ok = c_all.min() >= -FEASIBLE_TOL
        if ok and t_now > t_prev * (1.0 - 1e-4):
            break  # a restart gained nothing
        t_prev = t_now if ok else t_prev
        keep = c_all < margin  # restart on the rows near their bound (violated rows included)
        keep[rng_rows] = c_all[rng_rows] < range_margin
    x = z * scale
    return x, prob.duration(x), bool(c_all.min() >= -FEASIBLE_TOL), nit


# ============================================================================ coarse to fine
@dataclass
class _Result:
    """One solved start: its problem (the finest level), chromosome and figures."""

    label: str
    prob: MinTimeProblem
    x: np.ndarray
    t_f: float
    feasible: bool
    iterations: int
    moves_still: bool = False  # it moves joints whose waypoints agree

    def figures(self) -> dict:
        return {"start": self.label, "t_f_s": self.t_f, "feasible": self.feasible, "iterations": self.iterations,
                "moves_still_joints": self.moves_still}


def _levels(N: int) -> list[int]:
    """Coarse to fine: N / 2 intervals, then N (a single level below 8)."""
    return [N // 2, N] if N >= 8 else [N]


def _solve_levels(probs: list[MinTimeProblem], x: np.ndarray, maxiter: int, label: str,
                  tick: Callable[[], None] | None = None) -> _Result:
    """The NLP coarse to fine from chromosome x of the first level; ``tick()`` after each level
    but the last."""
    nit = 0
    for k, pk in enumerate(probs):
        if k > 0:
            x = convert(probs[k - 1], x, pk)
        x, tf, ok, it = solve_min_time(pk, x, maxiter)
        nit += it
        if tick is not None and k < len(probs) - 1:
            tick()
    return _Result(label, probs[-1], x, tf, ok, nit)


# ============================================================================ two starts
def _fork_available() -> bool:
    """A forked second process is used on Linux with two or more usable cores, unless
    GEN2PAC_JOBS=1. (Elsewhere fork is unavailable or unsafe with some BLAS libraries.)"""
    import multiprocessing as mp
    import os
    import sys

    if os.environ.get("GEN2PAC_JOBS", "") == "1" or not sys.platform.startswith("linux"):
        return False
    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)
    return cores >= 2 and "fork" in mp.get_all_start_methods()


def run_both(in_child: Callable[[], dict], here: Callable[[], dict]) -> tuple[dict, dict]:
    """``in_child()`` in a forked process while ``here()`` runs in this one; both results.

    Both functions are deterministic and independent, so the results are the same as running them
    one after the other, which is what happens with one core (or GEN2PAC_JOBS=1, or no fork).
    If the child fails for any reason, ``in_child`` is run again here, so an error in it surfaces
    as it would serially. The child is always ended before this returns, Ctrl-C included; it ignores
    Ctrl-C itself (planning/forked.py)."""
    from gen2pac.planning.forked import workers

    if not _fork_available():
        return in_child(), here()
    with workers(1, lambda _: in_child()) as (child,):
        child.submit(None)
        mine = here()
        try:
            theirs, failed = child.result(), False
        except Exception:  # noqa: BLE001 - the branch is run again here, where its error surfaces as it would serially
            theirs, failed = None, True
    if failed:
        theirs = in_child()
    return theirs, mine
