"""The main job as plain functions: plan (GA -> re-timing) and render (program model -> files)."""

from __future__ import annotations

from dataclasses import asdict, dataclass, replace
from typing import Callable

import numpy as np

from . import __version__
from .blas import one_blas_thread
from .errors import PlanningError, UserError
from .ga import GASettings, NodePath
from .job import Move, check_gravity_feasible
from .program import Program, build_program
from .retime import Trajectory, retime
from .robot import Robot
from .targets import Target, check_name, context, fmt, render

METHODS = ("timeopt", "thesis")
DEFAULT_METHOD = "timeopt"


@dataclass(frozen=True)
class PlanResult:
    robot: Robot
    move: Move
    method: str
    seed: int
    settings: GASettings
    nodes: NodePath
    trajectory: Trajectory


def plan(
    robot: Robot,
    move: Move,
    method: str = DEFAULT_METHOD,
    settings: GASettings = GASettings(),
    seed: int = 1,
    dt: float = 0.008,
    progress: Callable[[int], None] | None = None,
) -> PlanResult:
    """Plan node points with ``method`` and re-time them; raises on infeasible input."""
    if method not in METHODS:
        raise UserError(f"--method {method!r}; valid: {', '.join(METHODS)}")
    if move.is_null:
        deg = ", ".join(f"{x:g}" for x in move.start_deg)
        raise UserError(
            f"--start equals --goal (J = ({deg}) deg): there is no motion to plan; gen2pac plans "
            "moves between two different poses, give a --goal that differs from --start"
        )
    if not dt > 0 or dt > 1.0:
        raise UserError(f"--dt {dt!r}: give a sample period in seconds, 0 < dt <= 1")
    settings.validate()
    line = np.linspace(move.start, move.goal, 21)
    check_gravity_feasible(robot, line)
    rng = np.random.default_rng(seed)
    with one_blas_thread():  # results must not depend on the machine's core count (see blas.py)
        if method == "thesis":
            from .ga import run_thesis_ga

            nodes = run_thesis_ga(robot, move.start, move.goal, settings, rng, progress=progress)
        else:
            from .timeopt import run_timeopt

            nodes = run_timeopt(robot, move.start, move.goal, settings, rng, progress=progress)
        nodes, traj = retime_best(robot, move, nodes, method, settings.intervals, dt=dt)
    return PlanResult(robot, move, method, seed, settings, nodes, traj)


def retime_best(robot: Robot, move: Move, nodes: NodePath, method: str, intervals: int,
                dt: float = 0.008, **retime_kw) -> tuple[NodePath, Trajectory]:
    """Re-time the planned result and its alternatives; keep the shortest verified trajectory.

    Each re-timing costs about 30 ms. The planner ranks its results by its own t_F; what the user
    gets is the re-timed duration, so that decides. For the thesis method a failure is final. For
    the default method, if no planned path can be re-timed (e.g. one grazes a joint limit between
    samples), the documented fallback is the straight line through ``intervals + 1`` nodes, which
    can always be re-timed when gravity can be held along it (checked before planning)."""
    best = None
    failures = []
    retimed = {}
    for cand in (nodes, *nodes.alternatives):
        check_gravity_feasible(robot, cand.q)
        try:
            tr = retime(robot, cand.q, dt=dt, path_q=cand.path, node_index=cand.path_node_index, **retime_kw)
        except PlanningError as exc:
            if method == "thesis":
                raise
            failures.append(f"{cand.info.get('start', method)}: {exc}")
            continue
        retimed[cand.info.get("start", method)] = round(tr.duration, 6)
        if best is None or tr.duration < best[1].duration:
            best = (cand, tr)
    if best is not None:
        cand, traj = best
        info = dict(cand.info)
        if nodes.alternatives:
            info["retimed_duration_s"] = retimed
        if failures:
            info["not_retimeable"] = failures
        return replace(cand, alternatives=(), info=info), traj
    nodes = replace(
        nodes, q=np.linspace(move.start, move.goal, intervals + 1), path=None, path_node_index=None,
        alternatives=(), info={**nodes.info, "fallback": f"straight line ({'; '.join(failures)})"},
    )
    return nodes, retime(robot, nodes.q, dt=dt, **retime_kw)


