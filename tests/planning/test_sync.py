"""The time-synchronised candidate (planning.sync, issue 24): the box bound from its definition, the
closed-form profile against its limits and its own derivatives, and plans that reach the bound
where the torques allow (the moves the planner missed it on by 0.6 % and 0.9 % before)."""

import math

import numpy as np
import pytest

from gen2pac.execution.params import COMMAND_MARGIN, load_params
from gen2pac.job.checks import make_move
from gen2pac.model.robot import load_robot
from gen2pac.planning import plan as pipeline
from gen2pac.planning.sync import SyncTiming, box_bound, synchronised
from gen2pac.types import GASettings


def controller_robot(name):
    """The robot with the limits `gen2pac plan` keeps by default (job.checks.keep_limits)."""
    robot = load_robot(name)
    p = load_params(robot)
    return robot.with_command_limits(p.stream_speed, p.stream_accel, COMMAND_MARGIN) if p.has_command_limits else robot


def trapezoid_time(d, v, a):
    """Rest-to-rest minimum time of one joint, written out: accelerate, cruise, brake."""
    if d * a >= v * v:
        return 2 * v / a + (d - v * v / a) / v
    return 2 * math.sqrt(d / a)


def test_box_bound_is_the_slowest_joint_alone():
    robot = controller_robot("vs6556g")
    move = make_move(robot, "-40,-30,20,0,10,0", "60,10,110,30,-20,90")
    d = np.abs(move.goal - move.start)
    want = max(trapezoid_time(d[j], robot.v_max[j], robot.a_max[j]) for j in range(6))
    assert box_bound(robot, move.start, move.goal) == pytest.approx(want, rel=1e-12)
    # a short move of one joint: a triangle, sqrt(a d) below the speed limit
    short = make_move(robot, "0,0,0,0,0,0", "0,0,0,0,0,1")
    assert box_bound(robot, short.start, short.goal) == pytest.approx(2 * math.sqrt(math.radians(1) / robot.a_max[5]))


def test_profile_keeps_the_box_limits_and_ends_together():
    robot = controller_robot("vs6556g")
    move = make_move(robot, "-40,-30,20,0,10,0", "60,10,110,30,-20,90")
    tm = SyncTiming(move.start, move.goal, robot.v_max, robot.a_max)
    T = tm.duration
    assert T == pytest.approx(box_bound(robot, move.start, move.goal), rel=1e-12)
    t = np.linspace(0.0, T, 20001)
    q, qd, qdd = tm(t), tm(t, 1), tm(t, 2)
    assert np.array_equal(q[0], move.start) and np.allclose(q[-1], move.goal, rtol=0, atol=1e-15)
    assert np.all(np.abs(qd) <= robot.v_max * (1 + 1e-12)) and np.all(np.abs(qdd) <= robot.a_max * (1 + 1e-12))
    assert np.all(qd[0] == 0) and np.all(qd[-1] == 0)
    # the derivatives are those of the positions (no jump in q or qd)
    assert np.allclose(np.gradient(q, t, axis=0), qd, rtol=0, atol=1e-3 * robot.v_max.max())
    assert np.abs(np.diff(q, axis=0)).max() < 2 * robot.v_max.max() * (t[1] - t[0])
    # the slowest joint runs at its own limits; every other one more gently (lower acceleration)
    j = int(np.argmax(np.abs(move.goal - move.start) / robot.v_max + robot.v_max / robot.a_max))
    assert np.abs(qdd[:, j]).max() == pytest.approx(robot.a_max[j])
    assert all(np.abs(qdd[:, k]).max() < robot.a_max[k] for k in range(6) if k != j)
    # slowed uniformly: the same positions at t k, speeds / k
    slow = SyncTiming(move.start, move.goal, robot.v_max, robot.a_max, 1.25)
    assert slow.duration == pytest.approx(1.25 * T)
    assert np.allclose(slow(1.25 * t[::50]), q[::50]) and np.allclose(slow(1.25 * t[::50], 1), qd[::50] / 1.25)


def test_candidate_is_verified_or_slowed_or_dropped():
    """Where the torques do not allow the bound, the candidate is slowed until its check passes,
    and only if that still beats the other candidates."""
    robot = controller_robot("vs6556g")
    move = make_move(robot, "0,-60,60,0,0,0", "90,60,100,0,0,0")
    weak = robot.with_limits(tau_max=robot.tau_max * np.array([1, 0.47, 1, 1, 1, 1]))
    T0 = box_bound(weak, move.start, move.goal)
    assert synchronised(weak, move.start, move.goal, 20, 0.008, beat_s=T0) is None  # fails at the bound
    nodes, traj = synchronised(weak, move.start, move.goal, 20, 0.008, beat_s=1.5 * T0)
    assert traj.verification.passed and T0 < traj.duration < 1.5 * T0
    assert traj.info["time_scale"] > 1 and nodes.info["start"] == "synchronised"
    assert synchronised(weak, move.start, move.goal, 20, 0.008, beat_s=1.0001 * T0) is None
    # the written rows: every 8 ms and the final time, at rest at both ends, at the goal
    assert np.allclose(np.diff(traj.t[:-1]), 0.008) and traj.t[-1] == traj.duration
    assert np.allclose(traj.q[-1], move.goal, atol=1e-15) and np.all(traj.qd[[0, -1]] == 0)
    assert len(nodes.q) == 21 and np.array_equal(nodes.q[0], move.start)


# command speeds lower than the catalogue's, as a pendant may show (DENSO's VS060 MoveIt figures, the
# VS-6556G's shipped command speeds before issue 24), deg/s
SLOWER_COMMAND_DEG_S = [225.0, 150.0, 163.8, 225.0, 173.1, 360.0]


@pytest.mark.slow
@pytest.mark.parametrize("name, start, goal, speeds", [
    # bench/planners.py --box moves (seed 24) where the planner stopped 0.58 % and 0.89 % above the bound
    ("vs6556g", "21.5,-35.5,-59.4,-126.6,92.7,206.8", "35.7,-75.3,-9.4,43.0,-73.8,57.4", SLOWER_COMMAND_DEG_S),
    ("kr6r900", "-58.8,-77.5,-18.4,-38.4,-13.1,-93.8", "-115.7,-99.8,49.3,-38.5,49.0,217.0", None),
    ("kr6r900", "-32.5,-75.7,-44.0,-111.9,8.5,205.1", "76.4,-72.3,8.4,-12.8,8.3,-267.0", None),  # 0.84 %
])
def test_plan_reaches_the_box_bound(name, start, goal, speeds):
    robot = controller_robot(name)
    if speeds is not None:
        p = load_params(robot)
        robot = robot.physics_only().with_command_limits(np.radians(speeds), p.stream_accel, COMMAND_MARGIN)
    move = make_move(robot, start, goal)
    res = pipeline.plan(robot, move, "timeopt", GASettings(intervals=20), seed=1)
    bound = box_bound(robot, move.start, move.goal)
    assert res.trajectory.verification.passed
    assert res.trajectory.duration <= 1.001 * bound
    assert res.nodes.info["start"] == "synchronised"
    assert res.nodes.info["retimed_duration_s"]["synchronised"] == pytest.approx(bound, abs=1e-6)
