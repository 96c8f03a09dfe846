"""Planner benchmark: move durations of every gen2pac method against a direct-collocation reference.

    python bench/planners.py            # full run (needs casadi: pip install '.[bench]')
    python bench/planners.py --quick    # no reference, one run per planner (smoke test)
    python bench/planners.py --box      # the planner against the box bound (no casadi needed)

For each move it prints, in one markdown table:

* the reference minimum time T_ref (bench/reference.py: CasADi/IPOPT direct collocation, free path,
  N = 60 intervals, 3 starts) and its solve time,
* the thesis GA's own t_F (seed 1, default GASettings, N = 10) - penalty-based, not verified,
* the thesis GA's node points re-timed by TOPP-RA (gen2pac.planning.retime),
* the straight line in joint space (11 nodes) re-timed,
* the default method (gen2pac.planning.timeopt.run_timeopt, seed 1) at N = 10 and N = 20 intervals, its
  planned paths re-timed and the shortest kept as ``gen2pac plan`` does (planning.plan.retime_best,
  n_grid = 1000), and N = 20 once more re-timed on a fine TOPP-RA grid (n_grid = 4000) to separate
  the planner's share of the gap from the re-timing's,

each with its ratio to T_ref, and the compute seconds (median of 3 runs) of each method. A second
table gives, for N = 20, each of the default method's two starts (minimum-effort, thesis GA) re-timed
on its own, and which one was kept.

All models are friction-free (Coulomb friction set to zero) because the reference has no friction
model; the durations are therefore not those ``gen2pac plan`` reports for robots with friction.
If a re-timed method comes out faster than the reference, the reference has found a local optimum:
it is solved again warm-started from that method's trajectory (q_guess, T_guess) and the better
of the two is used (marked "warm" in the table).
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from dataclasses import dataclass, replace
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from common import code_version  # noqa: E402

# One BLAS thread, as `gen2pac plan` runs: SLSQP (default method) turns the last-bit differences of
# multi-threaded OpenBLAS into different local optima, and on a busy 2-core machine extra BLAS
# threads only slow the small problems down. Must be set before numpy is imported.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np

from gen2pac.errors import Gen2pacError
from gen2pac.planning.ga import run_thesis_ga
from gen2pac.types import GASettings
from gen2pac.job.checks import make_move
from gen2pac.planning.plan import retime_best
from gen2pac.planning.retime import retime
from gen2pac.model.robot import load_robot
from gen2pac.planning.timeopt import run_timeopt

# (label, robot, start, goal); None = the robot's default move (controller degrees)
MOVES = [
    ("planar3 (0,0,0)->(90,60,30)", "planar3", None, None),
    ("vs6556g default", "vs6556g", None, None),
    ("vs6556g (-60,-30,60,0,45,0)->(60,20,100,90,-30,90)", "vs6556g",
     "-60,-30,60,0,45,0", "60,20,100,90,-30,90"),
    ("kr6r900 default", "kr6r900", None, None),
    ("irb120 default", "irb120", None, None),
]
SEED = 1
REPEATS = 3
REF_INTERVALS = 60
REF_STARTS = 3
LINE_NODES = 11
FINE_GRID = 4000  # the last column re-times the same path on a finer TOPP-RA grid
BEAT_TOL = 1e-3  # a re-timed method "beats" the reference if faster by more than 0.1 %



# ------------------------------------------------------------------------------ methods
def thesis_ga(robot, move):
    ga = run_thesis_ga(robot, move.start, move.goal, GASettings(), np.random.default_rng(SEED))
    # as gen2pac plan does: TOPP-RA re-times the GA elite's own trajectory (4.29), dense
    return {"t_f": ga.info["t_f_s"], "traj": retime(robot, ga.q, path_q=ga.path, node_index=ga.path_node_index)}


def straight_line(robot, move):
    return {"traj": retime(robot, np.linspace(move.start, move.goal, LINE_NODES))}


def default_method(intervals, n_grid=1000):
    """run_timeopt, then its planned paths re-timed and the shortest kept, as plan does
    (planning.plan.retime_best; n_grid=1000 is retime's default)."""
    def run(robot, move):
        nodes = run_timeopt(robot, move.waypoints, GASettings(intervals=intervals),
                            np.random.default_rng(SEED))
        nodes, traj = retime_best(robot, move, nodes, "timeopt", intervals, n_grid=n_grid)
        return {"traj": traj, "start": nodes.info.get("start", "fallback"),
                "by_start": nodes.info.get("retimed_duration_s", {})}
    return run


METHODS = [  # (key, column title, function); every function plans and re-times
    ("ga", "thesis GA", thesis_ga),
    ("line", "line", straight_line),
    ("def10", "default N=10", default_method(10)),
    ("def20", "default N=20", default_method(20)),
    ("def20g", f"default N=20 n_grid={FINE_GRID}", default_method(20, FINE_GRID)),
]


def timed(fn, robot, move, repeats):
    """Run ``fn`` ``repeats`` times (it is deterministic); the last result and the median seconds."""
    secs, out = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        try:
            out = fn(robot, move)
        except Gen2pacError as exc:  # e.g. a GA path leaving a joint range: reported, not fatal
            out = {"error": f"{type(exc).__name__}: {exc}"}
        secs.append(time.perf_counter() - t0)
    out["s"] = statistics.median(secs)
    return out


def reference(robot, move, q_guess=None, T_guess=None):
    here = str(Path(__file__).resolve().parent)
    if here not in sys.path:
        sys.path.insert(0, here)
    from reference import min_time_reference  # bench/reference.py (needs casadi)

    return min_time_reference(
        robot.model, move.start, move.goal, robot.tau_max, robot.v_max, a_max=robot.a_max,
        q_lower=robot.lower, q_upper=robot.upper, n_intervals=REF_INTERVALS, n_starts=REF_STARTS,
        q_guess=q_guess, T_guess=T_guess,
    )


# ------------------------------------------------------------------------------ one move
def bench_move(label, robot_name, start, goal, quick):
    r = load_robot(robot_name)
    robot = replace(r, coulomb=np.zeros(r.dof))  # friction-free, like the reference
    move = make_move(robot, start, goal)
    row = {"label": label}
    for key, _title, fn in METHODS:
        row[key] = timed(fn, robot, move, 1 if quick else REPEATS)
    row["ref"] = None
    if not quick:
        ref = reference(robot, move)
        ref["how"] = "cold"
        durations = {k: row[k]["traj"].duration for k, *_ in METHODS if "traj" in row[k]}
        if durations and min(durations.values()) < ref["T"] * (1 - BEAT_TOL):
            best = min(durations, key=durations.get)
            traj = row[best]["traj"]
            warm = reference(robot, move, q_guess=traj.q, T_guess=traj.duration)
            print(f"  {label}: {best} ({traj.duration:.4f} s) beat the reference "
                  f"({ref['T']:.4f} s); warm-started reference: {warm['T']:.4f} s "
                  f"({warm['status']})", file=sys.stderr)
            if warm["success"] and warm["T"] < ref["T"]:
                warm["how"] = f"warm-started from {best}; cold start gave {ref['T']:.4f} s"
                warm["solve_s"] += ref["solve_s"]
                ref = warm
            else:
                ref["how"] = (f"cold start kept; warm start from {best} gave {warm['T']:.4f} s "
                              f"({warm['status']})")
        row["ref"] = ref
    return row


# ------------------------------------------------------------------------------ printing
def cell(value, ref, verified=True):
    if value is None:
        return "fail"
    txt = f"{value:.4f}"
    if ref is not None:
        txt += f" ({value / ref:.3f})"
    return txt + ("" if verified else " NOT VERIFIED")


def table(rows):
    titles = ["move", "reference T s (solve s)", "thesis-GA t_F"]
    titles += [f"{t} re-timed" for _k, t, _f in METHODS]
    titles += [f"{t} s" for _k, t, _f in METHODS]
    lines = ["| " + " | ".join(titles) + " |", "|" + "---|" * len(titles)]
    notes = []
    for row in rows:
        ref = row["ref"]
        T = None if ref is None else ref["T"]
        if ref is None:
            rc = "skipped (--quick)"
        else:
            rc = f"{ref['T']:.4f} ({ref['solve_s']:.1f})"
            if ref["how"] != "cold":
                rc += " warm" if ref["how"].startswith("warm") else ""
                notes.append(f"{row['label']}: reference {ref['how']}")
            if not ref["success"]:
                rc += f" {ref['status']}"
        ga = row["ga"]
        cells = [row["label"], rc, cell(ga.get("t_f"), T)]
        for key, *_ in METHODS:
            res = row[key]
            if "traj" in res:
                tr = res["traj"]
                cells.append(cell(tr.duration, T, tr.verification.passed))
                if not tr.verification.passed:
                    notes.append(f"{row['label']}: {key} re-timing failed verification")
            else:
                cells.append("fail")
                notes.append(f"{row['label']}: {key}: {res['error']}")
        cells += [f"{row[k]['s']:.2f}" for k, *_ in METHODS]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines), notes


