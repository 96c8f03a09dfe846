"""Inverse kinematics: every in-range solution of a pose, and the one a job means (nearest, FIG).

Inverse kinematics (:func:`inverse_kinematics`, :func:`solutions`) is numerical: damped least
squares (Levenberg-Marquardt) on the SE(3) log error with pinocchio's frame Jacobian, from a
deterministic set of seeds; see :func:`solutions` for the seeds and how complete they are.

Poses are in a controller convention of :mod:`gen2pac.model.poses`; the solver from one seed is
:mod:`gen2pac.model.ik_solver`. Joint vectors are URDF radians.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from gen2pac.errors import UserError
from gen2pac.model.ik_solver import _Solver, _solver
from gen2pac.model.kinematics import _need_six, denso_fig, describe_fig
from gen2pac.model.poses import format_pose, pose_to_transform, rotation_angle

_DUP = 1e-6  # rad: two solutions closer than this (max over joints) are the same
_LIMIT_TOL = 1e-9  # rad: a joint this far outside its range counts as at the limit (clipped)
_SINGULAR = 1e-7  # |z4 x z6| below this: J4 and J6 axes aligned, only their sum (difference) is defined


def _wrap(q: np.ndarray) -> np.ndarray:
    return np.remainder(np.asarray(q, dtype=float) + math.pi, 2 * math.pi) - math.pi


@dataclass
class _Search:
    """What one IK search found."""

    solutions: list[np.ndarray]  # in range, distinct (turn variants included), sorted
    out_of_range: list[np.ndarray]  # exact solutions (wrapped to (-pi, pi]) no turn of which fits the ranges
    best_pos: float  # m, smallest position error of any iterate (when nothing converged)
    best_rot: float  # rad, orientation error at that iterate
    best_q: np.ndarray | None
    wrist_target: np.ndarray | None = None  # m, where the wrist centre would have to be
    wrist_miss: float | None = None  # m, closest approach of the wrist centre when no arm solution exists


def _seeds_full() -> list[np.ndarray]:
    """Seeds for robots without a spherical wrist: J1 every 45 deg x (J2, J3) in {+-45}^2 x J5 +-60."""
    out = []
    for a in np.radians(np.arange(-157.5, 180.0, 45.0)):
        for b, c in itertools.product((-45.0, 45.0), (-45.0, 45.0)):
            for e in (-60.0, 60.0):
                out.append(np.radians([0.0, b, c, 0.0, e, 0.0]) + np.array([a, 0, 0, 0, 0, 0]))
    return out


# arm seeds: J1 (deg), each with a +-90 deg window; J2 at these fractions of its range
_J1_SEEDS = (-135.0, -45.0, 45.0, 135.0)
_J1_WINDOW = math.pi / 2
_J2_FRACTIONS = (1 / 6, 1 / 2, 5 / 6)


def _search(robot, pose, convention: str, frame: str, near=None, label=None) -> _Search:
    _need_six(robot)
    s = _solver(robot, frame)
    pin = s.pin
    p, R = pose_to_transform(pose, convention, label)
    oMdes = pin.SE3(R, p)
    ref = np.zeros(s.nv) if near is None else np.asarray(near, dtype=float)

    raw: list[np.ndarray] = []
    misses: list[np.ndarray] = []
    target = None
    arm_miss: list[tuple[float, np.ndarray]] = []
    arms: list = []

    def consider(q, err):
        (raw if err < 1e-9 else misses).append(q)

    if near is not None:
        consider(*s.lm(ref, oMdes))
    if s.wrist is not None:
        # 1) arm: the wrist centre must be at W* = p + R c_f; joints 1..3, one box per branch
        target = p + R @ s.c_f
        q3s = s.q3_star
        lo2, hi2 = s.lower[1], s.upper[1]
        # arms: (q1..q3, its branch box); arm_miss: (|W - W*|, q) of seeds that did not converge
        for a in np.radians(_J1_SEEDS):
            for side in (1.0, -1.0):
                q3_box = (q3s, q3s + math.pi) if side > 0 else (q3s - math.pi, q3s)
                box = (
                    np.array([a - _J1_WINDOW, -math.inf, q3_box[0]]),
                    np.array([a + _J1_WINDOW, math.inf, q3_box[1]]),
                )
                for b in (lo2 + f * (hi2 - lo2) for f in _J2_FRACTIONS):
                    q0 = np.array([a, b, q3s + side * math.pi / 2, 0.0, 0.0, 0.0])
                    qa, err = s.lm_wrist(q0, target, box)
                    if err < 1e-9:
                        if not any(np.max(np.abs(_wrap(qa[:3] - x))) < _DUP for x, _ in arms):
                            arms.append((qa[:3].copy(), box))
                        break  # the other J2 seeds would find the same branch
                    arm_miss.append((err, qa))
        # 2) wrist: per arm solution and side of J5 = 0 (the two wrist branches), seeds J4 in
        # {-90, 90} deg with J5 = +-60 deg, plus the mirror (q4 + pi, -q5, q6 + pi) of a solution
        # found on the other side (for the usual wrist, axis 5 perpendicular to axes 4 and 6, it
        # is the other branch exactly; here it is only a seed). Joints 1..3 stay in the arm branch's
        # box, J5 on its side.
        inf = math.inf
        for qa, abox in arms:
            done = {1.0: None, -1.0: None}
            for side in (1.0, -1.0, 1.0):
                if done[side] is not None:
                    continue
                five = (0.0, math.pi) if side > 0 else (-math.pi, 0.0)
                box = (
                    np.concatenate([abox[0], [-inf, five[0], -inf]]),
                    np.concatenate([abox[1], [inf, five[1], inf]]),
                )
                fixed = (np.concatenate([qa, box[0][3:]]), np.concatenate([qa, box[1][3:]]))
                seeds = []
                other = done[-side]
                if other is not None:
                    seeds.append(np.array([other[3] + math.pi, -other[4], other[5] + math.pi]))
                seeds += [np.radians([w4, 60.0 * side, 0.0]) for w4 in (-90.0, 90.0)]
                for w in seeds:
                    # the orientation with the arm held, then all six joints (the wrist centre is
                    # only located to _WRIST_TOL, and the arm solution was for that point)
                    q, err = s.lm(np.concatenate([qa, w]), oMdes, itmax=60, box=fixed)
                    q, err = s.lm(q, oMdes, itmax=100, box=box)
                    if err < 1e-9:
                        consider(q, err)
                        done[side] = q
                        break
                    misses.append(q)
    else:
        for q0 in _seeds_full():
            consider(*s.lm(q0, oMdes))

    # canonical forms, singular wrists, turn variants, joint ranges
    found: list[np.ndarray] = []
    outside: list[np.ndarray] = []
    for q in raw:
        vs = [v for v in _variants(s, q, ref, oMdes) if v is not None]
        for v in vs:
            if not any(np.max(np.abs(v - x)) < _DUP for x in found):
                found.append(v)
        w = _wrap(q)
        if not vs and not any(np.max(np.abs(_wrap(w - x))) < _DUP for x in outside):
            outside.append(w)
    found.sort(key=lambda v: tuple(np.round(v, 9)))
    best_pos, best_rot, best_q = math.inf, math.inf, None
    for q in misses:
        M = s.fk(q)
        dp = float(np.linalg.norm(M.translation - p))
        if dp < best_pos:
            best_pos, best_rot, best_q = dp, rotation_angle(M.rotation, R), q
    res = _Search(found, outside, best_pos, best_rot, best_q)
    if s.wrist is not None and not arms and arm_miss:
        res.wrist_target = target
        res.wrist_miss = min(e for e, _ in arm_miss)
    return res


def _variants(s: _Solver, q: np.ndarray, ref: np.ndarray, oMdes) -> list[np.ndarray | None]:
    """All turn variants (q_i + 2 pi k) of the exact solution q that lie in the joint ranges.

    At a wrist singularity (J4 and J6 axes aligned, |z4 x z6| < 1e-7: J5 = 0) the pose fixes only
    u = q4 + s q6 (s = sign(z4 . z6)); every point (q4 + t, q6 - s t) of that line is a solution. Per
    line u + 2 pi k crossing the (J4, J6) range box the point nearest to ``ref`` (Euclidean in
    (q4, q6)) is taken: q4 = (r4 + u - s r6) / 2 clipped to the feasible interval, q6 = s (u - q4);
    with ref = near this is the split nearest to ``near``. Each result is polished by LM."""
    lo, hi = s.lower, s.upper
    w = _wrap(q)
    z4, z6 = s.wrist_axes(w) if s.nv == 6 else (None, None)
    singular = s.wrist is not None and float(np.linalg.norm(np.cross(z4, z6))) < _SINGULAR
    per_joint: list[list[float]] = []
    joints = range(s.nv)
    for i in joints:
        if singular and i in (3, 5):
            per_joint.append([w[i]])
            continue
        vals = []
        k0 = math.ceil((lo[i] - _LIMIT_TOL - w[i]) / (2 * math.pi))
        k1 = math.floor((hi[i] + _LIMIT_TOL - w[i]) / (2 * math.pi))
        for k in range(k0, k1 + 1):
            vals.append(min(max(w[i] + 2 * math.pi * k, lo[i]), hi[i]))
        per_joint.append(vals)
    out: list[np.ndarray | None] = []
    if not singular:
        for combo in itertools.product(*per_joint):
            out.append(np.array(combo))
        return out
    sgn = 1.0 if float(z4 @ z6) > 0 else -1.0
    u0 = w[3] + sgn * w[5]
    corners = [a + sgn * b for a in (lo[3], hi[3]) for b in (lo[5], hi[5])]
    k0 = math.ceil((min(corners) - u0) / (2 * math.pi) - 1e-12)
    k1 = math.floor((max(corners) - u0) / (2 * math.pi) + 1e-12)
    pairs = []
    for k in range(k0, k1 + 1):
        u = u0 + 2 * math.pi * k
        # q6 = sgn (u - q4) in [lo6, hi6]  <=>  q4 in [u - sgn*..]
        if sgn > 0:
            a_lo, a_hi = u - hi[5], u - lo[5]
        else:
            a_lo, a_hi = u + lo[5], u + hi[5]
        a_lo, a_hi = max(a_lo, lo[3]), min(a_hi, hi[3])
        if a_lo > a_hi + 1e-12:
            continue
        x = (ref[3] + u - sgn * ref[5]) / 2.0
        x = min(max(x, a_lo), a_hi)
        pairs.append((x, sgn * (u - x)))
    for base in itertools.product(*[per_joint[i] for i in (0, 1, 2, 4)]):
        for q4, q6 in pairs:
            v = np.array([base[0], base[1], base[2], q4, base[3], q6])
            v2, err = s.lm(v, oMdes, itmax=20)
            ok = err < 1e-9 and np.all(v2 >= lo - _LIMIT_TOL) and np.all(v2 <= hi + _LIMIT_TOL)
            out.append(np.clip(v2, lo, hi) if ok else None)
    return out


def solutions(robot, pose: Sequence[float], convention: str, frame: str, near=None) -> list[np.ndarray]:
    """All distinct solutions (URDF rad) of FK(q) = pose inside the joint ranges, sorted.

    Turn variants count as distinct solutions (J6 = 10 deg and J6 = -350 deg are different
    controller configurations; FIG's J6 SINGLE/DOUBLE bit tells them apart). At a wrist
    singularity (J5 = 0) one representative per branch and turn is returned, with the free J4/J6
    split nearest to ``near`` (default: zero); see :func:`_variants`.

    Search (deterministic seeds, damped least squares everywhere). With a spherical wrist (axes 4,
    5, 6 meeting in a point W, found from the model) the 6-axis problem splits into branches, and
    every branch gets its own searches, each iterate projected into the branch's box:

    1. arm, joints 1..3: the wrist centre must be at W* = p + R c (c: W in the target frame, a
       constant). Seeds J1 in {-135, -45, 45, 135} deg, each kept within +-90 deg of its seed (the
       two shoulder branches differ by about 180 deg in J1, so a window holds at most one), times
       the two elbow branches, J3 kept on one side of the stretched angle q3* (the two elbow
       solutions lie symmetrically either side of it), times J2 at 1/6, 1/2, 5/6 of its range
       (tried in turn until one converges): up to 24 seeds;
    2. wrist, per arm solution and sign of J5 (the two wrist branches): J4 in {-90, 90} deg with
       J5 = +-60 deg, or first the mirror (q4 + pi, -q5, q6 + pi) of the solution found for the other
       sign; the orientation is solved with the arm held, then all six joints are polished.

    Checked on 1000 random in-range configurations per shipped 6-axis robot: the generating
    configuration was among the solutions in all but one case per 1000 (an elbow stretched to
    0.003 deg). Without a spherical wrist: 64 full-pose seeds (J1 every 45 deg x J2, J3 in
    {-45, 45} x J5 in {-60, 60} deg) and no completeness claim.
    """
    return _search(robot, pose, convention, frame, near=near).solutions


def track(robot, frame: str, q_near: Sequence[float], position: Sequence[float], rotation: np.ndarray,
          itmax: int = 100) -> tuple[np.ndarray, float]:
    """One solution of FK(q) = (position m, rotation) for ``frame``, continued from ``q_near`` (URDF rad):
    damped least squares from that one seed, no branch search, no range check (the caller follows a
    path in small steps and checks the branch). Returns (q, |log6 error|) of the best iterate."""
    _need_six(robot)
    s = _solver(robot, frame)
    oMdes = s.pin.SE3(np.asarray(rotation, dtype=float), np.asarray(position, dtype=float))
    return s.lm(np.asarray(q_near, dtype=float), oMdes, itmax=itmax)


def joint_distance(a: np.ndarray, b: np.ndarray) -> float:
    """The metric used to pick "the nearest" solution: Euclidean norm of the joint difference in
    URDF radians, d(a, b) = sqrt(sum_i (a_i - b_i)^2), no wrap-around (a 360 deg difference is a real
    turn of the joint)."""
    return float(np.linalg.norm(np.asarray(a, dtype=float) - np.asarray(b, dtype=float)))


def inverse_kinematics(
    robot,
    pose_values: Sequence[float],
    convention: str,
    frame: str,
    near: Sequence[float] | None = None,
    fig: int | None = None,
    label: str | None = None,
) -> np.ndarray:
    """Joint angles (URDF rad, shape (6,)) that put ``frame`` at ``pose_values`` (``convention``).

    Among all in-range solutions (:func:`solutions`), optionally only those with
    ``denso_fig(robot, q) == fig``, returns the one nearest to ``near`` (URDF rad) by
    :func:`joint_distance`; without ``near`` the one nearest to q = 0 (the URDF zero, which is the
    controller zero of every shipped robot); ties go to the first in :func:`solutions` order.
    FK(result) matches the pose to 1e-9 (m and rad), typically 1e-11.

    Raises UserError: robot not 6-axis ("poses need a 6-axis robot; give joints_deg"); malformed
    pose; unreachable pose (naming the pose, the closest approach, or the joint ranges that stop
    it); a FIG no solution has (listing the FIGs that have one).
    """
    _need_six(robot)
    who = f"pose {label}" if label else "pose"
    if near is not None:
        nq = np.asarray(near, dtype=float).reshape(-1)
        if nq.shape != (robot.dof,) or not np.all(np.isfinite(nq)):
            raise UserError(f"{who}: near configuration {list(near)} must have {robot.dof} finite values (rad)")
    else:
        nq = None
    if fig is not None:
        if isinstance(fig, bool) or not isinstance(fig, (int, np.integer)) or not 0 <= int(fig) <= 31:
            raise UserError(
                f"{who}: FIG {fig!r} is not an integer 0..31 (bits 1 LEFTY, 2 BELOW, 4 FLIP, 8 J6 DOUBLE, "
                "16 J4 DOUBLE; layout unverified, see docs/poses.md); omit FIG to take the nearest solution"
            )
    res = _search(robot, pose_values, convention, frame, near=nq, label=label)
    text = format_pose(pose_values, convention)
    if not res.solutions:
        if res.out_of_range:
            q = min(res.out_of_range, key=lambda v: _range_excess(robot, v))
            raise UserError(
                f"{who} ({text}) of frame {frame!r} is reachable only outside the joint ranges: "
                f"{_range_text(robot, q)}"
            )
        closest = ""
        if res.wrist_miss is not None:
            w = res.wrist_target * 1000.0
            closest = (
                f": its wrist centre would have to be at ({w[0]:.1f}, {w[1]:.1f}, {w[2]:.1f}) mm, "
                f"which the arm misses by {res.wrist_miss * 1000:.1f} mm or more"
            )
        elif res.best_q is not None:
            closest = (
                f"; the closest the {frame} gets is {res.best_pos * 1000:.1f} mm and "
                f"{math.degrees(res.best_rot):.1f} deg away, at "
                f"{_deg_text(robot, res.best_q)}"
            )
        raise UserError(f"{who} ({text}) of frame {frame!r} is out of reach of robot {robot.name!r}{closest}")
    cands = res.solutions
    if fig is not None:
        figs = [denso_fig(robot, q) for q in cands]
        cands = [q for q, f in zip(cands, figs) if f == int(fig)]
        if not cands:
            have = sorted(set(figs))
            raise UserError(
                f"{who} ({text}) has no solution with FIG {int(fig)} ({describe_fig(int(fig))}); "
                f"FIGs with a solution: " + "; ".join(f"{f} ({describe_fig(f)})" for f in have)
            )
    ref = np.zeros(robot.dof) if nq is None else nq
    return min(cands, key=lambda q: joint_distance(q, ref)).copy()


def _range_excess(robot, q) -> float:
    lo, hi = robot.lower, robot.upper
    return float(np.sum(np.maximum(lo - q, 0.0) + np.maximum(q - hi, 0.0)))


def _range_text(robot, q) -> str:
    deg = robot.to_controller_deg(q)
    lo, hi = robot.controller_range_deg()
    bad = []
    for j in range(robot.dof):
        if not (robot.lower[j] - 1e-9 <= q[j] <= robot.upper[j] + 1e-9):
            # a 2 pi shift may bring it closer; report the wrapped value
            bad.append(f"{robot.controller_names[j]} = {deg[j]:.1f} deg (range {lo[j]:g} .. {hi[j]:g})")
    return "the nearest such solution needs " + ", ".join(bad) if bad else _deg_text(robot, q)


def _deg_text(robot, q) -> str:
    deg = robot.to_controller_deg(np.asarray(q, dtype=float))
    return "(" + ", ".join(f"{n} {d:.1f}" for n, d in zip(robot.controller_names, deg)) + ") deg"
