"""The fit of the virtual controller's parameters to measured cycle times (``gen2pac calibrate
--fit``): a times.csv read, the least squares of :mod:`gen2pac.workflow.calibrate`'s docstring,
and the fitted figures written as a ``--controller-params`` file."""

from __future__ import annotations

import csv
import io
import math
import os
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from gen2pac.errors import UserError
from gen2pac.execution.params import ControllerParams
from gen2pac.workflow.calibrate import TIMES_HEADER, calibration_set, predict, prediction, read_back, render_program


@dataclass(frozen=True)
class FitResult:
    params: ControllerParams
    rows: list[dict]  # per program: name, measured_s, predicted_s (fitted), residual
    rms: float
    chains_measured: bool
    kept: tuple[str, ...] = ()  # axes whose figures were kept from the start parameters
    mode: str = "per axis"  # "per axis" (the calibration set measured) or "one factor" (plan programs only)


def row_target(row: dict) -> str:
    """The target a times.csv row belongs to: the folder that holds its program file (the
    calibration set's ``denso-rc7/CAL_...pac``, a plan's ``denso-rc7/times.csv`` row ``GAMOVE.pac``)."""
    path = row.get("path")
    return Path(path).parent.name if path is not None else Path(row["file"]).parent.name


def read_times(path: str | Path) -> list[dict]:
    """The rows of a times.csv with a measured time; each row's ``path`` is its file, relative to
    the times.csv's folder (or absolute)."""
    from gen2pac.textfile import read_text

    p = Path(path)
    text = read_text(p, "the times.csv of a calibration set (gen2pac calibrate --out writes it)", "--fit")
    reader = csv.DictReader(io.StringIO(text))
    if reader.fieldnames is None or not set(TIMES_HEADER) <= set(reader.fieldnames):
        raise UserError(f"{p}: not a gen2pac times.csv; its header must hold {', '.join(TIMES_HEADER)}")
    rows = []
    for lineno, row in enumerate(reader, start=2):
        cell = (row.get("measured_s") or "").strip()
        if not cell:
            continue
        try:
            t = float(cell)
        except ValueError:
            raise UserError(f"{p}:{lineno}: measured_s {cell!r} is not a number of seconds") from None
        if not (math.isfinite(t) and t > 0):
            raise UserError(f"{p}:{lineno}: measured_s {cell!r}: give the measured cycle time in seconds, > 0")
        rows.append({"program": row["program"], "file": row["file"], "measured_s": t, "line": lineno,
                     "path": os.path.abspath(p.parent / (row["file"] or "").strip())})
    if not rows:
        raise UserError(f"{p}: no measured_s filled in; measure the programs (README.txt) and write the seconds")
    return rows


# A fit is refused when the model, at its best, still misses the measured times by more than this
# (rms over the rows) or any row by more than ROW_MAX. With 1 % noise on every time the fit leaves
# 0.3-2 % rms (tests/workflow/test_calibrate.py); a controller's own timer is good to about 1 ms, or
# 0.1-0.3 % of the set's 0.3-2 s programs. Above 5 % rms the times are not the model's (a first run
# timed, external speed below 100 %, another program), and figures fitted to them would be written
# as measured; one row 10 % off is a wrong row, which pulls every figure it shares.
RMS_MAX = 0.05
ROW_MAX = 0.10
# Plausible fitted accelerations: a joint reaches its top speed within RAMP_MAX_S (the published
# ramps: 0.15-0.28 s, execution/params.estimate_params), and accelerates at most REACH_FACTOR
# times what the physics model's torque limits allow it alone (execution/params.torque_reach;
# the factor covers the model's estimated masses and torques).
RAMP_MAX_S = 1.0
REACH_FACTOR = 2.0
BOUND_DECADES = 3.0  # a fitted acceleration (or factor) stays within 10**3 of its prior either way
RANK_TOL = 1e-7  # singular values below this fraction of the largest: not determined


