"""report.html says what it shows (issue 24 list item 6): a command-line move's points (no names)
as joint values instead of empty "from" / "to" cells, and the GA history's motion time labelled:
which run, before re-timing, without the penalty, and the planned duration beside it."""

from __future__ import annotations

import html
import re

import pytest

from gen2pac.job.options import shorthand_job
from gen2pac.model.robot import load_robot
from gen2pac.output.report import point_label
from gen2pac.types import GASettings
from gen2pac.workflow.plan import plan_job, render


@pytest.fixture(scope="module", params=["thesis", "timeopt"])
def page(request):
    job = shorthand_job(load_robot("planar3"), method=request.param, seed=1,
                        settings=GASettings(intervals=6, population=8, generations=8))
    files, plan = render(job, plan_job(job))
    return request.param, html.unescape(files["report.html"].decode("utf-8")), plan


def test_point_label_names_a_point_or_gives_its_joint_values():
    assert point_label("pick", [1.0, 2.0]) == "pick"
    assert point_label(None, [-90.0, 90.0, 0.0]) == "(-90, 90, 0) deg"
    assert point_label("", [12.3456, -0.0001]) == "(12.35, 0) deg"


def test_a_command_line_move_shows_its_start_and_goal(page):
    _method, text, plan = page
    mv = plan["moves"][0]
    assert mv["from"] is None and mv["to"] is None  # a command-line move: no names
    start, goal = point_label(None, mv["start_deg"]), point_label(None, mv["goal_deg"])
    assert f"<td>1</td><td>{start}</td><td>{goal}</td>" in text, text[:3000]
    assert f"<h2>Move 1: {start} \u2192 {goal}</h2>" in text
    assert "<td></td><td></td>" not in text.split("<h2>Move 1")[0].split("<th>move</th>")[1]
    assert "1: start -&gt; goal" in text or "1: start -> goal" in text  # the cycle bar's label


def test_the_ga_motion_time_says_what_it_plots_beside_the_planned_time(page):
    method, text, plan = page
    mv = plan["moves"][0]
    planned, last = mv["duration_s"], mv["history"][-1]
    cap = re.search(r"<p class=\"small\">(Per generation, the fittest individual of [^<]*)</p>", text)
    assert cap, text
    cap = cap.group(1)
    assert "fitness 1 / (t_F + penalty)" in cap and "before any re-timing, the penalty not included" in cap
    assert f"t_F {last['t_f_s']:.3f} s, penalty {last['penalty']:.3g}" in cap
    assert f"The planned {planned:.3f} s (dashed line)" in cap
    assert ("the thesis's GA" in cap) == (method == "thesis") and ("NLP" in cap) == (method == "timeopt")
    assert "GA motion time t_F of the fittest, before re-timing (Fig. 18)" in text
    assert f">planned {planned:.3f} s</text>" in text  # the dashed line on the t_F plot


def test_a_ga_run_per_segment_is_summed_and_drawn_per_segment():
    from gen2pac.output.report import ga_caption

    hist = [{"generation": g, "t_f_s": 0.5 + 0.1 * s, "penalty": 0.0, "segment": s} for s in (0, 1) for g in (1, 2)]
    cap = ga_caption("thesis", hist, 1.25)
    assert "t_F 1.100 s, penalty 0 (summed over its 2 segments, one GA run each)" in cap
    assert "(dashed line)" not in cap and "the curves are per segment" in cap
    one = ga_caption("thesis", [h for h in hist if h["segment"] == 0], 1.25)
    assert "t_F 0.500 s" in one and "The planned 1.250 s (dashed line)" in one
