"""The DENSO path program (issue 19, part 2): the plan as the thesis wrote it, beside the chosen
program, with its predicted time in README.txt, plan.json and times.csv, and left out with
--no-path-program. Most checks read the golden files (no planning); the ones that plan are slow."""

from __future__ import annotations

import csv
import io
from dataclasses import replace

import pytest

from golden_jobs import GOLDEN, job_plan

from gen2pac.errors import UserError
from gen2pac.execution.params import load_params
from gen2pac.model.robot import load_robot
from gen2pac.targets import TARGETS, check_name
from gen2pac.targets.denso import controller as denso
from gen2pac.targets.denso import path_name
from gen2pac.targets.denso.read import PacMove, PacWait, read_pac, read_pac_project

DEFAULT = GOLDEN / "vs6556g-default"
CELL = GOLDEN / "pickplace"


def _rc7(folder, main):
    files = {p.name: p.read_bytes() for p in (folder / "denso-rc7").glob("*.pac")}
    return read_pac_project(files, main)


def _times(folder) -> list[dict]:
    return list(csv.DictReader(io.StringIO((folder / "times.csv").read_text())))


def test_path_program_passes_every_planned_node_and_stops_at_the_goal():
    prog = _rc7(DEFAULT, "GAMOVE_PATH.pac")
    chosen = _rc7(DEFAULT, "GAMOVE.pac")
    nodes = sorted(prog.points)
    assert prog.name == "GAMOVE_PATH" and prog.points == chosen.points  # the same J-table (CALL GAMOVE_JT)
    keys = [m.key for m in prog.moves]
    assert keys[0] == chosen.moves[0].key == ("E", nodes[0], 20)  # the same exact move to the start
    assert keys[1:-1] == [("P", n, 100) for n in nodes[1:-1]]
    assert keys[-1] == ("E", nodes[-1], 100)
    rc8 = read_pac((DEFAULT / "denso-rc8" / "GAMOVE_PATH.pcs").read_bytes(), "GAMOVE_PATH.pcs")
    assert [m.key for m in rc8.moves] == keys and rc8.points == prog.points


def test_cell_path_program_stops_at_every_move_goal_and_keeps_the_actions_in_order():
    prog, chosen = _rc7(CELL, "PICKPLACE_PATH.pac"), _rc7(CELL, "PICKPLACE.pac")
    exact = [m.number for m in prog.moves if m.mode == "E"]
    assert exact == [m.number for m in chosen.moves if m.mode == "E"]  # every move's goal, exact
    assert len(prog.moves) == len(prog.points) > len(chosen.moves)  # the approach, then every node after the start

    def actions(p):
        return [(s.kind, s.io, s.state, s.ms) for s in p.statements if isinstance(s, PacWait)]

    def order(p):  # the actions and the exact stops, interleaved as the program runs them
        return [("E", s.number) if isinstance(s, PacMove) else (s.kind, s.io) for s in p.statements
                if not isinstance(s, PacMove) or s.mode == "E"]

    assert actions(prog) == actions(chosen) and len(actions(prog)) == 4
    assert order(prog) == order(chosen)


def test_plan_json_lists_the_path_program_beside_the_fastest_and_keeps_the_fastest_on_top():
    for job, main in (("vs6556g-default", "GAMOVE"), ("pickplace", "PICKPLACE")):
        ex = job_plan(job)["execution"]
        for target in ("denso-rc7", "denso-rc8"):
            e = ex[target]
            assert e["program"] == main and set(e["programs"]) == {main, main + "_PATH"}
            chosen, path = e["programs"][main], e["programs"][main + "_PATH"]
            assert (chosen["role"], path["role"]) == ("chosen", "thesis_form")
            assert e["predicted_s"] == chosen["predicted_s"] < path["predicted_s"]
            assert path["points"] == len(job_plan(job)["program"]["points"]) - 1
            assert path["repeat_run_predicted_s"] >= path["predicted_s"] - 1e-9
        assert set(ex["kuka-krc4"]["programs"]) == {main, main + "_S"}  # other families unchanged