def starts_table(rows, key="def20"):
    """The default method's starts, each re-timed (planning.plan.retime_best records them)."""
    names = sorted({s for row in rows for s in row[key].get("by_start", {})})
    lines = ["| move | " + " | ".join(f"{n} start re-timed" for n in names) + " | kept |",
             "|" + "---|" * (len(names) + 2)]
    for row in rows:
        T = None if row["ref"] is None else row["ref"]["T"]
        by = row[key].get("by_start", {})
        cells = [cell(by.get(n), T) if n in by else "-" for n in names]
        lines.append(f"| {row['label']} | " + " | ".join(cells) + f" | {row[key].get('start', '-')} |")
    return "\n".join(lines)


# ------------------------------------------------------------------------------ compute
IMPORTS = ("gen2pac.cli, gen2pac.workflow.plan, gen2pac.planning.timeopt, gen2pac.planning.retime, gen2pac.model.derivatives, numpy, "
           "scipy.optimize, scipy.interpolate, pinocchio, toppra, toppra.algorithm, toppra.constraint")
COMPUTE_CASES = [("planar3", ["--robot", "planar3"], ""), ("vs6556g", ["--robot", "vs6556g"], ""),
                 ("kr6r900", ["--robot", "kr6r900"], ""), ("irb120", ["--robot", "irb120"], ""),
                 ("ur5 (bench/ur5, not shipped)", ["--urdf", str(Path(__file__).resolve().parent / "ur5" / "ur5.urdf")],
                  ", yourdfpy")]


