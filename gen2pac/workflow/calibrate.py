"""Calibration of the virtual controller from measured cycle times (``gen2pac calibrate``).

Real PTP limits are only known where a user can measure them: in WINCAPS III (ArmPlayerPlus's
cycle time), in RobotStudio, on the robot. The calibration set is a list of small programs whose
times depend on the unknowns in different ways, each there and back (a program ends where it
starts, so every run after the first is the same):

- per axis j, single exact moves of three lengths (:data:`LENGTHS_DEG`, at most 80 % of the range)
  at 100, 50 and 25 % speed: their times give the axis' ``1 / a_j + 1 / d_j`` and the settling time;
- per axis, the same lengths out with pass motion (DENSO ``@P``, KUKA ``C_PTP``, ABB zones) and
  back exactly, at 100 and 50 %: an overlap starts at the start of deceleration, so these times
  separate acceleration from deceleration (out-and-back: ``2 D / v + v / a + settle`` against the
  exact round trip's ``2 D / v + v / a + v / d + 2 settle`` for a trapezoid);
- on the main axis (J1), chains of 3 and 11 points with pass motion at 100 and 50 %.

How many: the issue that asked for calibration named the exact moves at 100 and 50 % and the two
chains (38 programs). With 1 % noise on every time, that set leaves the fitted figures with up to
2.7 % standard error (DENSO) and all 13 within 3 % about one time in 25 (Cramer-Rao bound of the
fit; bench/calibration.py). The 25 % exact moves and the out-and-back programs (94 programs) bring
it to 1.1 % and 24 in 25 for DENSO, 4 in 5 for ABB, 2 in 5 for KUKA (its C_PTP blend zone
hides more of the deceleration). Any subset can be measured: the fit uses the rows with a time.

The fit (:func:`fit`) is least squares on the relative residuals ``predicted / measured - 1``, the
predictions made by the family's virtual controller on the programs as written (read back from
their text), over ``log a_j`` (one per axis), ``log(d / a)`` (one ratio for every axis) and
``settle_s``. Without a measured pass-motion program (one whose motions overlap) the ratio stays 1.
Only what the measured programs involve is fitted: an axis no measured program moves keeps its acceleration and
deceleration from the start parameters (the provenance says which were fitted, which kept), and
a set of times that cannot tell the fitted figures apart (rank-deficient Jacobian, e.g. one time
for an acceleration and the settling time) is refused, naming them. The written file is checked
against the schema, so plan and simulate accept it.

A times.csv row may also name any program file (its ``file`` relative to the times.csv's folder):
the DENSO output of ``gen2pac plan`` writes ``times.csv`` beside the chosen program and the path
program (the plan as the thesis wrote it, every node with ``@P``), and these rows are read from
their files and timed as the second of two runs in a row, the way README.txt asks the user to
measure them. Beside calibration-set rows they take part in the fit above (their residuals test
the pass-motion model on the plan); alone, the fit has one factor on every axis' acceleration and,
with pass motion, the deceleration ratio (two times, two figures), the settling time kept. The
target of a row is the folder that holds its file.
"""

from __future__ import annotations

import csv
import io
from dataclasses import dataclass

import numpy as np

from gen2pac.errors import UserError
from gen2pac.execution.params import ControllerParams

LENGTHS_DEG = (5.0, 15.0, 45.0)
SPEEDS = (100, 50, 25)  # exact moves
REV_SPEEDS = (100, 50)  # pass-motion programs
CHAIN_POINTS = (3, 11)
CHAIN_SPAN_DEG = 90.0
FAMILIES = {"denso-rc7": "denso", "denso-rc8": "denso", "kuka-krc4": "kuka", "abb-irc5": "abb"}
TIMES_HEADER = ("program", "file", "description", "predicted_s", "measured_s")
CAL_START_INDEX = 80  # first point number: J80.. leaves the low J variables (taught points) and plan's J10.. alone


@dataclass(frozen=True)
class CalMotion:
    point: int  # index into CalProgram.points
    mode: str  # "E" exact, "P" pass
    speed: int  # %


@dataclass(frozen=True)
class CalProgram:
    """One calibration program: its points (controller degrees) and motions; the first motion
    goes to where the robot stands when the program is measured (run it twice)."""

    name: str
    description: str
    points: tuple[tuple[float, ...], ...]
    motions: tuple[CalMotion, ...]