def _jacobian(residuals, x: np.ndarray) -> np.ndarray:
    """Forward differences of ``residuals`` at ``x`` (steps of 1e-5 in the log parameters)."""
    r0 = residuals(x)
    cols = []
    for k in range(len(x)):
        h = 1e-5 * max(1.0, abs(x[k]))
        xk = x.copy()
        xk[k] += h
        cols.append((residuals(xk) - r0) / h)
    return np.column_stack(cols) if cols else np.zeros((len(r0), 0))


def _undetermined(jac: np.ndarray, labels: list[str]) -> list[str] | None:
    """The parameters the measurements cannot tell apart (the largest components of the
    direction the times do not see), or None if the Jacobian has full column rank."""
    if jac.shape[1] == 0:
        return None
    norms = np.linalg.norm(jac, axis=0)
    scaled = jac / np.where(norms > 0, norms, 1.0)
    s, vt = np.linalg.svd(scaled, full_matrices=False)[1:]
    if jac.shape[0] >= jac.shape[1] and s[-1] > RANK_TOL * s[0] and np.all(norms > 0):
        return None
    if np.any(norms == 0):
        return [labels[k] for k in np.flatnonzero(norms == 0)]
    v = np.abs(vt[-1])
    return [labels[k] for k in np.flatnonzero(v > 0.2 * v.max())]


def _program_timer(robot, target: str, row: dict, progs: dict, where: str):
    """(``time(params) -> s``, the program as timed, whether it is a calibration-set program) of
    one measured row.

    A calibration program (by name) is rendered and read back; it ends where it starts, so its
    first run and the measured second run are the same. Any other row is the program file it
    names (e.g. a plan's GAMOVE.pac / GAMOVE_PATH.pac, read as ``gen2pac simulate`` reads it),
    timed as the second of two runs in a row (targets.choice.second_run_s): the measurement
    README.txt asks for, the move back to the start included."""
    if row["program"] in progs:
        pf = render_program(target, progs[row["program"]], robot)
        prog = read_back(target, pf, row["program"])
        return (lambda p: predict(target, prog, robot, p)), prog, True
    from dataclasses import replace as with_statements

    from gen2pac.targets.choice import second_run_s
    from gen2pac.targets.registry import readers
    from gen2pac.workflow.simulate import read_program

    path = Path(row["path"]) if row.get("path") else None
    if path is None or not path.is_file():
        raise UserError(f"{where}:{row['line']}: program {row['program']!r} is not in {robot.name}'s calibration set "
                        f"(made for another robot?) and its file {row['file']!r} is not there"
                        + (f" ({path})" if path is not None else "")
                        + "; give the program's path from the folder of this times.csv")
    fam = readers().get(path.suffix.lower())
    if fam is None or target not in {t.name for t in fam.targets}:
        raise UserError(f"{where}:{row['line']}: {row['file']!r} is not a {target} program; a times.csv holds one "
                        "target's programs")
    _fam, prog = read_program(path)
    twice = with_statements(prog, statements=list(prog.statements) * 2)
    return (lambda p: second_run_s(lambda pr: predict(target, pr, robot, p), prog)), twice, False


def _moved_axes(time, params: ControllerParams, dof: int) -> set[int]:
    """The axes whose acceleration changes the program's time."""
    t0 = time(params)
    axes = set()
    for j in range(dof):
        acc, dec = params.accel.copy(), params.decel.copy()
        acc[j] *= 1.1
        dec[j] *= 1.1
        if abs(time(replace(params, accel=acc, decel=dec)) - t0) > 1e-9 * max(t0, 1.0):
            axes.add(j)
    return axes


def _has_pass_motion(pred) -> bool:
    """Whether a motion starts before the one before it has ended. Exact stops alone make a time
    depend on 1 / a + 1 / d only; an overlap tells deceleration apart from acceleration."""
    ptp = [r for r in pred.motions if r.kind == "ptp"]
    return any(b.start_s < a.end_s - 1e-9 for a, b in zip(ptp, ptp[1:]))


