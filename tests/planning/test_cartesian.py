"""Cartesian TCP paths sampled into joint space (gen2pac.planning.cartesian): on the path within the
tolerance (checked here with the robot's own forward kinematics on a spline built here), the density
chosen from the tolerance, and every refusal naming the path and where."""

import math

import numpy as np
import pytest
from scipy.interpolate import CubicSpline

from gen2pac.model.robot import load_robot
from gen2pac.planning import cartesian as C


@pytest.fixture(scope="module")
def vs():
    return load_robot("vs6556g")


def _dense_tcp_distance(robot, path, sp, per_interval=40, tool=None):
    """Largest distance of the TCP from ``path`` along a not-a-knot spline through the samples, at
    ``per_interval`` points per interval, from Robot.flange_positions (not the module's FK)."""
    spline = CubicSpline(sp.s, sp.q, bc_type="not-a-knot", axis=0)
    u = np.linspace(0.0, 1.0, per_interval * (len(sp.s) - 1) + 1)
    qs = spline(u)
    if tool is None:
        pts = robot.flange_positions(qs)
    else:
        pts = []
        for q in qs:
            p, R = robot.flange_pose(q)
            pts.append(p + R @ tool[0])
        pts = np.array(pts)
    return float(path.distance(pts).max())


def _line_from(robot, deg, offset_m, rotate=None):
    q0 = robot.from_controller_deg(deg)
    p0, R0 = robot.flange_pose(q0)
    R1 = R0 if rotate is None else R0 @ rotate
    return q0, C.line(p0, R0, p0 + np.asarray(offset_m), R1)