def base_pose(robot) -> np.ndarray:
    """The middle of every joint's range (controller degrees), where the calibration moves start."""
    lo, hi = robot.controller_range_deg()
    return np.round((lo + hi) / 2.0, 3)


def _pair(base: np.ndarray, j: int, length: float) -> tuple[tuple[float, ...], tuple[float, ...]]:
    a, b = base.copy(), base.copy()
    a[j] -= length / 2.0
    b[j] += length / 2.0
    return tuple(a), tuple(b)


def calibration_set(robot) -> list[CalProgram]:
    """The programs of the module docstring, in the order of times.csv: the exact moves first
    (enough for the accelerations, with deceleration = acceleration), then the pass-motion
    programs (for the deceleration)."""
    lo, hi = robot.controller_range_deg()
    base = base_pose(robot)
    names = robot.controller_names
    exact, passing = [], []
    for j in range(robot.dof):
        for length in LENGTHS_DEG:
            length = min(length, 0.8 * float(hi[j] - lo[j]))
            pts = _pair(base, j, length)
            tag = f"{length:g}".replace(".", "p")
            for speed in SPEEDS:
                exact.append(CalProgram(f"CAL_{names[j]}_{tag}_{speed}",
                                        f"{names[j]} {length:g} deg there and back, exact stops, {speed} % speed", pts,
                                        (CalMotion(0, "E", 100), CalMotion(1, "E", speed), CalMotion(0, "E", speed))))
            for speed in REV_SPEEDS:  # out with pass motion, back exactly
                passing.append(CalProgram(f"CAL_{names[j]}_REV{tag}_{speed}",
                                          f"{names[j]} {length:g} deg out with pass motion, back exactly, {speed} % speed",
                                          pts, (CalMotion(0, "E", 100), CalMotion(1, "P", speed), CalMotion(0, "E", speed))))
    span = min(CHAIN_SPAN_DEG, 0.8 * float(hi[0] - lo[0]))
    for k in CHAIN_POINTS:
        pts = []
        for x in np.linspace(-span / 2.0, span / 2.0, k):
            p = base.copy()
            p[0] += x
            pts.append(tuple(np.round(p, 3)))
        for speed in REV_SPEEDS:
            motions = [CalMotion(0, "E", 100)] + [CalMotion(i, "P", speed) for i in range(1, k - 1)]
            motions += [CalMotion(k - 1, "E", speed), CalMotion(0, "E", speed)]
            passing.append(CalProgram(f"CAL_{names[0]}_CHAIN{k}_{speed}",
                                      f"{names[0]} {span:g} deg through {k} points with pass motion, exact stop at the "
                                      f"end, back exactly, {speed} % speed", tuple(pts), tuple(motions)))
    return exact + passing


# ---------------------------------------------------------------------------- rendering
def _fmt(x: float) -> str:
    from gen2pac.targets.base import fmt

    return fmt(x, 3)


def render_program(target: str, prog: CalProgram, robot, start_index: int = CAL_START_INDEX) -> dict[str, bytes]:
    """The program's file(s) for ``target`` ({file name: bytes}); its points are numbered from
    ``start_index`` (DENSO J variables, KUKA XP, ABB jt)."""
    from gen2pac.targets import TARGETS
    from gen2pac.targets.base import _env

    tg = TARGETS[target]
    n0 = start_index
    pts = []
    for i, p in enumerate(prog.points):
        vals = [_fmt(x) for x in p]
        six = vals + ["0.000"] * (6 - len(vals))
        pts.append({"num": str(n0 + i), "joints": ", ".join(vals), "robax": ",".join(six),
                    "e6axis": ",".join(f"A{k + 1} {v}" for k, v in enumerate(six)) + ",E1 0.0,E2 0.0,E3 0.0,E4 0.0,E5 0.0,E6 0.0"})
    # KUKA's $ACC_AXIS is set apart from $VEL_AXIS: at speed s % it gets s^2 / 100 %, as DENSO's
    # speed rule does to accelerations, so that slow programs weigh accelerations against settling
    moves = [{"num": str(n0 + m.point), "mode": m.mode, "speed": str(m.speed), "acc": f"{m.speed * m.speed / 100:g}"}
             for m in prog.motions]
    ctx = {"name": prog.name, "title": f"{prog.name}: gen2pac calibration", "description": prog.description,
           "points": pts, "moves": moves, "proc": abb_proc(prog.name)}
    env = _env()
    ext = {"denso-rc7": (".pac",), "denso-rc8": (".pcs",), "kuka-krc4": (".src", ".dat"), "abb-irc5": (".mod",)}[target]
    out = {}
    for e in ext:
        text = env.get_template(f"_calibration/{target}{e}.j2").render(**ctx)
        out[prog.name + e] = text.replace("\r\n", "\n").replace("\n", tg.newline).encode(tg.encoding)
    return out