def _involved(robot, target: str, row: dict, prog, time, in_set: bool, progs: dict,
              start: ControllerParams) -> tuple[set[int], bool]:
    """(the axes a measured program moves, whether it has pass motion). A calibration program's
    are read off its points and motions; a program file's off its predicted motions (an axis
    counts if its acceleration changes the time)."""
    if in_set:
        cal = progs[row["program"]]
        moved = {j for j in range(robot.dof) if any(abs(p[j] - cal.points[0][j]) > 0 for p in cal.points)}
        return moved, any(m.mode == "P" for m in cal.motions)
    return _moved_axes(time, start, robot.dof), _has_pass_motion(prediction(target, prog, robot, start))


def fit(robot, target: str, measured: list[dict], start: ControllerParams, where: str = "times.csv") -> FitResult:
    """Least squares (module docstring) from ``start``, over the figures the measured programs
    involve.

    With a calibration-set program among the rows ("per axis"): an axis' acceleration only if a
    measured program moves that axis, the deceleration ratio only if a measured program has pass
    motion, and the settling time; every other figure keeps its value in ``start``. With only
    other programs ("one factor", e.g. a plan's times.csv: the chosen program and the path
    program): one factor on every axis' acceleration and, if a program has pass motion, the
    deceleration ratio; the settling time is kept.

    A fit whose measurements cannot tell its figures apart (the Jacobian of the residuals is rank
    deficient) is refused, naming them; so is an acceleration or factor that runs to the bound
    (10**BOUND_DECADES from its prior)."""
    from scipy.optimize import least_squares

    progs = {p.name: p for p in calibration_set(robot)}
    n = robot.dof
    names = list(robot.controller_names)
    timed, axes, chains = [], set(), False
    for row in measured:
        time, prog, in_set = _program_timer(robot, target, row, progs, where)
        timed.append((row, time, in_set))
        moved_here, pass_here = _involved(robot, target, row, prog, time, in_set, progs, start)
        axes |= moved_here
        chains = chains or pass_here
    per_axis = any(in_set for _row, _t, in_set in timed)
    span = BOUND_DECADES * math.log(10.0)
    if per_axis:
        moved = sorted(axes)
        # the free parameters: log a_j of the moved axes, log(d / a) with pass motion, settle_s
        labels = ([f"{names[j]}'s acceleration" for j in moved] + (["the deceleration ratio"] if chains else [])
                  + ["settle_s"])
        ratio0 = math.log(float(np.mean(start.decel[moved] / start.accel[moved]))) if (chains and moved) else 0.0
        x0 = np.concatenate([np.log(start.accel[moved]), [ratio0] if chains else [], [start.settle_s]])
        lo = np.concatenate([x0[:len(moved)] - span, [-3.0] if chains else [], [0.0]])
        hi = np.concatenate([x0[:len(moved)] + span, [3.0] if chains else [], [5.0]])
        accel_keys = list(range(len(moved)))

        def params_of(x) -> ControllerParams:
            acc, dec = start.accel.copy(), start.decel.copy()
            acc[moved] = np.exp(x[:len(moved)])
            dec[moved] = acc[moved] * (math.exp(x[len(moved)]) if chains else 1.0)
            return replace(start, accel=acc, decel=dec, settle_s=float(x[-1]))
    else:
        moved = list(range(n))
        labels = ["one factor on every axis' acceleration"] + (["the deceleration ratio"] if chains else [])
        ratio0 = math.log(float(np.mean(start.decel / start.accel)))
        x0 = np.array([0.0] + ([ratio0] if chains else []))
        lo, hi = np.array([-span] + ([-3.0] if chains else [])), np.array([span] + ([3.0] if chains else []))
        accel_keys = [0]

        def params_of(x) -> ControllerParams:
            acc = start.accel * math.exp(x[0])
            dec = acc * math.exp(x[1]) if chains else start.decel * math.exp(x[0])
            return replace(start, accel=acc, decel=dec)

    def residuals(x):
        p = params_of(x)
        return np.array([time(p) / row["measured_s"] - 1.0 for row, time, _ in timed])

    def refuse(which: list[str], why: str):
        more = ("measure more programs of the set (README.txt): exact moves of several lengths and speeds on each "
                "axis you fit, and a pass-motion program for the deceleration") if per_axis else (
                "time both programs of the plan (the chosen program and the path program, README.txt), or measure "
                "the calibration set (gen2pac calibrate --out DIR)")
        raise UserError(
            f"{where}: {why} {' and '.join(which) if len(which) < 3 else ', '.join(which)} from the {len(measured)} "
            f"measured time{'s' if len(measured) != 1 else ''}; {more}")

    bad = _undetermined(_jacobian(residuals, x0), labels)
    if bad:
        refuse(bad, "cannot determine")
    sol = least_squares(residuals, np.clip(x0, lo + 1e-9, hi - 1e-9), bounds=(lo, hi), x_scale="jac", xtol=1e-10,
                        ftol=1e-12, gtol=1e-12)
    at_bound = [k for k in range(len(x0)) if k < len(labels) and labels[k] != "settle_s"
                and min(sol.x[k] - lo[k], hi[k] - sol.x[k]) < 1e-6]
    if at_bound and not per_axis:
        k = at_bound[0]
        raise UserError(f"{where}: the measured times cannot be matched: {labels[k]} ran to its limit "
                        f"({math.exp(sol.x[k]):.3g} times the start); check them (each is the second of two runs in "
                        "a row, the move back to the start included) and the program files they name")
    at_bound = [labels[k] for k in at_bound if k in accel_keys]
    if at_bound:
        refuse(at_bound, f"the times put {'this figure' if len(at_bound) == 1 else 'these figures'} more than "
                         f"10^{BOUND_DECADES:g} times away from {start.origin or 'the prior'}: cannot determine")
    bad = _undetermined(_jacobian(residuals, sol.x), labels)
    if bad:
        refuse(bad, "cannot determine")
    fitted = params_of(sol.x)
    if per_axis:
        kept = [names[j] for j in range(n) if j not in moved]
        fit_on = ", ".join(names[j] for j in moved)
        keep = f"; {', '.join(kept)} kept from {start.origin} (no measured program moves them)" if kept else ""
        prov = {"ptp_accel_deg_s2": f"fitted on {fit_on} by gen2pac calibrate to {len(measured)} measured times "
                                    f"({where})" + keep,
                "ptp_decel_deg_s2": (f"fitted on {fit_on}: the acceleration times one deceleration ratio fitted on "
                                     "the pass-motion programs" if chains else
                                     f"fitted on {fit_on}: taken equal to the fitted acceleration (no pass-motion "
                                     "program measured)") + keep,
                "settle_s": "fitted"}
        estimated = bool(kept) and start.estimated
    else:
        kept = []
        factor = math.exp(sol.x[0])
        prov = {"ptp_accel_deg_s2": f"{start.origin}'s figures times one factor {factor:.4f}, fitted by gen2pac "
                                    f"calibrate to {len(measured)} measured plan program times ({where}); the ratios "
                                    "between the axes kept (no calibration-set program measured)",
                "ptp_decel_deg_s2": f"fitted: the acceleration times one deceleration ratio {math.exp(sol.x[1]):.4f} "
                                    "(the pass motion of a measured program tells it apart)" if chains else
                                    f"{start.origin}'s figures times the same factor (no pass motion measured)",
                "settle_s": f"kept from {start.origin} (no calibration-set program measured)"}
        estimated = bool(start.estimated)
    fitted = replace(fitted, estimated=estimated, provenance=prov, origin=f"gen2pac calibrate --fit {where}")
    res = residuals(sol.x)
    rows = [{"program": row["program"], "measured_s": row["measured_s"],
             "predicted_s": row["measured_s"] * (1.0 + r), "residual": float(r)} for (row, _t, _s), r in zip(timed, res)]
    out = FitResult(fitted, rows, float(np.sqrt(np.mean(res**2))), chains, tuple(kept),
                    "per axis" if per_axis else "one factor")
    check_residuals(out, where)
    check_plausible(robot, fitted, moved, where)
    return out


