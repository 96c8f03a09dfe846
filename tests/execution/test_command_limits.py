"""The controller's command limits (robot.toml [controller] stream_*): data with provenance, kept by
every plan unless --limits physics, checked here independently on the written trajectory at the
controller's period (first and second differences, as an RC8 checks slvMove setpoints)."""

from __future__ import annotations

import csv
import json
import math

import numpy as np
import pytest
from click.testing import CliRunner

from gen2pac.cli import main
from gen2pac.errors import UserError
from gen2pac.execution.params import COMMAND_MARGIN, load_params
from gen2pac.model.robot import load_robot


def rows_deg(folder):
    """trajectory.csv's rows, controller degrees, and their times."""
    robot = load_robot("vs6556g")
    with (folder / "trajectory.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    t = np.array([float(r["time_s"]) for r in rows])
    q = np.array([[float(r[f"q{j}_rad"]) for j in range(1, 7)] for r in rows])
    return t, robot.to_controller_deg(q)


def on_grid(t, q, period):
    """The trajectory on the controller's grid k * period (linear between rows, which lie on it but
    for the last); the final position held for two more periods, as a stream ends."""
    grid = np.arange(0.0, t[-1] + 1e-12, period)
    if t[-1] - grid[-1] > 1e-9:
        grid = np.append(grid, grid[-1] + period)
    g = np.column_stack([np.interp(np.minimum(grid, t[-1]), t, q[:, j]) for j in range(q.shape[1])])
    return np.vstack([g[:1], g, g[-1:], g[-1:]])


def command_use(folder):
    """Peak |dq|/T and |d2q|/T^2 of the written trajectory as fractions of the command limits."""
    params = load_params(load_robot("vs6556g"))
    T = params.stream_period_s
    t, q = rows_deg(folder)
    g = on_grid(t, q, T)
    v = np.abs(np.diff(g, axis=0)).max(axis=0) / T
    a = np.abs(np.diff(g, 2, axis=0)).max(axis=0) / T**2
    return v / np.degrees(params.stream_speed), a / np.degrees(params.stream_accel)


def test_the_vs6556g_gives_command_limits_with_their_source():
    p = load_params(load_robot("vs6556g"))
    assert p.stream_period_s == 0.008
    assert np.allclose(np.degrees(p.stream_accel)[1], 964.9) and np.allclose(np.degrees(p.stream_speed)[1], 240.0)
    d = p.command_dict()
    assert d["estimated"] is True
    assert "catalogue maximum joint speeds" in d["provenance"]["stream_speed_deg_s"]
    assert "153" in d["provenance"]["stream_speed_deg_s"]
    assert "VS060" in d["provenance"]["stream_accel_deg_s2"]


@pytest.mark.parametrize("name", ["vs6556g", "kr6r900", "irb120", "planar3"])
def test_one_set_of_figures_per_robot(name):
    """Issue 24: a command speed estimate is the robot's own speed limit (its catalogue figure)
    unless a source gives slave-mode figures for it, and a command acceleration estimate is the
    PTP model's (one estimate, one source); no robot carries another robot's figures."""
    robot = load_robot(name)
    p = load_params(robot)
    if not p.has_command_limits:
        return
    prov = p.command_dict()["provenance"]
    if "slave mode" not in prov["stream_speed_deg_s"].lower():
        assert np.allclose(p.stream_speed, robot.v_max, rtol=1e-4), (np.degrees(p.stream_speed), np.degrees(robot.v_max))
    if "slave mode" not in prov["stream_accel_deg_s2"].lower():
        assert np.allclose(p.stream_accel, p.accel, rtol=1e-9)


@pytest.mark.parametrize("name", ["kr6r900", "irb120"])
def test_kuka_and_abb_get_no_invented_command_limits(name):
    p = load_params(load_robot(name))
    assert p.stream_speed is None and p.stream_accel is None and not p.has_command_limits
    assert p.stream_period_s == 0.004 and p.provenance["stream_period_s"]


@pytest.mark.parametrize("key, value, what", [
    ("stream_accel_deg_s2", "[-1.0, 1, 1, 1, 1, 1]", "> 0"),
    ("stream_speed_deg_s", "[100.0, 100.0]", "give 6"),
    ("stream_period_s", "0", "> 0"),
])
def test_bad_command_limits_are_refused_naming_the_key(tmp_path, key, value, what):
    f = tmp_path / "c.toml"
    f.write_text(f"[controller]\n{key} = {value}\n")
    with pytest.raises(UserError, match=key) as exc:
        load_params(load_robot("vs6556g"), f)
    assert what in str(exc.value)


def test_the_default_plan_keeps_the_command_limits_at_the_stream_period(default_project):
    """Done criterion of the plan side: the written trajectory, on the RC8's 8 ms grid, asks for no
    more than the command speed and acceleration on any axis (with the planner's 1 % margin the
    peaks sit between 95 and 100 %); plan.json says which limits were kept."""
    v, a = command_use(default_project)
    assert v.max() <= 1.0 and a.max() <= 1.0, (v, a)
    assert v.max() > 0.95 and a.max() > 0.5  # the limits bind (J2's speed); not a trivially slow plan
    plan = json.loads((default_project / "plan.json").read_text())
    assert plan["limits_mode"]["mode"] == "controller" and plan["limits_mode"]["margin"] == COMMAND_MARGIN
    j2 = plan["limits"][1]
    assert j2["speed_limit"] == "command" and j2["accel_limit"] == "command"
    assert math.isclose(j2["max_speed_deg_s"], 240.0 * (1 - COMMAND_MARGIN), rel_tol=1e-6)
    assert math.isclose(j2["max_accel_deg_s2"], 964.9 * (1 - COMMAND_MARGIN), rel_tol=1e-6)
    assert plan["command_limits"]["stream_accel_deg_s2"][1] == 964.9
    assert "Limits kept" in (default_project / "denso-rc7" / "README.txt").read_text()


def test_a_physics_only_plan_breaks_them_and_says_so(physics_project):
    v, a = command_use(physics_project)
    assert a.max() > 5.0  # J2 at about 10800 deg/s^2 against 965
    plan = json.loads((physics_project / "plan.json").read_text())
    assert plan["limits_mode"]["mode"] == "physics"
    assert "an RC8 would refuse this stream" in plan["limits_mode"]["text"]
    assert "physics only: an RC8 would refuse" in (physics_project / "denso-rc7" / "README.txt").read_text()
    assert all("speed_limit" not in row for row in plan["limits"])


@pytest.mark.slow
def test_the_summary_names_the_limits_and_what_binds(tmp_path):
    r = CliRunner().invoke(main, ["plan", "--robot", "planar3", "--out", str(tmp_path / "o")])
    assert r.exit_code == 0, r.output
    lines = r.stderr.splitlines() + r.output.splitlines()
    (lim,) = [ln for ln in lines if ln.startswith("  limits: ")]
    assert "no controller command limits" in lim and "binding:" in lim