def abb_proc(name: str) -> str:
    """The one procedure of an ABB calibration module (the module name + ``_RUN``: a module and a
    routine may not share a name, and every module of the set can be loaded at once)."""
    return f"{name}_RUN"


DRIVER_NAME = "CAL_RUN"
# per family: the clock, the printing statement, how a program is called, and the syntax of the
# driver no source confirmed / that the sources do (docs/syntax-sources.md, "Calibration driver")
DRIVER_FACTS = {
    "denso-rc7": dict(clock="TIMER, ms", printer="PRINTDBG", call="CALL, TAKEARM, MOTOR ON and GIVEARM",
                      unverified="the TIMER system variable (ms), PRINTDBG, STR$, DEFSNG, and CALL of another "
                                 "program that takes the arm itself",
                      verified="TAKEARM, MOTOR ON, MOVE P, GIVEARM, DEFINT, J variables"),
    "denso-rc8": dict(clock="Timer, ms", printer="PrintMsg", call="Call, TakeArm, Motor On and GiveArm",
                      unverified="the Timer function (ms), Call with a program's name (DENSO's samples call "
                                 "Subs), the range of Integer, and whether PrintMsg waits for the pendant",
                      verified="Dim ... As Integer, PrintMsg with & joining text and numbers, TakeArm, Motor On, "
                               "Move P"),
    "kuka-krc4": dict(clock="$TIMER[1], ms", printer="MsgNotify", call="the call, BAS(#INITMOV,0)",
                      unverified="SWRITE (formatting the seconds into the line), StrClear as a function, calling "
                                 "another program by its name, and DECL of arrays, STATE_T and CHAR in a .dat",
                      verified="$TIMER_STOP[1] = TRUE / $TIMER[1] = 0 / $TIMER_STOP[1] = FALSE, $TIMER in ms, "
                               "WAIT SEC 0 stopping the advance run, MsgNotify(text, sender)"),
    "abb-irc5": dict(clock="ClkReset, ClkStart, ClkStop, ClkRead, s", printer="TPWrite", call="the procedure call",
                     unverified="nothing beyond the sources' examples; the procedure calls across modules are "
                                "plain RAPID",
                     verified="VAR clock, ClkReset, ClkStart, ClkStop, ClkRead, TPWrite \\Num, LOCAL CONST "
                              "jointtarget"),
}


def driver_files(target: str, progs: list[CalProgram], rows: list[tuple]) -> dict[str, bytes]:
    """The driver program(s) for ``target``: every program called twice, the second call timed
    with the controller's clock and printed as a times.csv line (program, file, two empty
    columns, the seconds appended by the controller)."""
    from gen2pac.targets import TARGETS
    from gen2pac.targets.base import _env

    tg = TARGETS[target]
    programs = [{"row": str(k + 1), "name": prog.name, "proc": abb_proc(prog.name), "description": prog.description,
                 "line": f"{row[0]},{row[1]},,,"} for k, (prog, row) in enumerate(zip(progs, rows))]
    ctx = {"name": DRIVER_NAME, "title": f"{DRIVER_NAME}: gen2pac calibration driver", "programs": programs,
           "header": ",".join(TIMES_HEADER)}
    ext = {"denso-rc7": (".pac",), "denso-rc8": (".pcs",), "kuka-krc4": (".src", ".dat"), "abb-irc5": (".mod",)}[target]
    out = {}
    for e in ext:
        text = _env().get_template(f"_calibration/{target}-run{e}.j2").render(**ctx)
        out[DRIVER_NAME + e] = text.replace("\r\n", "\n").replace("\n", tg.newline).encode(tg.encoding)
    return out