def compute_table(repeats=5):
    """Planning compute of the default move: `gen2pac plan` wall time minus the bare import time of
    the modules it loads, both as subprocesses in this run, medians of ``repeats``."""
    import subprocess
    import tempfile

    exe = str(Path(sys.executable).parent / "gen2pac")
    lines = ["| move | gen2pac plan s (median, min..max) | bare import s (median) | planning compute s | target s |",
             "|---|---|---|---|---|"]
    for label, args, extra in COMPUTE_CASES:
        imp, run = [], []
        with tempfile.TemporaryDirectory() as tmp:
            for _ in range(repeats):
                t0 = time.perf_counter()
                subprocess.run([sys.executable, "-c", f"import {IMPORTS}{extra}"], check=True)
                imp.append(time.perf_counter() - t0)
                t0 = time.perf_counter()
                subprocess.run([exe, "plan", *args, "--out", f"{tmp}/out", "--force", "-q"], check=True)
                run.append(time.perf_counter() - t0)
        target = 1.5 if "ur5" in label else 0.5
        comp = statistics.median(run) - statistics.median(imp)
        lines.append(f"| {label} default move | {statistics.median(run):.2f} ({min(run):.2f}..{max(run):.2f}) | "
                     f"{statistics.median(imp):.2f} | {comp:.2f} | {target} |")
        print(lines[-1], file=sys.stderr, flush=True)
    return "\n".join(lines)


# ------------------------------------------------------------------------------ box bound
BOX_ROBOTS = ("vs6556g", "kr6r900", "irb120")
BOX_MOVES = 20  # random moves per robot, plus its default move
BOX_SEED = 24


@dataclass(frozen=True)
class _Job:  # what job.checks.keep_limits reads of a job
    robot: object
    limits_mode: str = "controller"
    controller_params: object = None


def plan_limits(robot):
    """The robot with the limits `gen2pac plan` keeps by default (job.checks.keep_limits:
    controller mode, the command limits less COMMAND_MARGIN where robot.toml gives them)."""
    from gen2pac.job.checks import keep_limits

    return keep_limits(_Job(robot), "controller")[0].robot