def test_readme_and_times_csv_give_both_predicted_times():
    e = job_plan("vs6556g-default")["execution"]["denso-rc7"]["programs"]
    readme = (DEFAULT / "denso-rc7" / "README.txt").read_text()
    rows = _times(DEFAULT / "denso-rc7")
    assert [(r["program"], r["file"], r["measured_s"]) for r in rows] == [("GAMOVE", "GAMOVE.pac", ""),
                                                                          ("GAMOVE_PATH", "GAMOVE_PATH.pac", "")]
    for r in rows:
        p = e[r["program"]]
        assert float(r["predicted_s"]) == pytest.approx(p["repeat_run_predicted_s"], abs=5e-5)
        line = next(ln for ln in readme.splitlines() if ln.strip().startswith(r["program"] + " "))
        assert f"{p['predicted_s']:.3f}" in line and r["predicted_s"] in line
    assert "gen2pac calibrate --robot vs6556g --fit times.csv" in readme
    assert "ArmPlayerPlus" in readme and "GAMOVE_PATH.pac" in readme


def test_times_csv_predictions_are_what_the_fit_reads_from_the_files():
    """The emitter's repeat-run time (its own statements) equals the time calibrate's fit computes
    from the files as written: the two measured times are compared with the same model."""
    from gen2pac.workflow.fit import _program_timer

    robot = load_robot("vs6556g")
    params = load_params(robot)
    for job in (DEFAULT, CELL):
        for target in ("denso-rc7", "denso-rc8"):
            for k, row in enumerate(_times(job / target)):
                row = dict(row, path=str(job / target / row["file"]), line=k + 2)
                time, _prog, in_set = _program_timer(robot, target, row, {}, "times.csv")
                assert not in_set
                assert time(params) == pytest.approx(float(row["predicted_s"]), abs=5e-5), (job.name, target)


def test_the_path_program_name_stays_within_denso_limits():
    for target in ("denso-rc7", "denso-rc8"):
        tg = TARGETS[target]
        name = "A" * (tg.name_max - len("_PATH"))
        check_name(tg, name)
        assert len(path_name(name)) == tg.name_max
        with pytest.raises(UserError, match="59 characters"):
            check_name(tg, name + "A")
    assert path_name("GAMOVE") == "GAMOVE_PATH" and path_name("gamove").upper() != "GAMOVE_JT"


def test_the_path_program_is_predicted_on_the_same_model_as_the_chosen_one():
    robot = load_robot("vs6556g")
    params = load_params(robot)
    ex = job_plan("vs6556g-default")["execution"]["denso-rc7"]["programs"]
    for main in ("GAMOVE.pac", "GAMOVE_PATH.pac"):
        pred = denso.predict(_rc7(DEFAULT, main), robot, params)
        assert pred.cycle_s == pytest.approx(ex[main[:-4]]["predicted_s"], abs=1e-6)


