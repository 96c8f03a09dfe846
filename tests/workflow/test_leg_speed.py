"""A move kept at the programmer's speed (a job's speed_pct, what gen2pac import keeps): the programs,
trajectory.csv and plan.json all show the same slowed motion, and the slowed trajectory is checked
again against the limits by a computation of its own here."""

import csv
import json

import numpy as np
import pytest
from click.testing import CliRunner

from gen2pac.cli import main
from gen2pac.model.robot import load_robot
from gen2pac.planning.retime import inverse_dynamics

JOB = """robot = "vs6556g"
name = "SLOW"
start = "a"
targets = ["denso-rc7", "csv"]
[points]
a = {{ joints_deg = [0, 0, 90, 0, 90, 0] }}
b = {{ joints_deg = [60, 20, 80, 0, 70, 0] }}
[[moves]]
to = "b"
{speed}
[[moves]]
to = "a"
"""


def _plan(tmp_path, speed):
    job = tmp_path / f"job{len(speed)}.toml"
    job.write_text(JOB.format(speed=speed))
    out = tmp_path / f"out{len(speed)}"
    r = CliRunner().invoke(main, ["plan", "--job", str(job), "--out", str(out), "-q", "--no-report"])
    assert r.exit_code == 0, r.output
    with open(out / "trajectory.csv") as f:
        rows = list(csv.reader(f))
    head, data = rows[0], np.array([[float(x) for x in r] for r in rows[1:]])
    return json.loads((out / "plan.json").read_text()), head, data


@pytest.mark.slow
def test_a_move_at_50_percent_runs_slowed_in_every_output(tmp_path):
    full, head, fast = _plan(tmp_path, "")
    half, _head, slow = _plan(tmp_path, "speed_pct = 50")
    t_full = full["moves"][0]["duration_s"]
    t_half = half["moves"][0]["duration_s"]
    assert t_half == pytest.approx(2 * t_full, abs=2e-6)  # speed 50 %: twice the time on the same path
    assert half["moves"][1]["duration_s"] == pytest.approx(full["moves"][1]["duration_s"], abs=1e-9)
    # trajectory.csv: move 1 lasts what plan.json and the program say
    t, move = slow[:, 0], slow[:, 1]
    assert t[move == 1][-1] == pytest.approx(t_half, abs=1e-6)
    assert half["cycle"]["motion_s"] == pytest.approx(t_half + half["moves"][1]["duration_s"], abs=1e-5)
    assert half["cycle"]["actions_s"] == pytest.approx(0.0, abs=1e-6)
    assert half["duration_s"] == pytest.approx(t[-1], abs=1e-6)
    # every 8 ms, and the peak speed of move 1 halved
    n = load_robot("vs6556g").dof
    qd = slow[move == 1][:, 2 + n:2 + 2 * n]
    qd_fast = fast[fast[:, 1] == 1][:, 2 + n:2 + 2 * n]
    assert np.abs(qd).max() == pytest.approx(np.abs(qd_fast).max() / 2, rel=0.02)
    assert np.allclose(np.diff(t[move == 1])[:-1], 0.008, atol=1e-9)
    # its torques recomputed here (rnea with Coulomb friction) match the file and stay within the limits
    robot = load_robot("vs6556g")
    rows = slow[move == 1]
    q, qdd, tau = rows[:, 2:2 + n], rows[:, 2 + 2 * n:2 + 3 * n], rows[:, 2 + 3 * n:2 + 4 * n]
    mid = slice(1, -1)  # the resting end rows take friction in the direction of motion
    again = inverse_dynamics(robot, q[mid], qd[mid], qdd[mid])
    assert np.allclose(again, tau[mid], atol=1e-4)
    assert np.all(np.abs(tau) <= robot.tau_max * 1.005)