def box_table(moves_per_robot=BOX_MOVES, seed=BOX_SEED):
    """Per robot: the default move and ``moves_per_robot`` random ones (bench/random_moves.moves:
    uniform in 80 % of every joint range, seed ``seed``), planned as `gen2pac plan` does (default
    method, N = 20, seed 1, dt 8 ms, controller limits), each duration divided by the box bound
    (planning.sync.box_bound)."""
    from random_moves import moves as random_moves

    from gen2pac.planning.plan import plan
    from gen2pac.planning.sync import box_bound, synchronised

    lines = ["| robot | moves | synchronised profile passes torque | ratio to box bound median | worst | "
             "worst over all moves | compute s median |", "|---|---|---|---|---|---|---|"]
    every = ["| robot | start -> goal (deg) | box bound s | planned s | ratio | kept | at bound passes |",
             "|---|---|---|---|---|---|---|"]
    for name in BOX_ROBOTS:
        robot = plan_limits(load_robot(name))
        pairs = [(None, None), *random_moves(robot, moves_per_robot, seed)]
        ratios, passing, secs, errors = [], [], [], 0
        for start, goal in pairs:
            move = make_move(robot, start, goal)
            box = box_bound(robot, move.start, move.goal)
            t0 = time.perf_counter()
            try:
                res = plan(robot, move, "timeopt", GASettings(intervals=20), seed=SEED)
            except Gen2pacError as exc:
                errors += 1
                print(f"  {name} ({start}) -> ({goal}): {type(exc).__name__}: {exc}", file=sys.stderr)
                continue
            secs.append(time.perf_counter() - t0)
            at_bound = synchronised(robot, move.start, move.goal, 20, 0.008, beat_s=box) is not None
            ratio = res.trajectory.duration / box
            ratios.append(ratio)
            passing.append(at_bound)
            label = "default" if start is None else f"({start}) -> ({goal})"
            every.append(f"| {name} | {label} | {box:.4f} | {res.trajectory.duration:.4f} | {ratio:.5f} | "
                         f"{res.nodes.info.get('start', '-')} | {'yes' if at_bound else 'no'} |")
            print("   ", every[-1], file=sys.stderr, flush=True)
        r = np.array(ratios)
        ok = r[np.array(passing, dtype=bool)] if len(r) else r
        med = f"{np.median(ok):.5f}" if len(ok) else "-"
        worst = f"{ok.max():.5f}" if len(ok) else "-"
        lines.append(f"| {name} | {len(r)}{f' ({errors} errors)' if errors else ''} | {int(np.sum(passing))} | "
                     f"{med} | {worst} | {r.max():.5f} | {statistics.median(secs):.2f} |")
    return "\n".join(lines), "\n".join(every)