def check_residuals(result: FitResult, where: str) -> None:
    """Refuse a fit that misses the measured times by more than RMS_MAX rms or a row by more than
    ROW_MAX (their comment says why), naming the worst rows."""
    worst = sorted(result.rows, key=lambda r: -abs(r["residual"]))
    if result.rms <= RMS_MAX and abs(worst[0]["residual"]) <= ROW_MAX:
        return
    shown = [r for r in worst if abs(r["residual"]) > ROW_MAX][:3] or worst[:3]
    rows = "; ".join(f"{r['program']} measured {r['measured_s']:.4f} s, predicted {r['predicted_s']:.4f} s, "
                     f"{100 * r['residual']:+.1f} %" for r in shown)
    raise UserError(
        f"{where}: the virtual controller fitted at its best misses the measured times by {100 * result.rms:.1f} % rms "
        f"(worst {100 * abs(worst[0]['residual']):.1f} %); a fit is kept within {100 * RMS_MAX:g} % rms and "
        f"{100 * ROW_MAX:g} % on every row (1 % timing noise leaves under 2 %); worst rows: {rows}; check them (each "
        "the second of two runs in a row at external speed 100 %, the move back to the start included) or leave "
        "them out; nothing written")


def check_plausible(robot, params: ControllerParams, axes, where: str) -> None:
    """Refuse fitted accelerations or decelerations of ``axes`` outside the plausible range:
    the joint's top speed reached within RAMP_MAX_S, at most REACH_FACTOR times the physics
    model's reach (their comment says why), naming each figure and its range."""
    from gen2pac.execution.params import torque_reach

    names = robot.controller_names
    v_max = robot.physics_only().v_max
    low = v_max / RAMP_MAX_S
    high = REACH_FACTOR * torque_reach(robot)
    bad = []
    for j in axes:
        for what, arr in (("acceleration", params.accel), ("deceleration", params.decel)):
            a = float(arr[j])
            if a < low[j]:
                bad.append(f"{names[j]}'s {what} {math.degrees(a):.1f} deg/s^2 (it would take {v_max[j] / a:.2f} s "
                           f"to reach its {math.degrees(v_max[j]):.0f} deg/s; plausible: at least "
                           f"{math.degrees(low[j]):.0f}, within {RAMP_MAX_S:g} s)")
            elif a > high[j]:
                bad.append(f"{names[j]}'s {what} {math.degrees(a):.0f} deg/s^2 (more than {REACH_FACTOR:g} times the "
                           f"{math.degrees(high[j] / REACH_FACTOR):.0f} deg/s^2 its torque limit gives it alone on "
                           "the physics model)")
    if bad:
        raise UserError(f"{where}: the fit gives implausible figures: {'; '.join(bad)}; check the measured times of the "
                        "programs that move these axes (each the second of two runs in a row at external speed 100 %); "
                        "nothing written")