@pytest.mark.slow
def test_no_path_program_leaves_it_out_and_changes_nothing_else():
    from gen2pac.job.options import shorthand_job
    from gen2pac.types import GASettings
    from gen2pac.workflow.plan import plan_job, render

    robot = load_robot("vs6556g")
    job = shorthand_job(robot, method="thesis", settings=GASettings(population=12, generations=6), seed=1,
                        targets=tuple(TARGETS))
    plans = plan_job(job)
    with_path, plan_with = render(job, plans)
    without, plan_without = render(replace(job, path_program=False), plans)
    gone = {k for k in with_path if "_PATH" in k}
    assert gone == {"denso-rc7/GAMOVE_PATH.pac", "denso-rc8/GAMOVE_PATH.pcs"}
    assert set(without) == set(with_path) - gone
    for k in without:
        if k.startswith(("kuka-", "abb-", "csv/")) or k in ("denso-rc7/GAMOVE.pac", "denso-rc8/GAMOVE.pcs",
                                                            "denso-rc7/GAMOVE_JT.pac", "trajectory.csv"):
            assert without[k] == with_path[k], k
    for target in ("denso-rc7", "denso-rc8"):
        readme = without[f"{target}/README.txt"].decode()
        assert [ln for ln in readme.splitlines() if "_PATH" in ln] == [
            f"  (--no-path-program: the plan in the thesis's form, GAMOVE_PATH.{'pac' if target == 'denso-rc7' else 'pcs'}, "
            "was left out.)"]
        assert b"_PATH" not in without[f"{target}/times.csv"]
        assert len(without[f"{target}/times.csv"].decode().splitlines()) == 2  # the header and GAMOVE
        assert set(plan_without["execution"][target]["programs"]) == {"GAMOVE"}
        assert plan_without["execution"][target]["predicted_s"] == plan_with["execution"][target]["predicted_s"]


def test_job_file_and_command_line_switch_it_off(tmp_path):
    from gen2pac.job.file import load_job
    from gen2pac.job.options import job_from_options

    src = (GOLDEN.parent / "jobs" / "pickplace.toml").read_text()
    assert "[program]" not in src
    p = tmp_path / "cell.toml"
    p.write_text(src + "\n[program]\npath_program = false\n")
    job, _ = load_job(p)
    assert job.path_program is False
    assert load_job(GOLDEN.parent / "jobs" / "pickplace.toml")[0].path_program is True
    p.write_text(src + "\n[program]\npath_program = 1\n")
    with pytest.raises(UserError, match=r"program\.path_program"):
        load_job(p)
    opts = {"job": None, "targets": (), "seed": 1, "name": "GAMOVE", "no_path_program": True}
    job, _ = job_from_options(opts, set())
    assert job.path_program is False
    assert job_from_options({**opts, "no_path_program": False}, set())[0].path_program is True


# ----------------------------------------------------------------------------- a cell whose nodes do not fit J10..J99
CELL_TOML = """robot = "vs6556g"
name = "MANY"
seed = 1
start = "a"
targets = ["denso-rc7", "denso-rc8", "kuka-krc4"]

[points]
a = { joints_deg = [0, 0, 90, 0, 90, 0] }
b = { joints_deg = [60, 20, 80, 0, 60, 0] }
c = { joints_deg = [-40, 10, 100, 0, 80, 30] }
d = { joints_deg = [20, 30, 70, 0, 70, 0] }

[[moves]]
to = "b"
via = ["d"]

[[moves]]
to = "c"

[[moves]]
to = "a"

[planner]
intervals = 30
"""


@pytest.fixture(scope="module")
def overflow(tmp_path_factory):
    """3 moves, 30 intervals a segment (the via point makes two of the first): 121 J-table rows from
    J10, past J99; the waypoints (a, d, b, c, a) fit."""
    from gen2pac.cli.plan import summary_lines
    from gen2pac.job.file import load_job
    from gen2pac.workflow.plan import plan_job, render

    path = tmp_path_factory.mktemp("overflow") / "cell.toml"
    path.write_text(CELL_TOML)
    job, _warnings = load_job(path)
    plans = plan_job(job, jobs=None)
    files, plan = render(job, plans)
    lines = summary_lines(job.robot, plans, plan, job.method, "out", quiet=False)
    return job, plans, files, plan, lines


def _flat(text: str) -> str:
    """The text as one line of words, comment marks at line starts dropped (PAC ', KRL ;)."""
    return " ".join(" ".join(ln.strip().lstrip("';").strip() for ln in text.splitlines()).split())


NOTE = "the 5 waypoints only: the 121 planned nodes do not fit J10..J99"


