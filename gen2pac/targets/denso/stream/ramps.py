"""The stop ramps, checked before anything is streamed (:func:`check_stop_ramps`).

A stream stopped while the arm moves (Ctrl-C, a late or malformed reply, an error of gen2pac's)
first sends :func:`gen2pac.targets.denso.stream.command.stop_ramp`: from the last two points sent
to rest, every axis within 95 % of its command acceleration, along the last velocity (at 99.5 %
where 95 % would end outside the range). The ramp is within the command limits by
construction, but not by construction within the joint range (it runs on past the planned path,
which may have been braking for a range end at up to 99 % of the limit) or the torque limits (the
command acceleration may be more than the arm can give at that pose). So before the first
packet, the ramp that a stop at each sent point would send is built exactly as the session builds
it and checked like the trajectory (``setpoints.check_setpoints``): positions against the stricter
of the robot's and plan.json's range, torques recomputed with pinocchio (``retime.inverse_dynamics``,
Coulomb friction in the direction of the motion, and at rest in the direction it stopped) against
the torque limits with the same 0.5 % tolerance. A ramp that fails is an error naming the setpoint,
the axis, the value and the limit; nothing is streamed.
"""

from __future__ import annotations

import math

from gen2pac.errors import InfeasibleError
from gen2pac.targets.denso.stream.command import START_COPIES, framed, stop_ramp


def stream_range(job):
    """(lo, hi) controller degrees: the stricter of the robot's range and plan.json's."""
    import numpy as np

    lo_r, hi_r = job.robot.controller_range_deg()
    return np.maximum(job.lo_deg, lo_r), np.minimum(job.hi_deg, hi_r)


def _move_of(sp, row: int) -> int | None:
    """The index of the job's move that trajectory row ``row`` belongs to (None: no segments)."""
    for a, b, i in sp.segments:
        if a <= row < b:
            return i
    return sp.segments[-1][2] if sp.segments else None


def check_stop_ramps(job, sp) -> dict:
    """Build the stop ramp from every sent point (the framed setpoints: start copies, trajectory,
    end repeats) and check it (module docstring); raise :class:`InfeasibleError` at the first
    ramp that leaves the range or needs more torque than the limits, else return ``{"ramps": how
    many were checked (not at rest), "torque": (peak use, axis), "margin_deg": (the least
    distance of a ramp's end to its range end, axis), "longest": the most setpoints of one ramp}``."""
    import numpy as np

    from gen2pac.planning.retime import REST_SPEED, TOLERANCE, inverse_dynamics

    robot = job.robot
    names = robot.controller_names
    out = {"ramps": 0, "torque": (0.0, 0), "margin_deg": (math.inf, 0), "longest": 0}
    if job.command is None:
        return out
    seq = framed(sp.deg.tolist())
    lo, hi = stream_range(job)
    T = job.command.period
    for k in range(1, len(seq)):
        ramp = stop_ramp(seq[k - 1], seq[k], job.command, (lo, hi))
        if not ramp:
            continue
        out["ramps"] += 1
        out["longest"] = max(out["longest"], len(ramp))
        row = min(max(k - START_COPIES, 0), sp.count - 1)
        where = (f"a stop at setpoint {k + 1} of {len(seq)} (t = {row * sp.dt:.3f} s; Ctrl-C or a late reply "
                 f"there) would ramp")
        deg = np.array([seq[k - 1], seq[k], *ramp])
        beyond = np.maximum(lo - deg, deg - hi)
        if beyond.max() > 1e-6:
            i, j = np.unravel_index(int(np.argmax(beyond)), beyond.shape)
            raise InfeasibleError(
                f"{where} {names[j]} to {deg[i, j]:.3f} deg, outside its range {lo[j]:.3f} .. {hi[j]:.3f} deg "
                f"(the controller would stop at its software limit); not streamed; a lower --speed shortens every "
                "stop ramp")
        end = deg[-1]
        margin = np.minimum(end - lo, hi - end)
        j = int(np.argmin(margin))
        if margin[j] < out["margin_deg"][0]:
            out["margin_deg"] = (max(float(margin[j]), 0.0), j)  # within the 1e-6 deg the range check allows
        q = robot.from_controller_deg(deg)
        qd = np.diff(q, axis=0) / T  # per step: the speed the ramp commands over it
        qdd = np.diff(qd, axis=0) / T
        q, qd = q[2:], qd[1:]  # the ramp's points, with the speed and acceleration that reach them
        last = qd[0]
        direction = np.where(np.abs(qd) >= REST_SPEED, np.sign(qd), np.sign(last) * (np.abs(last) >= REST_SPEED))
        r = job.moves[_move_of(sp, row)].robot if sp.segments and job.moves[_move_of(sp, row)].robot else robot
        tau = inverse_dynamics(r, q, qd, qdd, direction)
        use = np.abs(tau) / job.tau_max
        i, j = np.unravel_index(int(np.argmax(use)), use.shape)
        if use[i, j] > 1 + TOLERANCE:
            raise InfeasibleError(
                f"{where} with {abs(tau[i, j]):.1f} N m on {names[j]} (ramp setpoint {i + 1} of {len(ramp)}), over "
                f"its limit {job.tau_max[j]:.1f} N m (tolerance {100 * TOLERANCE:g} %); not streamed; a lower "
                "--speed shortens every stop ramp")
        if use[i, j] > out["torque"][0]:
            out["torque"] = (float(use[i, j]), int(j))
    return out