def params_toml(result: FitResult, robot) -> bytes:
    """The fitted parameters as a ``--controller-params`` file; checked against the schema before
    it is returned (a figure that would be refused is an error here, not in plan)."""
    import tomllib

    from gen2pac.execution.params import _check

    p = result.params

    def num(v: float) -> str:
        return f"{v:.1f}" if abs(v) >= 100.0 else f"{v:.4g}"

    def arr(x):
        return "[" + ", ".join(num(math.degrees(float(v))) for v in x) + "]"

    def q(s: str) -> str:
        return '"' + s.replace("\\", "\\\\").replace('"', '\\"') + '"'

    lines = [f"# Controller parameters of the {robot.title}, fitted by gen2pac calibrate",
             f"# (rms residual {100 * result.rms:.2f} % over {len(result.rows)} measured programs"
             + (f"; {', '.join(result.kept)} kept as they were)." if result.kept else ")."),
             "# Use: gen2pac plan --controller-params THIS_FILE (or gen2pac simulate --controller-params).",
             "[controller]", f"ptp_accel_deg_s2 = {arr(p.accel)}", f"ptp_decel_deg_s2 = {arr(p.decel)}",
             f"settle_s = {p.settle_s:.4f}", f"estimated = {'true' if p.estimated else 'false'}", "",
             "[controller.provenance]"]
    lines += [f"{k} = {q(v)}" for k, v in p.provenance.items()]
    text = "\n".join(lines) + "\n"
    _check(tomllib.loads(text)["controller"], robot.dof, "the fitted parameters")  # never write what plan refuses
    return text.encode("ascii", errors="replace")
