"""Issue 24 list item 6: the peak joint was named differently in the summary (plan.json's
rounded figures, the first joint in the dict on a tie) and in the program headers (the raw
figures, the larger one). One rule now (types.peak_index): the highest use as printed, the lowest
joint number on ties; both places read it."""

from __future__ import annotations

import re
from types import SimpleNamespace

import numpy as np

from gen2pac.cli.plan import summary_lines
from gen2pac.model.robot import load_robot
from gen2pac.output.planjson import combined_verification
from gen2pac.targets.program import limit_use
from gen2pac.types import Program, Verification, peak_index

# J2 and J3 both print as 100.0 % torque (J3 a hair higher), J1 and J3 both as 81.2 % speed
TORQUE = np.array([0.5, 0.999962, 1.000041, 0.3, 0.2, 0.1])
SPEED = np.array([0.81236, 0.6, 0.81238, 0.4, 0.3, 0.2])


def _plans():
    ver = Verification(TORQUE, SPEED, None, np.full(6, 10.0), 0.0, 100, 0.004, True)
    return [SimpleNamespace(trajectory=SimpleNamespace(verification=ver))]


def test_peak_index_is_the_highest_as_printed_and_the_lowest_joint_on_ties():
    assert peak_index(TORQUE) == 1 and peak_index(SPEED) == 0
    assert peak_index([0.2, 0.9731, 0.9739]) == 2  # 97.3 % against 97.4 %: no tie
    assert peak_index([0.3, 0.3]) == 0


def test_summary_and_program_header_name_the_same_peak_joint_on_a_tie():
    robot = load_robot("vs6556g")
    plans = _plans()
    plan_data = {"execution": {}, "verification": combined_verification(robot, plans),
                 "cycle": {"planned_s": 1.0, "moves": 1, "actions_s": 0.0, "motion_s": 1.0},
                 "limits_mode": {"mode": "physics", "text": "physics model alone"}}
    first = summary_lines(robot, plans, plan_data, "timeopt", "out", quiet=False)[0]
    m = re.search(r"peak torque ([\d.]+) % \((J\d)\), peak velocity ([\d.]+) % \((J\d)\)", first)
    assert m, first
    header = SimpleNamespace(limit_use=limit_use(robot, plans))  # what the templates' context reads
    tor, vel = Program.peak(header, "torque"), Program.peak(header, "velocity")
    assert (m.group(2), m.group(4)) == (tor.joint, vel.joint) == ("J2", "J1")
    assert m.group(1) == f"{100 * tor.torque:.1f}" == "100.0" and m.group(3) == f"{100 * vel.velocity:.1f}"