def test_a_line_down_the_tool_axis_stays_on_the_line(vs):
    q0, path = _line_from(vs, [0, 0, 90, 0, 90, 0], [0.03, 0.1, -0.25])
    sp = C.sample(vs, path, q0, label="move 1")
    assert np.allclose(sp.q[0], q0)
    on = vs.flange_positions(sp.q)
    assert path.distance(on).max() < 1e-8  # every sample on the line
    assert np.allclose(on[-1], path.p1, atol=1e-8)
    assert _dense_tcp_distance(vs, path, sp) <= C.TOLERANCE_M
    assert sp.deviation_m <= C.TOLERANCE_M
    # orientation held: the flange rotation is the same at every sample
    for q in sp.q[:: max(1, len(sp.q) // 7)]:
        assert np.allclose(vs.flange_pose(q)[1], path.R0, atol=1e-8)


def test_the_density_comes_from_the_tolerance(vs):
    q0, path = _line_from(vs, [-30, 20, 80, 10, 60, 0], [0.15, 0.2, -0.1], rotate=C._exp3(np.array([0, 0, 0.8])))
    coarse = C.sample(vs, path, q0, tol_m=5e-5)
    fine = C.sample(vs, path, q0, tol_m=2e-7)
    assert len(fine.s) > len(coarse.s)
    assert _dense_tcp_distance(vs, path, fine) <= 2e-7 * 1.05
    assert _dense_tcp_distance(vs, path, coarse) <= 5e-5


def test_orientation_is_slerped_on_the_path_parameter(vs):
    axis = np.array([1.0, 1.0, 0.0]) / math.sqrt(2)
    q0, path = _line_from(vs, [0, 0, 90, 0, 90, 0], [0.0, 0.05, -0.05], rotate=C._exp3(axis * 0.6))
    sp = C.sample(vs, path, q0)
    for s, q in zip(sp.s, sp.q):
        R = vs.flange_pose(q)[1]
        # the angle from R0 grows linearly with s about one fixed axis
        w = C._log3(path.R0.T @ R)
        assert np.linalg.norm(w) == pytest.approx(0.6 * s, abs=1e-7)
        if s > 0:
            assert np.allclose(w / np.linalg.norm(w), axis, atol=1e-6)


def test_a_tool_offset_moves_the_tcp_not_the_flange_on_the_line(vs):
    tool = (np.array([0.0, 0.0, 0.12]), np.eye(3))
    q0 = vs.from_controller_deg([0, 0, 90, 0, 90, 0])
    pf, R0 = vs.flange_pose(q0)
    p0 = pf + R0 @ tool[0]
    path = C.line(p0, R0, p0 + [0.0, 0.0, 0.0], R0 @ C._exp3(np.array([0.0, 0.4, 0.0])))  # turn about the TCP
    sp = C.sample(vs, path, q0, tool=tool)
    assert _dense_tcp_distance(vs, path, sp, tool=tool) <= C.TOLERANCE_M
    flange = vs.flange_positions(sp.q)
    assert np.linalg.norm(flange[-1] - flange[0]) > 0.03  # the flange swings round the fixed TCP


def test_an_arc_through_three_points(vs):
    q0 = vs.from_controller_deg([0, 0, 90, 0, 90, 0])
    p0, R0 = vs.flange_pose(q0)
    pv, p1 = p0 + [0.05, 0.05, -0.05], p0 + [0.0, 0.1, -0.1]
    path = C.arc(p0, R0, pv, p1, R0)
    assert path.kind == "circular"
    assert path.distance(np.array([p0, pv, p1])).max() < 1e-12
    assert np.allclose(path.position([0.0, 1.0]), [p0, p1], atol=1e-12)
    # the via lies on the arc between the ends
    assert 0 < path.angle < 2 * math.pi and path.length == pytest.approx(path.radius * path.angle)
    sp = C.sample(vs, path, q0, label="move 3")
    assert _dense_tcp_distance(vs, path, sp) <= C.TOLERANCE_M
    on = vs.flange_positions(sp.q)
    assert np.abs(np.linalg.norm(on - path.centre, axis=1) - path.radius).max() < 1e-8


def test_an_arc_through_points_on_one_line_is_refused():
    p0 = np.zeros(3)
    with pytest.raises(C.CartesianPathError, match="move 4: the start, via and target points lie on one line"):
        C.arc(p0, np.eye(3), [0.1, 0, 0], [0.2, 0, 0], np.eye(3), label="move 4")


def test_a_line_through_the_wrist_singularity_is_refused_naming_the_move_and_where(vs):
    qa = vs.from_controller_deg([0, 10, 100, 0, 20, 0])
    qb = vs.from_controller_deg([0, 30, 60, 0, -20, 0])
    pa, Ra = vs.flange_pose(qa)
    pb, Rb = vs.flange_pose(qb)
    with pytest.raises(C.CartesianPathError) as e:
        C.sample(vs, C.line(pa, Ra, pb, Rb), qa, label="move 2 (above_pick -> pick)")
    msg = str(e.value)
    assert msg.startswith("move 2 (above_pick -> pick): the TCP path passes through the wrist singularity (J5 = 0)")
    assert "% of the way" in msg


def test_a_line_over_the_j1_axis_is_refused_as_the_shoulder_singularity(vs):
    # the tool points along +x, its wrist centre 80 mm behind the flange: the line at x = 80 mm takes the
    # wrist centre straight across the J1 axis
    from gen2pac.model.ik import solutions

    q0 = solutions(vs, (80, 150, 600, 0, 90, 0), "denso", "flange")[0]
    p0, R0 = vs.flange_pose(q0)
    with pytest.raises(C.CartesianPathError) as e:
        C.sample(vs, C.line(p0, R0, p0 + [0.0, -0.3, 0.0], R0), q0, label="move 6")
    assert str(e.value).startswith("move 6: the TCP path passes through the shoulder singularity (the wrist centre "
                                   "crosses the J1 axis) between ")


def test_a_line_out_of_reach_is_refused(vs):
    q0, path = _line_from(vs, [0, 0, 90, 0, 90, 0], [0.6, 0.0, 0.0])
    with pytest.raises(C.CartesianPathError, match=r"move 5: the TCP path leaves the reach of 'vs6556g' at \d+\.\d % of the way"):
        C.sample(vs, path, q0, label="move 5")


def test_near_a_singularity_is_refused_by_the_jacobian(vs):
    # J5 at 0.5 deg, a 2 mm line: no flip, but the wrist within 1 deg of its singularity all along
    q0 = vs.from_controller_deg([0, 0, 90, 0, 0.5, 0])
    p0, R0 = vs.flange_pose(q0)
    with pytest.raises(C.CartesianPathError, match=r"too close to a singularity at .*smallest singular value"):
        C.sample(vs, C.line(p0, R0, p0 + [0.0, 0.0, -0.002], R0), q0)


def test_distance_to_a_line_and_an_arc():
    line = C.line([0, 0, 0], np.eye(3), [1, 0, 0], np.eye(3))
    assert np.allclose(line.distance(np.array([[0.5, 0.3, 0.4], [2, 0, 0], [-1, 0, 0]])), [0.5, 1.0, 1.0])
    arc = C.arc([1, 0, 0], np.eye(3), [0, 1, 0], [-1, 0, 0], np.eye(3))  # a half circle round the origin
    assert arc.radius == pytest.approx(1.0) and arc.angle == pytest.approx(math.pi)
    assert np.allclose(arc.distance(np.array([[0, 2, 0], [0, 1, 0.5], [0, -1, 0]])), [1.0, 0.5, math.sqrt(2)])