def peak_summary(values: np.ndarray, names) -> str:
    j = int(np.argmax(values))
    return f"{100.0 * float(values[j]):.1f} % ({names[j]})"


def plan_dict(res: PlanResult, program: Program, targets: list[Target]) -> dict:
    r = res.robot
    t = res.trajectory
    info = {k: v for k, v in t.info.items() if k != "compute_ms"}  # no timings: same seed, same bytes
    return {
        "gen2pac_version": __version__,
        "robot": {
            "name": r.name,
            "title": r.title,
            "dynamics_estimated": r.is_estimated,
            "estimated": list(r.estimated),
            "provenance": r.provenance,
            "payload": {"mass_kg": r.payload.mass, "com_m": list(r.payload.com), "inertia_kgm2": list(r.payload.inertia)},
        },
        "limits": r.limits_table(),
        "move": {"start_deg": list(res.move.start_deg), "goal_deg": list(res.move.goal_deg)},
        "seed": res.seed,
        "method": res.method,
        "ga_settings": asdict(res.settings),
        "planner": res.nodes.info,
        "node_points_deg": [[round(float(x), 6) for x in row] for row in r.to_controller_deg(res.nodes.q)],
        "planner_node_times_s": [float(x) for x in res.nodes.t],
        "duration_s": round(t.duration, 6),
        "verification": t.verification.as_dict(r.controller_names),
        "retiming": info,
        "program": {
            "name": program.name,
            "points": [{"J": p.number, "deg": [round(x, 6) for x in p.deg], "time_s": round(p.time_s, 6)} for p in program.points],
            "segments": [
                {"to_J": program.points[s.point].number, "pass": s.pass_mode, "speed_pct": s.speed_pct,
                 "accel_pct": s.accel_pct, "decel_pct": s.decel_pct, "time_s": round(s.time_s, 6)}
                for s in program.segments
            ],
        },
        "targets": [tg.name for tg in targets],
        "history": res.nodes.history,
    }


def max_point_number(targets: list[Target]) -> int | None:
    """The last J variable number every one of ``targets`` has (None: no limit)."""
    return min((tg.max_point_number for tg in targets if tg.max_point_number is not None), default=None)


def render_files(
    res: PlanResult,
    targets: list[Target],
    name: str,
    title: str | None = None,
    points: int | None = None,
    start_index: int = 10,
    degrees_csv: bool = False,
) -> dict[str, bytes]:
    """Every output file of the job: {relative path: bytes}."""
    from .output import plan_json, trajectory_csv

    for tg in targets:
        check_name(tg, name)
    max_num = max_point_number(targets)
    r = res.robot
    program = build_program(
        r, res.trajectory, name, title or f"{name}: time-optimal move by gen2pac",
        start_number=start_index, points=points, max_number=max_num,
    )
    ver = res.trajectory.verification
    meta = {
        "version": __version__,
        "method": res.method,
        "seed": res.seed,
        "peak_torque": peak_summary(ver.torque, r.controller_names),
        "peak_velocity": peak_summary(ver.velocity, r.controller_names),
        "estimated": list(r.estimated),
        "dt": fmt(res.trajectory.t[1] - res.trajectory.t[0], 4) if len(res.trajectory.t) > 1 else "0",
        "check_period": f"{1000.0 * ver.period_s:.1f} ms",
        "limit_use": [
            {
                "joint": r.controller_names[j],
                "torque": f"{100.0 * ver.torque[j]:5.1f} %",
                "velocity": f"{100.0 * ver.velocity[j]:5.1f} %",
                "acceleration": "-" if ver.acceleration is None else f"{100.0 * ver.acceleration[j]:5.1f} %",
            }
            for j in range(r.dof)
        ],
    }
    files: dict[str, bytes] = {}
    for tg in targets:
        for fname, data in render(tg, context(tg, program, meta)).items():
            files[f"{tg.folder}/{fname}"] = data
        for fname, deg in tg.trajectory_files:
            files[f"{tg.folder}/{fname}"] = trajectory_csv(res.trajectory, degrees=deg)
    files["trajectory.csv"] = trajectory_csv(res.trajectory)
    if degrees_csv:
        files["trajectory_deg.csv"] = trajectory_csv(res.trajectory, degrees=True)
    files["plan.json"] = plan_json(plan_dict(res, program, targets))
    return files
