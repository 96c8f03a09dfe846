"""The time-synchronised candidate of a rest-to-rest joint move, and the box bound it reaches.

Within box limits (per joint a speed limit ``v_j`` and an acceleration limit ``a_j``, the robot's
planning limits: in ``--limits controller`` the smaller of the physics model's and the controller's
command limits) no path from rest to rest is faster than its slowest joint on its own: joint j
needs at least ``T_j = d_j / v_j + v_j / a_j`` for a distance ``d_j >= v_j^2 / a_j`` (a trapezoid)
and ``2 sqrt(d_j / a_j)`` otherwise (a triangle). ``T* = max_j T_j`` is the *box bound*, a lower
bound for every planner (torque limits only add to it).

The candidate reaches it: the slowest joint runs its own minimum-time profile, every other joint
is stretched to the same duration ``T*`` with the gentlest profile that does it (the lowest
acceleration: a triangle, ``a = 4 d / T*^2``, where its peak speed ``2 d / T*`` is within
``v_j``, else a trapezoid cruising at ``v_j``). It is written in closed form (constant
acceleration per phase, as TOPP-RA's output is) and checked by the re-timing's independent
verification (:func:`gen2pac.planning.retime.verify`: torques with Coulomb friction at every
written row, every ``dt / 4`` and the middle of every phase). Where the torques do not pass, the
profile is slowed uniformly (time scaled by ``k``: speeds / k, accelerations / k^2) by bisection
while that can still beat the other candidates (``planning.plan.retime_best``); the smallest
passing ``k`` found is kept. No jerk limit is modelled (the robots give none, and TOPP-RA's
timings also switch accelerations in steps), so no jerk-limited generator (ruckig) is needed.
"""

from __future__ import annotations

import math

import numpy as np

from gen2pac.errors import PlanningError
from gen2pac.model.robot import Robot
from gen2pac.planning.path import PATH_SAMPLES
from gen2pac.planning.retime import REST_SPEED, verify
from gen2pac.types import NodePath, Trajectory

SCALE_STEPS = 10  # bisection steps of the uniform slow-down (k to within (k_hi - 1) / 2^10)


def own_times(d: np.ndarray, v: np.ndarray, a: np.ndarray | None) -> np.ndarray:
    """Each joint's own minimum rest-to-rest time over distances ``d`` (>= 0) within ``v`` and
    ``a`` (None: no acceleration limit, the speed limit alone)."""
    d = np.abs(np.asarray(d, dtype=float))
    if a is None:
        return d / v
    trap = d >= v * v / a
    return np.where(trap, d / v + v / a, 2.0 * np.sqrt(d / a))


def box_bound(robot: Robot, start: np.ndarray, goal: np.ndarray) -> float:
    """T* (module doc): the slowest joint's own minimum time within the robot's speed and
    acceleration limits, s."""
    d = np.asarray(goal, dtype=float) - np.asarray(start, dtype=float)
    return float(own_times(d, robot.v_max, robot.a_max).max())


class SyncTiming:
    """Per joint a symmetric profile from ``q0`` to ``q1`` in ``duration``: constant acceleration
    ``acc`` for ``t_acc``, cruise, constant deceleration for ``t_acc``; ``time_scale`` k > 1 runs
    the same positions k times slower. The same interface as ``retime.Timing`` (``ts``: the phase
    switch times; ``timing(ts, order)``; :meth:`states`), so that ``retime.verify`` checks it."""

    def __init__(self, q0: np.ndarray, q1: np.ndarray, v: np.ndarray, a: np.ndarray, time_scale: float = 1.0):
        self.q0 = np.asarray(q0, dtype=float)
        self.q1 = np.asarray(q1, dtype=float)
        D = self.q1 - self.q0
        d = np.abs(D)
        self.sign = np.sign(D)
        T0 = float(own_times(d, v, a).max())
        if not T0 > 0:
            raise PlanningError("the move has no length: start and goal are the same pose")
        tri = 2.0 * d / T0 <= v  # the lowest acceleration that ends in T0: a triangle within v ...
        with np.errstate(divide="ignore", invalid="ignore"):
            acc = np.where(tri, 4.0 * d / T0 ** 2, v / np.maximum(T0 - d / v, 1e-300))
        acc = np.minimum(acc, a)  # ... else a trapezoid at v (the slowest joint: its own limits)
        t_acc = np.where(tri, 0.5 * T0, np.where(d > 0, T0 - d / v, 0.0))
        self.base_s = T0
        self.k = float(time_scale)
        self.acc = acc
        self.t_acc = np.minimum(t_acc, 0.5 * T0)
        self.d = d
        switch = np.concatenate([[0.0, T0], self.t_acc[d > 0], T0 - self.t_acc[d > 0]])
        self.ts = np.unique(np.round(switch, 15)) * self.k

    @property
    def duration(self) -> float:
        return self.base_s * self.k

    def interval(self, ts: np.ndarray) -> np.ndarray:
        idx = np.searchsorted(self.ts, ts, side="right") - 1
        return np.clip(idx, 0, len(self.ts) - 2)

    def __call__(self, ts, order: int = 0) -> np.ndarray:
        scalar = np.ndim(ts) == 0
        u = np.clip(np.atleast_1d(np.asarray(ts, dtype=float)) / self.k, 0.0, self.base_s)[:, None]
        T, a, ta = self.base_s, self.acc[None], self.t_acc[None]
        rise, fall = u < ta, u >= T - ta
        vp = a * ta
        if order == 0:
            mid = 0.5 * a * ta ** 2 + vp * (u - ta)
            s = np.where(rise, 0.5 * a * u ** 2, mid)
            out = np.where(fall, self.q1[None] - self.sign * 0.5 * a * (T - u) ** 2, self.q0[None] + self.sign * s)
            return out[0] if scalar else out
        if order == 1:
            out = self.sign * np.where(rise, a * u, np.where(fall, a * (T - u), vp)) / self.k
        elif order == 2:
            out = self.sign * np.where(rise, a, np.where(fall, -a, 0.0)) / self.k ** 2
        else:
            raise ValueError(f"order {order} is not supported")
        out = np.where(self.d[None] > 0, out, 0.0)
        return out[0] if scalar else out

    def states(self, ts: np.ndarray):
        """q, qd, qdd and the direction of motion; at rest at either end, the direction the joint
        starts or stops moving in (as ``retime.Timing.states``)."""
        q, qd, qdd = self(ts), self(ts, 1), self(ts, 2)
        direction = np.where(np.abs(qd) >= REST_SPEED, np.sign(qd), 0.0)
        ends = np.isclose(ts, 0.0, rtol=0.0, atol=1e-12) | np.isclose(ts, self.duration, rtol=0.0,
                                                                       atol=1e-12 * self.duration)
        direction[ends] = np.where(np.abs(qd[ends]) >= REST_SPEED, direction[ends], self.sign[None])
        return q, qd, qdd, direction