@pytest.mark.slow
def test_a_cell_whose_nodes_do_not_fit_says_the_j_table_holds_the_waypoints_only(overflow):
    """Issue 24 list item 2: the J-table kept the waypoints, and every file still said "every
    planned node with @P", and MANY_PATH was MANY itself."""
    _job, _plans, files, plan, lines = overflow
    assert plan["program"]["j_table"] == "waypoints" and len(plan["program"]["points"]) == 5
    assert plan["program"]["j_table_note"] == NOTE
    advice = ("with 22 intervals a segment or fewer (--intervals, job files: [planner] intervals) every planned node "
              "would fit")
    assert plan["program"]["j_table_advice"] == advice  # 4 segments of 22 intervals: 89 rows, J10..J98
    for target, ext in (("denso-rc7", ".pac"), ("denso-rc8", ".pcs")):
        assert f"{target}/MANY_PATH{ext}" not in files  # it would be the naive program, not the plan
        names = [r["program"] for r in csv.DictReader(io.StringIO(files[f"{target}/times.csv"].decode()))]
        assert names == ["MANY"]
        readme = _flat(files[f"{target}/README.txt"].decode())
        for claim in ("every planned node with @P", "every planned node of the J-table", "Every planned point is in"):
            assert claim not in readme, claim
        assert f"no MANY_PATH{ext} the J-table holds {NOTE}; the thesis's form through the start, via and goal " \
               "points alone would be the naive program, not the plan" in readme, readme
        assert f"The J-table holds {NOTE}; trajectory.csv holds the whole planned path; {advice}." in readme
        main = _flat(files[f"{target}/MANY{ext}"].decode("ascii"))
        assert f"The J-table holds {NOTE}; this program moves to" in main, main
        e = plan["execution"][target]
        assert set(e["programs"]) == {"MANY"} and "waypoints only" in e["not_written"]["MANY_PATH"]
    assert f"The .dat holds {NOTE};" in _flat(files["kuka-krc4/MANY.src"].decode("ascii"))
    assert "Waypoints of MANY" in files["denso-rc7/MANY_JT.pac"].decode("ascii")
    text = "\n".join(lines)
    assert "every planned node with @P" not in text, text
    assert f"  J-table: {NOTE}; trajectory.csv holds the whole planned path; {advice}" in lines, text
    assert sum(ln.startswith(f"  {t}: no MANY_PATH: the J-table holds {NOTE}") for ln in lines
               for t in ("denso-rc7", "denso-rc8")) == 2, text
    report = files["report.html"].decode()
    assert "every planned node with @P" not in report and f"holds {NOTE}" in report and "no MANY_PATH" in report
    assert advice in report


@pytest.mark.slow
def test_a_path_program_identical_to_the_chosen_one_is_not_written(overflow, monkeypatch):
    """With every node in the J-table (no J99 limit), a path program equal to the chosen program
    (here made so: the path candidate is the naive one, which each leg chose) is left out, saying so."""
    from gen2pac.targets.choice import EmitOptions, naive_candidate
    from gen2pac.targets.denso import emit
    from gen2pac.targets.program import build_program

    job, plans, _files, _plan, _lines = overflow
    program = build_program(job, plans)  # no controller limit: every node
    assert program.table == "nodes" and len(program.points) == 121
    options = EmitOptions(job.robot.physics_only(), load_params(job.robot), job.path_tolerance_deg)
    chosen, path = emit.choose(program, options)
    assert path.role == "thesis_form" and path.source.statements != chosen.source.statements
    assert all(c.candidate.naive for c in chosen.legs)  # the premise: each leg's pick is its naive program
    monkeypatch.setattr(emit, "path_candidate", lambda leg: replace(naive_candidate(leg), naive=False))
    (only,) = emit.choose(program, options)
    assert only.role == "chosen" and only.source.statements == chosen.source.statements
    assert only.not_written == (("MANY_PATH", "it would be identical to MANY, the program gen2pac chose"),)