# ------------------------------------------------------------------------------ derivatives
def derivatives_table(repeats=30):
    """Torque partials for K states of the VS-6556G: pinocchio computeRNEADerivatives one state at
    a time (gen2pac/model/derivatives.py) against partials from the batched BatchRNEA (forward
    differences on qdd, exact since tau is linear in qdd; central differences on qd, exact since
    quadratic; central differences on q, step 1e-5): 1 + 5 n evaluations a state in one batch."""
    from gen2pac.model.derivatives import TorqueModel
    from gen2pac.model.dynamics import BatchRNEA

    robot = load_robot("vs6556g")
    n = robot.dof
    tm = TorqueModel(robot.model, np.zeros(n), 0.05)
    br = BatchRNEA(robot.model)
    rng = np.random.default_rng(0)
    E = np.eye(n)

    def batched(q, v, a, eps=1e-5):
        m = 1 + 5 * n
        Q, V, A = (np.repeat(x[:, None, :], m, axis=1) for x in (q, v, a))
        Q[:, 1:1 + n] += eps * E
        Q[:, 1 + n:1 + 2 * n] -= eps * E
        V[:, 1 + 2 * n:1 + 3 * n] += E
        V[:, 1 + 3 * n:1 + 4 * n] -= E
        A[:, 1 + 4 * n:] += E
        t = br(Q, V, A)
        tau = t[:, 0]
        dq = ((t[:, 1:1 + n] - t[:, 1 + n:1 + 2 * n]) / (2 * eps)).transpose(0, 2, 1)
        dv = ((t[:, 1 + 2 * n:1 + 3 * n] - t[:, 1 + 3 * n:1 + 4 * n]) / 2).transpose(0, 2, 1)
        da = (t[:, 1 + 4 * n:] - tau[:, None]).transpose(0, 2, 1)
        return tau, dq, dv, da

    lines = ["| states K | pinocchio per state us/state | BatchRNEA differences us/state | ratio | "
             "max rel. difference dtau/dq |", "|---|---|---|---|---|"]
    for K in (41, 123, 500):
        q, v, a = rng.uniform(-2, 2, (K, n)), rng.uniform(-2, 2, (K, n)), rng.uniform(-5, 5, (K, n))
        out = {}
        for key, fn in (("pin", lambda: tm.partials(q, v, a)), ("batch", lambda: batched(q, v, a))):
            fn()
            t0 = time.perf_counter()
            for _ in range(repeats):
                out[key] = fn()
            out[key + "_us"] = (time.perf_counter() - t0) / repeats / K * 1e6
        err = np.abs(out["pin"][1] - out["batch"][1]).max() / np.abs(out["pin"][1]).max()
        lines.append(f"| {K} | {out['pin_us']:.1f} | {out['batch_us']:.1f} | {out['batch_us'] / out['pin_us']:.1f} x | "
                     f"{err:.1e} |")
    return "\n".join(lines)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="skip the reference, one run per planner")
    ap.add_argument("--derivatives", action="store_true",
                    help="only the cost of the torque partials: pinocchio per state against batched differences")
    ap.add_argument("--compute", action="store_true",
                    help="only the planning compute of each default move (gen2pac plan minus imports)")
    ap.add_argument("--box", action="store_true",
                    help="only the planner against the box bound: 21 rest-to-rest moves per robot")
    args = ap.parse_args(argv)
    if args.box:
        t0 = time.perf_counter()
        text, every = box_table()
        print("# gen2pac plan against the box bound\n")
        print(f"gen2pac {code_version()}; {os.cpu_count()} CPUs, load average at end {os.getloadavg()[0]:.2f}; "
              f"per robot its default move and {BOX_MOVES} random moves (seed {BOX_SEED}), planned as "
              "`gen2pac plan` does (controller limits, friction included); box bound: the slowest joint "
              "alone within its speed and acceleration limits (planning.sync.box_bound)\n")
        print(text)
        print("\nEvery move:\n")
        print(every)
        print(f"\ntotal wall time {time.perf_counter() - t0:.0f} s")
        return
    if args.derivatives:
        print("# torque partials for the NLP's Jacobian\n")
        print(f"gen2pac {code_version()}; {os.cpu_count()} CPUs, load average {os.getloadavg()[0]:.2f}\n")
        print(derivatives_table())
        return
    if args.compute:
        print("# gen2pac planning compute\n")
        table = compute_table()
        print(f"gen2pac {code_version()}; {os.cpu_count()} CPUs, load average at end {os.getloadavg()[0]:.2f}\n")
        print(table)
        return
    t0 = time.perf_counter()
    rows = []
    for label, name, start, goal in MOVES:
        print(f"  benchmarking {label} ...", file=sys.stderr, flush=True)
        rows.append(bench_move(label, name, start, goal, args.quick))
    text, notes = table(rows)
    reps = 1 if args.quick else REPEATS
    print("# gen2pac planners vs a minimum-time reference\n")
    print(f"gen2pac {code_version()}; {os.cpu_count()} CPUs, load average at end "
          f"{os.getloadavg()[0]:.2f} (other processes make the compute times noisy)\n")
    print("All models FRICTION-FREE (Coulomb friction set to 0 for every method) because the "
          "reference models no friction.")
    print(f"Durations in s, (ratio to the reference T). Reference: direct collocation, "
          f"N={REF_INTERVALS}, {REF_STARTS} starts, IPOPT. thesis GA: seed {SEED}, default "
          f"GASettings (N=10); its t_F is penalty-based and not verified. Re-timed: TOPP-RA "
          f"(gen2pac.planning.retime), every one verified unless marked. line: {LINE_NODES} nodes. "
          f"default N=k: run_timeopt(GASettings(intervals=k)), seed {SEED}, re-timed with "
          f"retime's default n_grid=1000 (as gen2pac plan) or n_grid={FINE_GRID}. "
          f"Compute s: plan + re-time, median of {reps} run(s).\n")
    print(text)
    if notes:
        print()
    for n in notes:
        print(f"* {n}")
    print("\nThe default method (N=20) solves from two starts and keeps the shorter re-timed result; "
          "each start's result re-timed:\n")
    print(starts_table(rows))
    print(f"\ntotal wall time {time.perf_counter() - t0:.0f} s")


if __name__ == "__main__":
    main()
