"""The CLI end to end, into temporary folders."""

import json
import re
import subprocess
import sys

import numpy as np
import pytest
from click.testing import CliRunner

from gen2pac.cli import main


def run(*args):
    return CliRunner().invoke(main, list(args), catch_exceptions=False)


@pytest.fixture(scope="module")
def vs_out(default_project):
    """The main job's folder (planned once per test run; with every target)."""
    return default_project


def test_main_job_writes_wincaps_project(vs_out):
    d = vs_out / "denso-rc7"
    assert sorted(p.name for p in d.iterdir()) == ["GAMOVE.pac", "GAMOVE_JT.pac", "GAMOVE_PATH.pac", "README.txt",
                                                   "jtable.csv", "times.csv"]
    assert sorted(p.name for p in vs_out.iterdir() if p.is_file()) == [".gen2pac-output", "plan.json", "report.html",
                                                                      "trajectory.csv"]
    motion = (d / "GAMOVE.pac").read_bytes()
    motion.decode("ascii")
    assert motion.count(b"\r\n") == motion.count(b"\n")  # CRLF only
    lines = motion.decode().split("\r\n")
    assert lines[0].startswith("'!TITLE \"") and lines[1] == "PROGRAM GAMOVE"
    body = [ln.strip() for ln in lines]
    moves = [ln.split("'")[0].strip() for ln in body if ln.startswith("MOVE")]
    assert moves[0] == "MOVE P, @E J10, S=20"  # exact move to the start point
    assert all(m.startswith("MOVE P, @P J") for m in moves[1:-1])
    assert moves[-1].startswith("MOVE P, @E J30, S=")  # timeopt: N = 20 intervals, J10..J30
    plan = json.loads((vs_out / "plan.json").read_text())
    ex = plan["execution"]["denso-rc7"]
    assert len(moves) - 1 == ex["points"]  # the motions the virtual controller chose
    assert ex["predicted_s"] <= ex["naive_predicted_s"]
    # the plan keeps the RC8's command limits (estimated: the catalogue speeds, J2 240 deg/s, less 1 %);
    # the one-line PTP program (the same speeds and accelerations, and the @E settling) is predicted
    # slower; the same path on physics alone is faster than both
    assert plan["limits_mode"]["mode"] == "controller" and "margin" in plan["limits_mode"]
    assert plan["cycle"]["physics_only_same_path_s"] < ex["planned_s"] < ex["predicted_s"]
    first_move = next(i for i, ln in enumerate(body) if ln.startswith("MOVE"))
    assert body.index("TAKEARM") < first_move < body.index("GIVEARM")
    assert "TAKEARM" in body and "GIVEARM" in body and body[-2] == "END"
    jt = (d / "GAMOVE_JT.pac").read_text().splitlines()
    assert jt[1] == "PROGRAM GAMOVE_JT"
    assert jt[4].strip() == "J10 = (-90.000, -90.000, 0.000, 0.000, 0.000, 0.000)"
    assert [ln.strip() for ln in jt if ln.strip().startswith("J30")] == [
        "J30 = (-90.000, 90.000, 0.000, 0.000, 0.000, 0.000)"
    ]
    assert "J(" not in (d / "GAMOVE_JT.pac").read_text()  # RC7 literals are untyped tuples
    readme = (d / "README.txt").read_text()
    assert "WINCAPS III" in readme and "external speed" in readme and "ESTIMATE" in readme
    times = {"planned": ex["planned_s"], "predicted": ex["predicted_s"], "naive": ex["naive_predicted_s"]}
    for word, t in times.items():  # the three times side by side
        assert re.search(rf"^  {word} +{t:.3f} ", readme, re.M), word


def test_plan_json_and_trajectory(vs_out):
    plan = json.loads((vs_out / "plan.json").read_text())
    for key in ("robot", "limits", "seed", "ga_settings", "moves", "duration_s", "verification", "execution"):
        assert key in plan
    assert plan["robot"]["dynamics_estimated"] is True
    (move,) = plan["moves"]
    assert move["node_points_deg"][0] == [-90, -90, 0, 0, 0, 0]
    assert move["node_points_deg"][-1] == [-90, 90, 0, 0, 0, 0]
    assert move["duration_s"] == plan["duration_s"] == plan["cycle"]["planned_s"]
    ver = plan["verification"]
    assert ver["passed"] and max(ver["peak_torque_fraction"].values()) <= 1.005
    assert max(ver["peak_velocity_fraction"].values()) <= 1.005
    rows = (vs_out / "trajectory.csv").read_text().splitlines()
    head = rows[0].split(",")
    assert head[:3] == ["time_s", "move", "q1_rad"] and head[-1] == "tau6_Nm" and len(head) == 26
    t = np.array([float(r.split(",")[0]) for r in rows[1:]])
    assert t[-1] == pytest.approx(plan["duration_s"], abs=1e-6)
    np.testing.assert_allclose(np.diff(t)[:-1], 0.008, atol=1e-6)


@pytest.mark.slow
def test_planar3_end_to_end(tmp_path):
    out = tmp_path / "p3"
    r = run("plan", "--robot", "planar3", "--out", str(out), "--start", "0,0,0", "--goal", "90,60,30")
    assert r.exit_code == 0, r.output
    assert "planned duration" in r.output
    plan = json.loads((out / "plan.json").read_text())
    assert plan["verification"]["passed"]
    assert (out / "csv" / "trajectory.csv").is_file()
    assert plan["robot"]["name"] == "planar3"


@pytest.mark.slow
def test_thesis_method_runs(tmp_path):
    out = tmp_path / "t"
    r = run("plan", "--robot", "planar3", "--out", str(out), "--method", "thesis", "-q")
    assert r.exit_code == 0, r.output
    plan = json.loads((out / "plan.json").read_text())
    assert plan["method"] == "thesis" and len(plan["moves"][0]["history"]) == 80


def test_robots_lists_limits_and_estimates():
    r = run("robots")
    assert r.exit_code == 0
    assert "vs6556g" in r.output and "planar3" in r.output and "estimated" in r.output
    assert "-170 .. 170" in r.output


def test_help_does_not_import_heavy_modules():
    code = "import sys; from gen2pac.cli import main; print(any(m in sys.modules for m in ('toppra','pinocchio','numpy','scipy')))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
    # and --help itself loads none of them either (its time is bench/speed.py's business)
    code = ("import sys; from click.testing import CliRunner; from gen2pac.cli import main; "
            "r = CliRunner().invoke(main, ['plan', '--help']); "
            "print(r.exit_code, any(m in sys.modules for m in ('toppra','pinocchio','numpy','scipy')))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "0 False"
