"""A virtual FANUC controller for TP joint moves, timed by gen2pac.execution. Its rules are this
plug-in's assumptions, not FANUC's (no FANUC motion document was used; README.md says so):

- each ``J P[n] s%`` is one synchronised trapezoid in joint space at s % of every axis' maximum
  speed (the override, ``ext_speed``, scales the speed too), accelerating and decelerating at the
  robot's ``[controller]`` PTP figures at 100 % (``ACC100``, the default);
- ``FINE``: the robot stops at the point and settles (``settle_s``); ``CNT100``: the next motion
  starts when this one starts to decelerate, the two superposed (as DENSO's ``@P``); ``CNT0`` ..
  ``CNT99``: the next motion starts when this one's command arrives;
- ``DO`` takes no time, ``WAIT DI`` is taken as met, ``WAIT t(sec)`` waits;
- the robot stands at the first move's target when the program starts.
"""

from __future__ import annotations

import numpy as np

from gen2pac.errors import UserError
from gen2pac.execution.engine import Dwell, Prediction, Ptp, execute
from gen2pac_fanuc.read import TpAction, TpProgram

MODEL = ("FANUC J (plug-in example): synchronised trapezoid per motion; CNT100 starts the next motion at the "
         "start of deceleration (superposed); FINE adds the settling time")
ASSUMPTIONS = (
    "the plug-in's own model: trapezoidal ramps at the robot's [controller] PTP figures (ACC100)",
    "speed s % of each axis' maximum, times the override {ext:g} %",
    "CNT100 blends from the start of deceleration; CNT0..99 ends when the command arrives; FINE settles",
    "WAIT DI conditions are already met; DO takes no time",
    "the robot stands at the first move's target when the program starts",
)


def joint_target(robot, prog: TpProgram, point: int, line) -> np.ndarray:
    where = f"{prog.filename or prog.name or 'program'}:{line}" if line else (prog.filename or "program")
    deg = list(prog.points[point])
    if len(deg) != robot.dof:
        raise UserError(f"{where}: P[{point}] has {len(deg)} joint values, the robot {robot.dof}")
    return robot.from_controller_deg(np.array(deg, dtype=float))


def predict(prog: TpProgram, robot, params, ext_speed: float = 100.0) -> Prediction:
    """Time ``prog`` on ``robot`` (module docstring)."""
    if not prog.moves:
        raise UserError(f"{prog.filename or prog.name}: the program has no J move to time")
    ext = float(ext_speed) / 100.0
    steps = []
    for st in prog.statements:
        if isinstance(st, TpAction):
            if st.kind == "SEC":
                steps.append(Dwell(st.seconds, f"WAIT {st.seconds:g}(sec)", st.line))
            else:
                steps.append(Dwell(0.0, f"{'WAIT DI' if st.kind == 'DI' else 'DO'}[{st.io}]", st.line))
            continue
        f_v = st.speed / 100.0 * ext
        release = "settle" if st.term == "FINE" else ("decel" if st.term == "CNT100" else "end")
        steps.append(Ptp(joint_target(robot, prog, st.point, st.line), robot.v_max * f_v, params.accel, params.decel,
                         release=release, label=f"P[{st.point}]", line=st.line,
                         detail=f"{st.term} speed {100 * f_v:.4g} %"))
    q0 = next(s.target for s in steps if isinstance(s, Ptp))
    return execute(q0, steps, params.settle_s, model=MODEL, parameters_estimated=params.estimated,
                   assumptions=tuple(a.format(ext=ext_speed) for a in ASSUMPTIONS))
