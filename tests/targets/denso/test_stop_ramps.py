"""The stop ramps a stream would send if stopped at any setpoint: built as the session builds them,
checked against the joint range and the torque limits before anything is streamed."""

from __future__ import annotations

import json
import math
import shutil
from dataclasses import replace

import numpy as np
import pytest
from click.testing import CliRunner

from gen2pac.cli import main
from gen2pac.errors import InfeasibleError
from gen2pac.targets.denso import stream
from gen2pac.targets.denso.stream.command import RAMP_MARGIN, START_COPIES, framed, stop_ramp
from gen2pac.targets.denso.stream.ramps import check_stop_ramps, stream_range


@pytest.fixture(scope="module")
def job_sp(default_project):
    job = stream.load_job(default_project)
    return job, stream.resample(job, 100)


def test_every_moving_setpoint_gets_a_checked_ramp_and_the_fastest_stops_where_physics_says(job_sp):
    job, sp = job_sp
    res = check_stop_ramps(job, sp)
    seq = np.array(framed(sp.deg.tolist()))
    moving = int(np.sum(np.any(np.abs(np.diff(seq, axis=0)) > 1e-12, axis=1)))
    assert res["ramps"] == moving > 100
    assert 0.2 < res["torque"][0] < 1.0 and res["margin_deg"][0] > 0
    # the setpoint where J2 is fastest: its ramp must stop J2 within v^2 / (2 * 0.95 a) (+ one step)
    v = np.diff(seq, axis=0) / job.command.period
    k = int(np.argmax(np.abs(v[:, 1]))) + 1
    ramp = stop_ramp(seq[k - 1], seq[k], job.command, stream_range(job))
    a = job.command.accel[1] * RAMP_MARGIN
    dist = abs(ramp[-1][1] - seq[k][1])
    vk = abs(v[k - 1, 1])
    assert vk > 100  # deg/s: a real stop from speed
    assert vk**2 / (2 * a) - vk * job.command.period <= dist <= vk**2 / (2 * a) + vk * job.command.period
    steps = np.diff(np.array([seq[k - 1], seq[k], *ramp]), axis=0) / job.command.period
    assert np.all(np.abs(np.diff(steps[:, 1])) / job.command.period <= job.command.accel[1] * (1 + 1e-9))


def test_a_ramp_that_would_end_past_the_range_uses_the_limit_itself(job_sp):
    """The plan brakes J2 into its goal at up to 99 % of the command acceleration; a 95 % ramp from
    there runs on past the goal. With the range end at the goal, the ramp brakes at the limit and
    stops inside, and the check passes."""
    job, sp = job_sp
    goal = sp.deg[-1].copy()
    j = 1
    toward = np.sign(sp.deg[-1, j] - sp.deg[0, j])
    tight = replace(job, hi_deg=np.where(np.arange(len(goal)) == j, goal[j], job.hi_deg)) if toward > 0 else \
        replace(job, lo_deg=np.where(np.arange(len(goal)) == j, goal[j], job.lo_deg))
    seq = framed(sp.deg.tolist())
    lo, hi = stream_range(tight)
    overshoot = [k for k in range(1, len(seq)) if (r := stop_ramp(seq[k - 1], seq[k], job.command))
                 and not (lo[j] - 1e-6 <= r[-1][j] <= hi[j] + 1e-6)]
    assert overshoot, "no 95 % ramp would leave the range: the case is not exercised"
    k = overshoot[0]
    inside = stop_ramp(seq[k - 1], seq[k], job.command, (lo, hi))
    assert lo[j] - 1e-6 <= inside[-1][j] <= hi[j] + 1e-6 and len(inside) < len(stop_ramp(seq[k - 1], seq[k], job.command))
    check_stop_ramps(tight, sp)


def test_a_ramp_outside_the_range_is_refused_naming_setpoint_axis_and_range(job_sp):
    job, sp = job_sp
    goal = sp.deg[-1]
    slow = replace(job.command, accel=tuple(a * 0.5 for a in job.command.accel))  # a controller that brakes slower
    tight = replace(job, command=slow, hi_deg=np.maximum(goal, job.lo_deg) + 0.01, lo_deg=np.minimum(sp.deg.min(axis=0),
                                                                                                    job.hi_deg) - 0.01)
    with pytest.raises(InfeasibleError) as exc:
        check_stop_ramps(tight, sp)
    msg = str(exc.value)
    assert msg.startswith("a stop at setpoint ") and "outside its range" in msg and "not streamed" in msg, msg
    k = int(msg.split("setpoint ")[1].split(" ")[0])
    assert START_COPIES < k <= sp.count + START_COPIES and "--speed" in msg


def test_a_ramp_over_the_torque_limits_is_refused(job_sp):
    job, sp = job_sp
    res = check_stop_ramps(job, sp)
    use, j = res["torque"]
    weak = replace(job, tau_max=job.tau_max * np.where(np.arange(len(job.tau_max)) == j, 0.9 * use, 1.0))
    with pytest.raises(InfeasibleError, match=rf"N m on {job.robot.controller_names[j]} .*over its limit"):
        check_stop_ramps(weak, sp)


def test_the_dry_run_says_the_ramps_were_checked_and_keeps_them_inside_a_range_ending_at_the_goal(default_project,
                                                                                                  tmp_path):
    folder = tmp_path / "p"
    shutil.copytree(default_project, folder)
    plan = json.loads((folder / "plan.json").read_text())
    goal = plan["moves"][-1]["goal_deg"][1]
    start = plan["moves"][0]["start_deg"][1]
    plan["limits"][1]["max_deg" if goal > start else "min_deg"] = goal  # J2's range ends at the goal
    (folder / "plan.json").write_text(json.dumps(plan))
    r = CliRunner().invoke(main, ["stream", str(folder), "--dry-run", str(tmp_path / "pk.log")])
    assert r.exit_code == 0, r.output
    assert "a stop at any setpoint ramps to rest within the range and torque limits" in r.output
    assert "closest 0.0 deg to a range end (J2)" in r.output, r.output
    assert math.isfinite(goal)
