"""The programmer's speeds in ``gen2pac import``: what each motion of the old program was
commanded at (the virtual controller's limits per motion, as % of the controller's 100 %), the
move's speed and acceleration (the slowest of its motions: the programmer's choice is a limit, for a
fragile part or a safety zone), and the job at the programmer's speeds or at 100 % (``--full-speed``).

A move kept at the programmer's speed is the full-speed plan slowed down (targets/program.py
``slow_down``): the same path, its speeds at most the programmer's, its accelerations at most the
programmer's; the emitters take the programmer's speed as the move's 100 %.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

FULL = (100.0, 100.0)


def motion_speeds(prediction, robot, params) -> dict[int, tuple[float, float]]:
    """Row of the old program's prediction -> (speed %, acceleration %) its PTP motion was commanded
    at: the leading axis's share of its maximum speed and of the controller's acceleration and
    deceleration (the smallest over the axes; a timed motion, whose times are given, is absent)."""
    out = {}
    v_max = np.asarray(robot.v_max, dtype=float)
    acc, dec = np.asarray(params.accel, dtype=float), np.asarray(params.decel, dtype=float)
    for i, rec in enumerate(prediction.motions):
        if rec.limits is None:
            continue
        v, a, d = (np.asarray(x, dtype=float) for x in rec.limits)
        n = len(v)
        sv = float(np.min(v / v_max[:n]))
        sa = float(min(np.min(a / acc[:n]), np.min(d / dec[:n])))
        out[i] = (round(min(100.0, 100.0 * sv), 3), round(min(100.0, 100.0 * sa), 3))
    return out


def leg_speed(speeds: dict, records) -> tuple[float, float]:
    """A move's speed and acceleration %: the slowest of its motions' rows ``records``."""
    got = [speeds[r] for r in records if r in speeds]
    if not got:
        return FULL
    return min(v for v, _a in got), min(a for _v, a in got)


def motion_list(speeds: dict, records, vias: int) -> tuple[tuple[float, float], ...]:
    """Per motion of a move (Leg.motion_speeds): its own speed and acceleration %, when the move
    kept its ``vias`` via points (one motion each, then the goal: ``records``) and they differ;
    else empty (the move's slowest for all)."""
    got = tuple(speeds.get(r, FULL) for r in records)
    return got if len(got) == vias + 1 and len(set(got)) > 1 else ()


def with_speeds(legs, speeds, motions=None) -> tuple:
    """``legs`` (types.Leg) with the (speed %, acceleration %) of ``speeds``, one per leg, and per
    motion ``motions`` (Leg.motion_speeds, one tuple per leg; None: the same for every motion)."""
    motions = motions if motions is not None else [()] * len(legs)
    return tuple(replace(leg, speed_pct=v, accel_pct=a, motion_speeds=tuple(m))
                 for leg, (v, a), m in zip(legs, speeds, motions))


def speed_notes(legs, speeds, full_speed: bool) -> list[str]:
    """What the import does with the programmer's speeds, one line (none if every move is at 100 %)."""
    slow = [(k, v, a) for k, (v, a) in enumerate(speeds) if (v, a) != FULL]
    if not slow:
        return []
    what = ", ".join(f"move {k + 1} ({legs[k].goal_name}) {v:g} %" + (f" accel {a:g} %" if a != v * v / 100 else "")
                     for k, v, a in slow[:6]) + (f" and {len(slow) - 6} more" if len(slow) > 6 else "")
    if full_speed:
        return [f"note: --full-speed: the new program moves at 100 %; the old program's speeds were {what}"]
    return [f"note: the new program keeps the old program's speeds: {what} (the plan slowed down to them, "
            "in the programs, trajectory.csv, plan.json and the report; --full-speed moves at 100 %)"]