def _checked(robot: Robot, timing: SyncTiming, dt: float):
    return verify(robot, timing, timing.duration, dt)


def synchronised(robot: Robot, start: np.ndarray, goal: np.ndarray, intervals: int, dt: float,
                 beat_s: float = math.inf, info: dict | None = None) -> tuple[NodePath, Trajectory] | None:
    """The time-synchronised candidate (module doc) as a node path and a verified trajectory, or
    None where it cannot pass its check faster than ``beat_s`` (the best other candidate, s).

    The node path: ``intervals + 1`` nodes at equal times of the profile and the profile sampled
    densely between them (``PATH_SAMPLES`` per interval), as the other candidates hand over."""
    import time

    t0 = time.perf_counter()
    if robot.a_max is None:  # no acceleration limit: the box bound needs infinite acceleration
        return None
    timing = SyncTiming(start, goal, robot.v_max, robot.a_max)
    T0 = timing.base_s
    ver, checked = _checked(robot, timing, dt)
    k = 1.0
    if not ver.passed:
        hi = beat_s / T0
        if not hi > 1.0 or not np.all(ver.position_margin_deg >= -1e-6) or not math.isfinite(hi):
            return None
        lo, best = 1.0, None
        test = SyncTiming(start, goal, robot.v_max, robot.a_max, hi)
        v_hi, c_hi = _checked(robot, test, dt)
        if not v_hi.passed:
            return None
        best = (hi, test, v_hi, c_hi)
        for _ in range(SCALE_STEPS):
            mid = 0.5 * (lo + best[0])
            test = SyncTiming(start, goal, robot.v_max, robot.a_max, mid)
            v_mid, c_mid = _checked(robot, test, dt)
            if v_mid.passed:
                best = (mid, test, v_mid, c_mid)
            else:
                lo = mid
        k, timing, ver, checked = best
        if timing.duration >= beat_s:
            return None
    duration = timing.duration
    ts, q, qd, qdd, tau = checked["rows"]
    fine_t, _fq, fine_qd, fine_qdd = checked["fine"]
    node_t = np.linspace(0.0, duration, intervals + 1)
    node_t[-1] = duration
    node_q = timing(node_t)
    path_t = np.linspace(0.0, duration, intervals * PATH_SAMPLES + 1)
    path_t[-1] = duration
    path_q = timing(path_t)
    names = robot.controller_names
    slowest = int(np.argmax(own_times(np.asarray(goal) - np.asarray(start), robot.v_max, robot.a_max)))
    tinfo = {
        "profile": "time-synchronised (closed form, module planning.sync)",
        "box_bound_s": round(T0, 6),
        "slowest_joint": names[slowest],
        "time_scale": round(k, 6),
        "compute_ms": round((time.perf_counter() - t0) * 1000.0, 1),
    }
    traj = Trajectory(t=ts, q=q, qd=qd, qdd=qdd, tau=tau, duration=duration, node_q=node_q, node_t=node_t,
                      fine_t=fine_t, fine_qd=fine_qd, fine_qdd=fine_qdd, verification=ver, info=tinfo,
                      path=None, timing=timing)
    nodes = NodePath(q=node_q, t=node_t, method="timeopt", info={**(info or {}), "start": "synchronised"},
                     path=path_q, path_node_index=tuple(range(0, intervals * PATH_SAMPLES + 1, PATH_SAMPLES)))
    return nodes, traj
