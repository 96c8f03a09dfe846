"""Bad input: every case of the error catalogue gives one ``error:`` line naming the bad value and
what would be valid, the exit code of its class (2 input, 1 planning), no traceback, and no output
folder. Input errors are raised before any planning starts."""

import os
import re
import sys
from pathlib import Path

import pytest
from click.testing import CliRunner

from gen2pac.cli import main
from gen2pac.errors import InfeasibleError, PlanningError, RobotModelError, UserError
from gen2pac.output.folder import MARKER
from gen2pac.targets import TARGETS

VS_RANGE = {"J1": (-170, 170), "J2": (-100, 135), "J3": (-119, 166), "J4": (-190, 190), "J5": (-120, 120),
            "J6": (-360, 360)}
SMALL = ["--generations", "8", "--population", "12", "--intervals", "6"]


def invoke(*args):
    return CliRunner().invoke(main, list(args), catch_exceptions=False)


def plan(tmp_path, *args, robot=("--robot", "vs6556g")):
    return invoke("plan", *robot, "--out", str(tmp_path / "out"), "-q", *args)


def error_line(r, code, *needles):
    """The one ``error:`` line; checks the exit code, no traceback, nothing on stdout."""
    assert r.exit_code == code, (r.exit_code, r.output)
    assert "Traceback" not in r.output
    lines = [ln for ln in r.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1, r.stderr
    line = lines[0]
    assert line.startswith("error: "), line
    assert r.stdout == ""
    for n in needles:
        assert n in line, f"{n!r} not in {line!r}"
    return line


@pytest.fixture
def no_planning(monkeypatch):
    """Input errors must be found before the planner starts."""

    def boom(*a, **k):
        raise AssertionError("planning started before the input was checked")

    monkeypatch.setattr("gen2pac.planning.timeopt.run_timeopt", boom)
    monkeypatch.setattr("gen2pac.planning.ga.run_thesis_ga", boom)


@pytest.fixture(autouse=True)
def no_stray_folders(tmp_path):
    yield
    stray = [n for n in os.listdir(tmp_path) if re.search(r"gen2pac-(tmp|old|probe)", n)]
    assert not stray


# ---------------------------------------------------------------------------- robot
def test_unknown_robot_lists_the_known_ones(tmp_path, no_planning):
    line = error_line(plan(tmp_path, robot=("--robot", "vs6555")), 2, "'vs6555'", "known robots:")
    for name in ("irb120", "kr6r900", "planar3", "vs6556g"):
        assert name in line
    assert not (tmp_path / "out").exists()


def test_robot_and_urdf_together(tmp_path, no_planning):
    urdf = Path(__file__).resolve().parent.parent / "robots" / "planar3" / "planar3.urdf"
    error_line(plan(tmp_path, robot=("--robot", "planar3", "--urdf", str(urdf))), 2, "either", "--robot", "--urdf")


# ---------------------------------------------------------------------------- joint lists
@pytest.mark.parametrize("flag", ["--start", "--goal"])
@pytest.mark.parametrize("text, got", [("1,2,3", 3), ("1,2,3,4,5,6,7", 7), ("", 1), ("1,2,3,4,5,6,", 7)])
def test_wrong_number_of_joint_values(tmp_path, no_planning, flag, text, got):
    error_line(plan(tmp_path, flag, text), 2, flag, "expected 6", f"got {got}", "J1, J2, J3, J4, J5, J6", "degrees")


@pytest.mark.parametrize("flag", ["--start", "--goal"])
@pytest.mark.parametrize(
    "text, bad, what",
    [
        ("0,0,x,0,0,0", "value 3 is 'x'", "not a number"),
        ("0,0,0,nan,0,0", "value 4 is 'nan'", "not a finite number"),
        ("inf,0,0,0,0,0", "value 1 is 'inf'", "not a finite number"),
        ("0,-inf,0,0,0,0", "value 2 is '-inf'", "not a finite number"),
        ("0,0,0,0,0,1e400", "value 6 is '1e400'", "not a finite number"),
        ("0,0,,0,0,0", "value 3 is empty", "('0,0,,0,0,0')"),
        ("0,0,0,0, ,0", "value 5 is empty", ""),
        ("0;0;0;0;0;0", "expected 6", "got 1"),
        ("1.2.3,0,0,0,0,0", "value 1 is '1.2.3'", "not a number"),
    ],
)
def test_bad_joint_values(tmp_path, no_planning, flag, text, bad, what):
    line = error_line(plan(tmp_path, flag, text), 2, flag, bad, what)
    if "expected" not in bad:
        assert "give 6 comma-separated finite numbers in degrees (J1, J2, J3, J4, J5, J6)" in line


@pytest.mark.parametrize(
    "flag, text, joint, value",
    [
        ("--start", "500,0,0,0,0,0", "J1", "500"),
        ("--start", "0,-100.5,0,0,0,0", "J2", "-100.5"),
        ("--goal", "0,0,167,0,0,0", "J3", "167"),
        ("--goal", "0,0,0,0,0,-361", "J6", "-361"),
    ],
)
def test_pose_outside_a_joint_range(tmp_path, no_planning, flag, text, joint, value):
    lo, hi = VS_RANGE[joint]
    error_line(plan(tmp_path, flag, text), 2, flag, f"joint {joint} = {value} deg", f"range {lo} .. {hi} deg")


def test_pose_on_the_range_boundary_is_accepted(vs):
    from gen2pac.job.checks import make_move

    m = make_move(vs, "170,-100,-119,190,120,-360", "-170,135,166,-190,-120,360")
    assert m.start_deg[0] == 170 and m.goal_deg[-1] == 360


@pytest.mark.parametrize("args", [("--start", "10,20,30,0,0,0", "--goal", "10,20,30,0,0,0"),
                                  ("--goal", "-90,-90,0,0,0,0")])  # the default start
def test_start_equal_to_goal_is_refused(tmp_path, no_planning, args):
    line = error_line(plan(tmp_path, *args), 2, "--start equals --goal", "no motion to plan",
                      "give a --goal that differs from --start")
    assert re.search(r"J = \((10, 20, 30, 0, 0, 0|-90, -90, 0, 0, 0, 0)\) deg", line)


# ---------------------------------------------------------------------------- payload
@pytest.mark.parametrize("mass, what", [("-1", "is below the minimum 0"), ("-0.001", "below the minimum 0"),
                                        ("abc", "is not a number"), ("nan", "not a finite number"),
                                        ("inf", "not a finite number"), ("", "is not a number")])
def test_bad_payload(tmp_path, no_planning, mass, what):
    error_line(plan(tmp_path, "--payload", mass), 2, f"--payload: {mass!r}", what, "give a number >= 0")


@pytest.mark.parametrize("flag, value", [("--payload-com", "0,0,0.1"), ("--payload-inertia", "0.1,0.1,0.1")])
def test_payload_details_without_payload(tmp_path, no_planning, flag, value):
    error_line(plan(tmp_path, flag, value), 2, "--payload-com / --payload-inertia need --payload KG")


@pytest.mark.parametrize("value, what", [("0.1,0.1", "expected 3"), ("-1,1,1", "negative moment"),
                                         ("1,1,5", "triangle inequality")])
def test_bad_payload_inertia(tmp_path, no_planning, value, what):
    error_line(plan(tmp_path, "--payload", "1", "--payload-inertia", value), 2, "--payload-inertia", what)


def test_payload_that_gravity_alone_makes_infeasible(tmp_path, no_planning):
    line = error_line(plan(tmp_path, "--payload", "100"), 1, "gravity alone needs", "on joint J5",
                      "at J = (-90.0, -90.0, 0.0, 0.0, 0.0, 0.0) deg", "above its limit 15.5 N m",
                      "(payload 100 kg)", "lighten the payload")
    assert re.search(r"needs [0-9]+\.[0-9] N m on joint J5", line)
    assert not (tmp_path / "out").exists()


# ---------------------------------------------------------------------------- user URDF
from urdf_snippets import INERTIAL, URDF  # noqa: E402


@pytest.mark.parametrize(
    "text, needles",
    [
        ("<robot name='x'><link", ("does not parse", "Couldn't find end of Start Tag")),
        ("", ("does not parse", "Document is empty")),
        ("<robot name='x'><link name='a'/></rob>", ("does not parse",)),
        (URDF.format(inertial="", effort='effort="10"'), ("link 'l1'", "joint 'j1'", "no inertial")),
        (URDF.format(inertial=INERTIAL, effort='effort="0"'),
         ("joint 'j1' has effort 0.0", "0 or missing means the torque limit is unknown, not zero", "robot.toml")),
        (URDF.format(inertial=INERTIAL, effort=""),
         ("joint 'j1' has no effort", "0 or missing means the torque limit is unknown, not zero", "robot.toml")),
        (URDF.format(inertial=INERTIAL, effort='effort="-5"'), ("negative effort",)),
        (URDF.format(inertial=INERTIAL, effort='effort="10"').replace('<child link="l1"/>', '<child link="l2"/>'),
         ("l2",)),
        (URDF.format(inertial=INERTIAL, effort='effort="10"').replace('<limit lower="-1" upper="1"', '<limit upper="1"'),
         ()),
    ],
)
def test_bad_urdf(tmp_path, no_planning, text, needles):
    """Every URDF error names the file (issue 24: some did not)."""
    p = tmp_path / "user.urdf"
    p.write_text(text)
    error_line(plan(tmp_path, "--start", "0", "--goal", "10", robot=("--urdf", str(p))), 2, "user.urdf", *needles)


def test_missing_urdf_file(tmp_path, no_planning):
    error_line(plan(tmp_path, robot=("--urdf", str(tmp_path / "nope.urdf"))), 2, "nope.urdf", "does not exist")


def test_bad_robot_toml_beside_a_urdf(tmp_path, no_planning):
    (tmp_path / "user.urdf").write_text(URDF.format(inertial=INERTIAL, effort='effort="3"'))
    (tmp_path / "robot.toml").write_text("[robot\nname = 1\n")
    error_line(plan(tmp_path, robot=("--urdf", str(tmp_path / "user.urdf"))), 2, "robot.toml", "not valid TOML")
    (tmp_path / "robot.toml").write_text('[[joint]]\nname = "j1"\neffort = "strong"\n')
    error_line(plan(tmp_path, "--start", "0", "--goal", "10", robot=("--urdf", str(tmp_path / "user.urdf"))), 2,
               "wrong type", "strong")


def test_urdf_with_an_xml_encoding_declaration_loads(tmp_path):
    """ROS tools (xacro) write <?xml ... encoding="utf-8"?>; lxml refuses that as text."""
    from gen2pac.model.robot import load_robot

    p = tmp_path / "enc.urdf"
    p.write_text('<?xml version="1.0" encoding="utf-8"?>\n' + URDF.format(inertial=INERTIAL, effort='effort="3"'))
    r = load_robot(urdf=p)
    assert r.dof == 1 and r.tau_max[0] == 3.0


# ---------------------------------------------------------------------------- --out
def test_out_is_a_file(tmp_path, no_planning):
    f = tmp_path / "out"
    f.write_bytes(b"keep me")
    error_line(plan(tmp_path), 2, f"--out {str(f)!r}", "exists and is not a folder")
    assert f.read_bytes() == b"keep me"


def test_out_under_a_file(tmp_path, no_planning):
    f = tmp_path / "afile"
    f.write_bytes(b"x")
    out = f / "sub" / "project"
    r = invoke("plan", "--robot", "vs6556g", "--out", str(out), "-q")
    error_line(r, 2, f"{str(f)!r} is a file, not a folder")


@pytest.mark.skipif(not sys.platform.startswith("linux") or not os.path.isdir("/proc/self"), reason="needs /proc")
def test_out_under_proc_is_not_writable_even_for_root(no_planning):
    r = invoke("plan", "--robot", "vs6556g", "--out", "/proc/gen2pac-test-out", "-q")
    error_line(r, 2, "'/proc/gen2pac-test-out'", "cannot create a folder in '/proc'", "choose a writable place")


def test_out_not_writable_permission_error(tmp_path, no_planning, monkeypatch):
    def denied(*a, **k):
        raise PermissionError(13, "Permission denied")

    monkeypatch.setattr(os, "mkdir", denied)
    error_line(plan(tmp_path), 2, "--out", "Permission denied", "choose a writable place")
    monkeypatch.undo()
    assert not (tmp_path / "out").exists()


def test_out_name_that_is_too_long(tmp_path, no_planning):
    r = invoke("plan", "--robot", "vs6556g", "--out", str(tmp_path / ("x" * 300)), "-q")
    error_line(r, 2, "--out", "too long", "choose another folder")


@pytest.mark.parametrize("out", [".", ".."])
def test_out_dot(no_planning, out):
    error_line(invoke("plan", "--robot", "vs6556g", "--out", out, "-q"), 2, f"--out {out!r}", "by its name")


def _tree(root: Path) -> dict[str, bytes]:
    return {str(p.relative_to(root)): p.read_bytes() for p in sorted(root.rglob("*")) if p.is_file()}


@pytest.mark.parametrize("force", [False, True])
def test_non_empty_folder_not_written_by_gen2pac_is_never_replaced(tmp_path, no_planning, force):
    out = tmp_path / "out"
    (out / "sub").mkdir(parents=True)
    (out / "notes.txt").write_bytes(b"my notes\r\n")
    (out / "sub" / "data.bin").write_bytes(bytes(range(256)))
    before = _tree(out)
    r = plan(tmp_path, *(["--force"] if force else []))
    error_line(r, 2, f"--out {str(out)!r}", "non-empty folder that gen2pac did not write",
               "choose a new or empty folder")
    assert _tree(out) == before
    assert sorted(os.listdir(tmp_path)) == ["out"]


def test_gen2pac_folder_needs_force(tmp_path, no_planning):
    out = tmp_path / "out"
    out.mkdir()
    (out / MARKER).write_bytes(b"x")
    (out / "plan.json").write_bytes(b"{}\n")
    before = _tree(out)
    error_line(plan(tmp_path), 2, "already holds a gen2pac output", "add --force")
    assert _tree(out) == before


def test_out_symlink_is_refused(tmp_path, no_planning):
    (tmp_path / "real").mkdir()
    (tmp_path / "out").symlink_to(tmp_path / "real")
    error_line(plan(tmp_path, "--force"), 2, "exists and is not a folder")


# ---------------------------------------------------------------------------- program names, targets
def _too_long(t):
    return "A" * (t.name_max - t.name_suffix_len + 1)


RESERVED = {"denso-rc7": "PROGRAM", "kuka-krc4": "def", "abb-irc5": "MODULE"}


@pytest.mark.parametrize("target", ["denso-rc7", "kuka-krc4", "abb-irc5"])
@pytest.mark.parametrize("kind", ["digit first", "space", "too long", "empty", "unicode", "reserved"])
def test_invalid_program_names(tmp_path, no_planning, target, kind):
    t = TARGETS[target]
    name = {"digit first": "1abc", "space": "a b", "too long": _too_long(t), "empty": "",
            "unicode": "PRÜFUNG", "reserved": RESERVED[target]}[kind]
    r = plan(tmp_path, "--target", target, "--name", name)
    if kind == "reserved":
        error_line(r, 2, f"--name {name!r}", f"is a reserved word of {target}", "choose another name")
    else:
        error_line(r, 2, f"--name {name!r}", f"not a valid {target} program name", f"use {t.name_rule}")


def test_name_invalid_for_one_of_several_targets(tmp_path, no_planning):
    name = "A" * 30  # fine for DENSO (61) and ABB (32), too long for KUKA (22)
    error_line(plan(tmp_path, "--target", "all", "--name", name), 2, "not a valid kuka-krc4 program name")


def test_unknown_target_lists_the_valid_ones(tmp_path, no_planning):
    line = error_line(plan(tmp_path, "--target", "denso-rc9"), 2, "unknown target 'denso-rc9'", "valid:")
    for name in list(TARGETS) + ["all"]:
        assert name in line


# ---------------------------------------------------------------------------- numbers
@pytest.mark.parametrize("points", ["1", "0", "-3"])
def test_points_below_two(tmp_path, no_planning, points):
    error_line(plan(tmp_path, "--points", points), 2, f"--points {points}", "at least 2 points")


def test_j_table_past_the_last_variable(tmp_path, no_planning):
    error_line(plan(tmp_path, "--points", "120"), 2, "J10..J129 runs past J99", "--points <= 90")
    error_line(plan(tmp_path, "--start-index", "95"), 2, "J95..J115 runs past J99", "--start-index <= 79")
    error_line(plan(tmp_path, "--start-index", "-1"), 2, "--start-index -1", "start at 0")


@pytest.mark.parametrize("dt", ["0", "-0.008", "nan", "inf", "2"])
def test_bad_dt(tmp_path, no_planning, dt):
    error_line(plan(tmp_path, "--dt", dt), 2, "--dt", "give a sample period in seconds, 0 < dt <= 1")


@pytest.mark.parametrize(
    "value, needles",
    [
        ("100,100,100", ("--tau-max", "expected 6", "got 3", "N m")),
        ("1,2,3,4,5,6,7", ("expected 6", "got 7")),
        ("100,100,100,10,10,0", ("joint J6 gets 0 N m", "must be a positive number of N m")),
        ("100,-1,100,10,10,5", ("joint J2 gets -1 N m", "positive")),
        ("100,100,nan,10,10,5", ("value 3 is 'nan'", "finite")),
        ("100,100,,10,10,5", ("value 3 is empty",)),
    ],
)
def test_bad_tau_max(tmp_path, no_planning, value, needles):
    error_line(plan(tmp_path, "--tau-max", value), 2, *needles)


@pytest.mark.parametrize("args, needles", [(("--population", "2"), ("population 2", "4 or more")),
                                          (("--generations", "0"), ("generations 0", "1 or more")),
                                          # issue 14.15: what the option means and its range, in words
                                          (("--intervals", "2"), ("--intervals 2", "equal time intervals",
                                                                  "N + 1 node points", "N = 3 or more")),
                                          (("--pc", "1.5"), ("0 .. 1",))])
def test_bad_ga_settings(tmp_path, no_planning, args, needles):
    error_line(plan(tmp_path, *args), 2, *needles)


# ---------------------------------------------------------------------------- planning failures
@pytest.fixture
def no_sync(monkeypatch):
    """Without the move's time-synchronised candidate (planning.sync, closed form, no TOPP-RA):
    every candidate then goes through the re-timing these tests break."""
    monkeypatch.setattr("gen2pac.planning.plan.synchronised", lambda *a, **k: None)


@pytest.mark.slow
def test_toppra_failure_is_a_planning_error_with_the_return_code(tmp_path, monkeypatch, no_sync):
    import toppra.algorithm as algo
    from toppra.algorithm.algorithm import ParameterizationReturnCode

    def failing(self, sd_start, sd_end, return_data=False):
        self._problem_data.return_code = ParameterizationReturnCode.FailUncontrollable
        return None, None, None

    monkeypatch.setattr(algo.TOPPRA, "compute_parameterization", failing)
    r = plan(tmp_path, *SMALL)
    error_line(r, 1, "TOPP-RA found no feasible timing", "return code FailUncontrollable",
               "Error: Instance is not controllable")
    assert not (tmp_path / "out").exists()


@pytest.mark.slow
def test_toppra_nan_velocities_are_a_planning_error(tmp_path, monkeypatch, no_sync):
    import numpy as np
    import toppra.algorithm as algo
    from toppra.algorithm.algorithm import ParameterizationReturnCode

    def nan_sd(self, sd_start, sd_end, return_data=False):
        self._problem_data.return_code = ParameterizationReturnCode.Ok
        n = len(self.problem_data.gridpoints)
        return np.zeros(n - 1), np.full(n, np.nan), None

    monkeypatch.setattr(algo.TOPPRA, "compute_parameterization", nan_sd)
    error_line(plan(tmp_path, *SMALL), 1, "TOPP-RA found no feasible timing", "return code Ok")


@pytest.mark.slow
def test_planning_error_from_the_retimer(tmp_path, monkeypatch, no_sync):
    def fail(*a, **k):
        raise PlanningError("the re-timed trajectory still exceeds a limit after 6 tightenings")

    monkeypatch.setattr("gen2pac.planning.plan.retime", fail)
    error_line(plan(tmp_path, *SMALL), 1, "still exceeds a limit")


@pytest.mark.slow
def test_the_synchronised_candidate_needs_no_toppra(tmp_path, monkeypatch):
    """A rest-to-rest move whose every path TOPP-RA fails on is still planned where the
    synchronised profile passes its own check (planning.sync): verified, and plan.json says so."""
    import json

    def fail(*a, **k):
        raise PlanningError("the re-timed trajectory still exceeds a limit after 6 tightenings")

    monkeypatch.setattr("gen2pac.planning.plan.retime", fail)
    monkeypatch.setattr("gen2pac.planning.retime.retime", fail)
    r = plan(tmp_path, *SMALL)
    assert r.exit_code == 0, r.output
    move = json.loads((tmp_path / "out" / "plan.json").read_text())["moves"][0]
    assert move["planner"]["start"] == "synchronised" and move["verification"]["passed"]
    assert move["retiming"]["profile"].startswith("time-synchronised")


# ---------------------------------------------------------------------------- the CLI's own handling
@pytest.mark.parametrize("args, needle", [(("--bogus",), "No such option"),
                                         (("--seed", "abc"), "'abc' is not a valid integer"),
                                         (("--points", "many"), "'many' is not a valid integer"),
                                         (("--method", "fast"), "'fast' is not one of"),
                                         ((), "Missing option '--out'")])
def test_click_usage_errors_exit_2_without_traceback(args, needle):
    r = invoke("plan", "--robot", "vs6556g", *args)
    assert r.exit_code == 2, r.output
    assert "Traceback" not in r.output
    assert needle in r.stderr and "Error:" in r.stderr


def test_debug_shows_the_traceback(tmp_path, no_planning):
    r = plan(tmp_path, "--debug", robot=("--robot", "nope"))
    assert r.exit_code == 2
    assert "Traceback" in r.stderr
    assert r.stderr.strip().splitlines()[-1].startswith("error: unknown robot 'nope'")


def test_multi_line_messages_are_printed_on_one_line(tmp_path, monkeypatch):
    def bad(**k):
        raise RobotModelError("first line\n  second line\n")

    monkeypatch.setattr("gen2pac.model.robot.load_robot", bad)
    line = error_line(plan(tmp_path), 2)
    assert line == "error: first line second line"


@pytest.mark.slow
def test_internal_error_is_one_line_exit_3(tmp_path, monkeypatch):
    def bug(*a, **k):
        raise ZeroDivisionError("division by zero")

    monkeypatch.setattr("gen2pac.planning.plan.retime", bug)
    line = error_line(plan(tmp_path, *SMALL), 3, "internal error (ZeroDivisionError: division by zero)", "--debug")
    assert line


@pytest.mark.parametrize("cls, code", [(UserError, 2), (RobotModelError, 2), (PlanningError, 1), (InfeasibleError, 1)])
def test_each_error_class_reaches_the_user_as_one_line_and_its_exit_code(tmp_path, monkeypatch, cls, code):
    """What the user sees of each class: raised where the planner runs, the CLI prints one error
    line and exits with the class's code (2 input, 1 planning), and writes nothing."""
    def raising(*a, **k):
        raise cls(f"a {cls.__name__} from the planner")

    monkeypatch.setattr("gen2pac.planning.timeopt.run_timeopt", raising)
    line = error_line(plan(tmp_path), code, f"a {cls.__name__} from the planner")
    assert line == f"error: a {cls.__name__} from the planner" and not (tmp_path / "out").exists()


@pytest.mark.parametrize("name", sorted(main.commands))
def test_every_command_accepts_debug(name):
    """The README: `--debug` shows the traceback, whatever the command."""
    assert "--debug" in [opt for p in main.commands[name].params for opt in p.opts], name


def test_targets_with_debug_lists_the_targets():
    r = invoke("targets", "--debug")
    assert r.exit_code == 0, r.output
    assert all(t in r.stdout for t in TARGETS)


# ---------------------------------------------------------------------------- binary files
PNG = b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR\x00\x00\x00\x10" + bytes(range(256)) * 4  # not UTF-8, NUL bytes


def test_binary_controller_params_is_one_line_naming_the_file(tmp_path, no_planning):
    bad = tmp_path / "controller.toml"
    bad.write_bytes(PNG)
    line = error_line(plan(tmp_path, "--controller-params", str(bad)), 2, "--controller-params", str(bad),
                      "not a text file", "TOML")
    assert "\\x" not in line and "internal error" not in line


def test_controller_params_not_utf8_is_one_line_naming_the_file(tmp_path, no_planning):
    bad = tmp_path / "controller.toml"
    bad.write_bytes("[controller]\n# réglé\n".encode("latin-1"))
    error_line(plan(tmp_path, "--controller-params", str(bad)), 2, "--controller-params", str(bad), "not UTF-8",
               "byte 0xe9", "TOML")


@pytest.mark.parametrize("data", [PNG, b"program,file,description,predicted_s,measured_s\nA,a.pac,x,1.0,\x001.2\n"])
def test_binary_times_csv_is_one_line_naming_the_file(tmp_path, data):
    bad = tmp_path / "times.csv"
    bad.write_bytes(data)
    line = error_line(invoke("calibrate", "--robot", "vs6556g", "--fit", str(bad)), 2, "--fit", str(bad),
                      "not a text file", "times.csv")
    assert "\\x" not in line


ELF = b"\x7fELF\x02\x01\x01" + b"\x00" * 9 + b"\x03\x00>\x00" + bytes(range(256)) * 2


@pytest.mark.parametrize("name, robot, language", [("MOTION.pac", "vs6556g", "DENSO"), ("cell.pcs", "vs6556g", "DENSO"),
                                                   ("pick.src", "kr6r900", "KRL"), ("Module1.mod", "irb120", "RAPID")])
@pytest.mark.parametrize("command", ["simulate", "import"])
def test_a_binary_program_is_named_not_echoed(tmp_path, no_planning, name, robot, language, command):
    prog = tmp_path / name
    prog.write_bytes(ELF)
    args = ["--out", str(tmp_path / "out")] if command == "import" else []
    line = error_line(invoke(command, str(prog), "--robot", robot, *args), 2, str(prog), "not a text file", language)
    assert "\\x" not in line and "ELF" not in line