def read_back(target: str, files: dict[str, bytes], name: str):
    """The family program of one calibration program, read from its text."""
    fam = FAMILIES[target]
    if fam == "denso":
        from gen2pac.targets.denso.read import read_pac

        key = next(k for k in files if k.startswith(name) and k.lower().endswith((".pac", ".pcs")))
        return read_pac(files[key], key)
    if fam == "kuka":
        from gen2pac.targets.kuka.read import read_krl

        return read_krl(files[name + ".src"], files[name + ".dat"], name + ".src", name + ".dat")
    from gen2pac.targets.abb.read import read_rapid

    return read_rapid(files[name + ".mod"], name + ".mod")


def prediction(target: str, prog, robot, params: ControllerParams):
    """The family's virtual controller on ``prog``: its Prediction."""
    fam = FAMILIES[target]
    if fam == "denso":
        from gen2pac.targets.denso.controller import predict as run
    elif fam == "kuka":
        from gen2pac.targets.kuka.controller import predict as run
    else:
        from gen2pac.targets.abb.controller import predict as run
    return run(prog, robot, params)


def predict(target: str, prog, robot, params: ControllerParams) -> float:
    return prediction(target, prog, robot, params).cycle_s


def check_start_index(target: str, robot, start_index: int) -> tuple[int, int]:
    """The first and last point number the set uses from ``start_index``; refused past the
    target's last variable (DENSO J99)."""
    from gen2pac.targets import TARGETS

    last = start_index + max(len(p.points) for p in calibration_set(robot)) - 1
    top = TARGETS[target].max_point_number
    if start_index < 0 or (top is not None and last > top):
        raise UserError(f"--start-index {start_index}: the calibration programs use points {start_index}..{last}"
                        + (f", past J{top}, the last J variable of {target}" if top is not None and last > top else "")
                        + f"; give 0 <= --start-index <= {(top if top is not None else last) - (last - start_index)}")
    return start_index, last


def calibration_files(robot, target: str, params: ControllerParams,
                      start_index: int = CAL_START_INDEX) -> dict[str, bytes]:
    """Every file of the calibration set: the programs (in ``<target>/``), times.csv, README.txt."""
    if target not in FAMILIES:
        raise UserError(f"--target {target!r}: calibration programs exist for {', '.join(FAMILIES)}")
    if robot.dof > 6 and FAMILIES[target] != "denso":
        raise UserError(f"{target}: the robot has {robot.dof} joints; this target writes at most 6 robot axes")
    first, last = check_start_index(target, robot, start_index)
    files: dict[str, bytes] = {}
    rows = []
    for prog in calibration_set(robot):
        pf = render_program(target, prog, robot, start_index)
        for k, v in pf.items():
            files[f"{target}/{k}"] = v
        pred = predict(target, read_back(target, pf, prog.name), robot, params)
        main = next(k for k in pf if not k.endswith(".dat"))
        rows.append((prog.name, f"{target}/{main}", prog.description, f"{pred:.4f}", ""))
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(TIMES_HEADER)
    w.writerows(rows)
    files["times.csv"] = buf.getvalue().encode("ascii")
    progs = calibration_set(robot)
    for k, v in driver_files(target, progs, rows).items():
        files[f"{target}/{k}"] = v
    from gen2pac.targets.base import _env

    fam = FAMILIES[target]
    facts = DRIVER_FACTS[target]
    prefix = {"denso": "J", "kuka": "XP", "abb": "jt"}[fam]
    ext = {"denso-rc7": ".pac", "denso-rc8": ".pcs", "kuka-krc4": ".src", "abb-irc5": ".mod"}[target]
    files["README.txt"] = _env().get_template("_calibration/README.txt.j2").render(
        title=robot.title, target=target, family=fam, count=len(rows), origin=params.origin, robot=robot.name,
        base=", ".join(f"{n} {v:g}" for n, v in zip(robot.controller_names, base_pose(robot))),
        main_axis=robot.controller_names[0], points=f"{prefix}{first}..{prefix}{last}", driver=DRIVER_NAME,
        driver_file=DRIVER_NAME + ext, example=f"{rows[0][0]},{rows[0][1]},,,", **facts).encode("ascii")
    return files
