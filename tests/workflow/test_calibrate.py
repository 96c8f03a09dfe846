"""Calibration: the set of programs, and the fit that recovers known controller parameters from
times with 1 % noise (the issue's criterion: within 3 %)."""

from __future__ import annotations

import csv
import io
from dataclasses import replace

import numpy as np
import pytest
from click.testing import CliRunner

from gen2pac.workflow.calibrate import calibration_set, read_back, render_program
from gen2pac.workflow.calibrate import predict as cal_predict
from gen2pac.workflow.fit import fit
from gen2pac.cli import main
from gen2pac.execution.params import load_params
from gen2pac.model.robot import load_robot


@pytest.fixture(scope="module")
def vs():
    return load_robot("vs6556g")


def truth(robot):
    """Known parameters, away from the robot's own (what the fit starts from)."""
    base = load_params(robot)
    acc = base.accel * np.array([0.7, 1.3, 0.9, 1.2, 0.8, 1.1])
    return replace(base, accel=acc, decel=acc * 0.75, settle_s=0.08)


def measured_times(robot, target, params, noise, seed=3):
    rng = np.random.default_rng(seed)
    rows = []
    for prog in calibration_set(robot):
        files = render_program(target, prog, robot)
        t = cal_predict(target, read_back(target, files, prog.name), robot, params)
        rows.append({"program": prog.name, "file": f"{target}/{prog.name}", "measured_s": t * (1 + noise * rng.standard_normal()),
                     "line": len(rows) + 2})
    return rows


@pytest.mark.slow
@pytest.mark.parametrize("target", ["denso-rc7", "denso-rc8"])
def test_fit_recovers_known_parameters_from_noisy_times(vs, target):
    true = truth(vs)
    rows = measured_times(vs, target, true, noise=0.01)
    res = fit(vs, target, rows, load_params(vs))
    assert res.chains_measured
    np.testing.assert_allclose(res.params.accel, true.accel, rtol=0.03)
    np.testing.assert_allclose(res.params.decel, true.decel, rtol=0.03)
    assert res.params.settle_s == pytest.approx(true.settle_s, rel=0.03)
    assert 0.003 < res.rms < 0.02  # the residuals are the noise, not zero and not more
    assert res.params.estimated is False


@pytest.mark.slow
def test_fit_without_noise_is_exact_and_a_wrong_start_is_not_kept(vs):
    true = truth(vs)
    rows = measured_times(vs, "denso-rc8", true, noise=0.0)
    start = load_params(vs)
    res = fit(vs, "denso-rc8", rows, start)
    np.testing.assert_allclose(res.params.accel, true.accel, rtol=1e-4)
    assert res.rms < 1e-6
    assert not np.allclose(start.accel, true.accel, rtol=0.05)


def test_calibration_set_shape(vs):
    progs = calibration_set(vs)
    exact = [p for p in progs if "CHAIN" not in p.name and "_REV" not in p.name]
    rev = [p for p in progs if "_REV" in p.name]
    assert len(exact) == 6 * 3 * 3 and len(rev) == 6 * 3 * 2 and len(progs) == len(exact) + len(rev) + 4
    assert progs[:len(exact)] == exact  # exact moves first: enough for the accelerations
    for p in progs:  # a round trip: it ends where it starts, so every run after the first is the same
        assert p.motions[0].point == 0 and p.motions[-1].point == 0
        assert all(p.motions[k].point != p.motions[k + 1].point for k in range(len(p.motions) - 1))
        lo, hi = vs.controller_range_deg()
        for pt in p.points:
            assert np.all(np.array(pt) >= lo) and np.all(np.array(pt) <= hi)


@pytest.mark.slow
def test_cli_writes_the_set_and_fits_it(vs, tmp_path):
    out = tmp_path / "cal"
    r = CliRunner().invoke(main, ["calibrate", "--robot", "vs6556g", "--out", str(out)])
    assert r.exit_code == 0, r.output
    rows = list(csv.DictReader(io.StringIO((out / "times.csv").read_text())))
    assert len(rows) == 94 and all(row["measured_s"] == "" for row in rows)
    assert (out / rows[0]["file"]).is_file() and "measured_s" in (out / "README.txt").read_text()
    true = truth(vs)
    meas = {m["program"]: m["measured_s"] for m in measured_times(vs, "denso-rc7", true, noise=0.005)}
    text = io.StringIO()
    w = csv.DictWriter(text, fieldnames=list(rows[0]), lineterminator="\n")
    w.writeheader()
    for row in rows:
        w.writerow({**row, "measured_s": f"{meas[row['program']]:.4f}"})
    (out / "times.csv").write_text(text.getvalue())
    r = CliRunner().invoke(main, ["calibrate", "--robot", "vs6556g", "--fit", str(out / "times.csv")])
    assert r.exit_code == 0, r.output
    assert "rms residual" in r.output and (out / "controller.toml").is_file()
    from gen2pac.execution.params import load_params as lp

    fitted = lp(vs, out / "controller.toml")
    np.testing.assert_allclose(fitted.accel, true.accel, rtol=0.03)
    assert fitted.estimated is False and "fitted" in fitted.provenance["settle_s"]
    r = CliRunner().invoke(main, ["calibrate", "--robot", "vs6556g", "--fit", str(out / "times.csv")])
    assert r.exit_code == 2 and "exists; add --force" in r.stderr


def test_fit_errors_name_the_file_and_line(vs, tmp_path):
    p = tmp_path / "times.csv"
    p.write_text("program,file,description,predicted_s,measured_s\nCAL_J1_5_100,denso-rc7/x.pac,d,0.3,fast\n")
    r = CliRunner().invoke(main, ["calibrate", "--robot", "vs6556g", "--fit", str(p)])
    assert r.exit_code == 2 and f"{p}:2: measured_s 'fast' is not a number" in r.stderr
    p.write_text("program,file,description,predicted_s,measured_s\nCAL_J1_5_100,denso-rc7/x.pac,d,0.3,\n")
    r = CliRunner().invoke(main, ["calibrate", "--robot", "vs6556g", "--fit", str(p)])
    assert r.exit_code == 2 and "no measured_s filled in" in r.stderr


# ----------------------------------------------------------------------------- fits that cannot determine everything
def _rows(vs, names):
    by = {r["program"]: r for r in measured_times(vs, "denso-rc7", truth(vs), noise=0.0)}
    return [by[n] for n in names]


def test_a_fit_keeps_the_prior_figures_of_axes_no_measured_program_moves(vs, tmp_path):
    """Issue 20 item 1: 7 of 94 programs timed, none on J3 or J5. The fit used to write 0.0 for
    J3 and J5 (a file plan and simulate refuse); their prior figures must stay, and the file must
    load."""
    start = load_params(vs)
    rows = _rows(vs, ["CAL_J1_5_100", "CAL_J1_45_100", "CAL_J2_45_100", "CAL_J4_15_100", "CAL_J6_45_50",
                      "CAL_J1_REV15_100", "CAL_J1_CHAIN3_100"])
    res = fit(vs, "denso-rc7", rows, start, where="few.csv")
    for j in (2, 4):  # J3, J5: exactly as before
        assert res.params.accel[j] == start.accel[j] and res.params.decel[j] == start.decel[j]
    assert np.all(np.isfinite(res.params.accel)) and np.all(res.params.accel > 0)
    true = truth(vs)
    np.testing.assert_allclose(res.params.accel[[0, 1, 3, 5]], true.accel[[0, 1, 3, 5]], rtol=1e-3)
    prov = res.params.provenance["ptp_accel_deg_s2"]
    assert "fitted" in prov and "J1, J2, J4, J6" in prov and "J3, J5 kept" in prov, prov
    assert "J3, J5 kept" in res.params.provenance["ptp_decel_deg_s2"]
    assert res.params.estimated is True  # J3 and J5 are still the robot.toml estimates
    from gen2pac.workflow.fit import params_toml

    path = tmp_path / "few.toml"
    path.write_bytes(params_toml(res, vs))
    loaded = load_params(vs, path)  # the schema accepts what the fit wrote
    np.testing.assert_allclose(loaded.accel[[2, 4]], start.accel[[2, 4]], rtol=1e-3)


def test_a_fit_on_two_axes_leaves_the_other_four_as_they_were(vs):
    """Issue 20 item 1: with only the J1 and J2 rows timed the fit wrote J3 = 6.5e76 deg/s^2."""
    start = load_params(vs)
    names = [p.name for p in calibration_set(vs) if p.name.startswith(("CAL_J1_", "CAL_J2_")) and "CHAIN" not in p.name]
    res = fit(vs, "denso-rc7", _rows(vs, names), start)
    np.testing.assert_array_equal(res.params.accel[2:], start.accel[2:])
    np.testing.assert_array_equal(res.params.decel[2:], start.decel[2:])
    np.testing.assert_allclose(res.params.accel[:2], truth(vs).accel[:2], rtol=1e-3)


def test_an_under_determined_fit_is_refused_naming_what_is_missing(vs):
    """One time cannot give J1's acceleration and the settling time both."""
    from gen2pac.errors import UserError

    with pytest.raises(UserError) as exc:
        fit(vs, "denso-rc7", _rows(vs, ["CAL_J1_45_100"]), load_params(vs), where="one.csv")
    msg = str(exc.value)
    assert msg.startswith("one.csv:") and "J1" in msg and "settle_s" in msg and "measure" in msg, msg


def test_cli_fit_of_a_few_rows_writes_a_file_plan_and_simulate_accept(vs, tmp_path):
    """Issue 20 item 1, as the user met it: --params-out few.toml, then --controller-params few.toml."""
    rows = _rows(vs, ["CAL_J1_5_100", "CAL_J1_45_100", "CAL_J2_45_100", "CAL_J4_15_100", "CAL_J6_45_50",
                      "CAL_J1_REV15_100", "CAL_J1_CHAIN3_100"])
    p = tmp_path / "times.csv"
    p.write_text("program,file,description,predicted_s,measured_s\n"
                 + "".join(f"{r['program']},denso-rc7/{r['program']}.pac,,,{r['measured_s']:.5f}\n" for r in rows))
    r = CliRunner().invoke(main, ["calibrate", "--robot", "vs6556g", "--fit", str(p), "--params-out",
                                  str(tmp_path / "few.toml")])
    assert r.exit_code == 0, r.output
    assert "kept: J3, J5" in r.output
    text = (tmp_path / "few.toml").read_text()
    assert " 0.0," not in text and "[0.0" not in text, text
    from gen2pac.execution.params import load_params as lp

    np.testing.assert_allclose(lp(vs, tmp_path / "few.toml").accel[[2, 4]], load_params(vs).accel[[2, 4]], rtol=1e-3)


# ----------------------------------------------------------------------------- variable numbers (issue 20 item 5)
def _assigned(text: str) -> set[int]:
    import re

    return {int(n) for n in re.findall(r"^\s*J\[?(\d+)\]?\s*=", text, re.M)}


@pytest.mark.parametrize("target", ["denso-rc7", "denso-rc8"])
def test_calibration_programs_leave_low_j_variables_alone(vs, target):
    """Issue 20 item 5: the set assigned J1..J11, where users keep taught points."""
    from gen2pac.execution.params import load_params as lp
    from gen2pac.workflow.calibrate import CAL_START_INDEX, calibration_files

    files = calibration_files(vs, target, lp(vs))
    used = set().union(*(_assigned(v.decode("ascii")) for k, v in files.items() if k.startswith(target + "/")))
    assert used and min(used) == CAL_START_INDEX >= 50 and max(used) <= 99, sorted(used)
    readme = files["README.txt"].decode("ascii")
    assert f"J{CAL_START_INDEX}..J{max(used)}" in readme and "--start-index" in readme


def test_calibrate_start_index_option_and_its_limit(vs, tmp_path):
    r = CliRunner().invoke(main, ["calibrate", "--robot", "vs6556g", "--out", str(tmp_path / "c"), "--start-index", "40"])
    assert r.exit_code == 0, r.output
    used = _assigned((tmp_path / "c" / "denso-rc7" / "CAL_J1_CHAIN11_100.pac").read_text())
    assert used == set(range(40, 51))
    r = CliRunner().invoke(main, ["calibrate", "--robot", "vs6556g", "--out", str(tmp_path / "d"), "--start-index", "95"])
    assert r.exit_code == 2 and "--start-index 95" in r.stderr and "J99" in r.stderr and "<= 89" in r.stderr, r.output


# ----------------------------------------------------------------------------- per family (issue 20 item 6)
DRIVER = {"denso-rc7": "CAL_RUN.pac", "denso-rc8": "CAL_RUN.pcs", "kuka-krc4": "CAL_RUN.src", "abb-irc5": "CAL_RUN.mod"}
TIMER = {"denso-rc7": ("TIMER",), "denso-rc8": ("Timer",), "kuka-krc4": ("$TIMER[1]", "$TIMER_STOP[1]"),
         "abb-irc5": ("ClkReset", "ClkStart", "ClkStop", "ClkRead")}


@pytest.fixture(scope="module")
def sets():
    from gen2pac.model.robot import load_robot as lr
    from gen2pac.workflow.calibrate import calibration_files

    vs_, kr, irb = lr("vs6556g"), lr("kr6r900"), lr("irb120")
    robots = {"denso-rc7": vs_, "denso-rc8": vs_, "kuka-krc4": kr, "abb-irc5": irb}
    return {t: (r, calibration_files(r, t, load_params(r))) for t, r in robots.items()}


@pytest.mark.parametrize("target", list(DRIVER))
def test_the_driver_runs_every_program_twice_and_prints_fit_readable_lines(sets, target, tmp_path):
    """Issue 20 item 6: one driver per family runs the set, times each second run with the
    controller's own timer and prints it as a times.csv line that --fit reads."""
    import re

    from gen2pac.workflow.fit import read_times

    robot, files = sets[target]
    driver = files[f"{target}/{DRIVER[target]}"].decode("ascii")
    rows = list(csv.DictReader(io.StringIO(files["times.csv"].decode("ascii"))))
    assert len(rows) == 94 and not any(r["program"] == "CAL_RUN" for r in rows)
    for needle in TIMER[target]:
        assert needle in driver, needle
    code = [ln for ln in driver.splitlines() if not ln.strip().startswith(("'", ";", "!"))]
    for row in rows:  # called twice: once to its start point, once timed
        calls = [ln for ln in code if re.search(rf"\b{row['program']}(_RUN)?\b", ln) and '"' not in ln]
        assert len(calls) >= 2, (row["program"], calls)
    printed = re.findall(r'"((?:program,file|CAL_)[^"]*,[^"]*)"', driver)
    assert printed[0] == "program,file,description,predicted_s,measured_s"
    lines = [printed[0]] + [p.removesuffix("%f") + "0.5" for p in printed[1:]]
    (tmp_path / "measured.csv").write_text("\n".join(lines) + "\n")
    got = read_times(tmp_path / "measured.csv")
    assert [g["program"] for g in got] == [r["program"] for r in rows]
    assert {g["file"] for g in got} == {r["file"] for r in rows}


@pytest.mark.parametrize("target", list(DRIVER))
def test_readme_is_written_for_the_family(sets, target):
    robot, files = sets[target]
    readme = files["README.txt"].decode("ascii")
    assert DRIVER[target].split(".")[0] in readme and "not confirmed" in readme
    assert ("RobotStudio" in readme) == (target == "abb-irc5")
    assert ("WINCAPS" in readme) == target.startswith("denso")
    assert ("KRC:" in readme or "WorkVisual" in readme) == (target == "kuka-krc4")
    for needle in TIMER[target][:1]:
        assert needle in readme
    assert all(len(ln) <= 100 for ln in readme.splitlines()), max(readme.splitlines(), key=len)


def test_the_abb_driver_and_modules_pass_rapidchecker(sets, tmp_path):
    from program_checks import run_rapidchecker

    _robot, files = sets["abb-irc5"]
    for i, name in enumerate(["CAL_RUN.mod", "CAL_rax_1_5_100.mod", "CAL_rax_1_CHAIN11_50.mod"]):
        res = run_rapidchecker(tmp_path / str(i), files[f"abb-irc5/{name}"].decode("ascii"), name)
        assert res.returncode == 0, res.stdout + res.stderr
# ----------------------------------------------------------------------------- a plan's two programs
def _plan_folder(tmp_path, target="denso-rc7"):
    """A copy of the default job's golden DENSO folder: GAMOVE, GAMOVE_PATH and their times.csv."""
    import shutil

    from golden_jobs import GOLDEN

    dest = tmp_path / "project" / target
    shutil.copytree(GOLDEN / "vs6556g-default" / target, dest)
    return dest


def _measure(robot, target, folder, params, rel=""):
    """times.csv's rows of ``folder`` with the times ``params`` predict for a repeat run."""
    from gen2pac.workflow.fit import _program_timer

    rows = list(csv.DictReader(io.StringIO((folder / "times.csv").read_text())))
    for k, row in enumerate(rows):
        time, _prog, _in = _program_timer(robot, target, dict(row, path=str(folder / row["file"]), line=k + 2), {},
                                          "times.csv")
        row["measured_s"] = f"{time(params):.6f}"
        row["file"] = rel + row["file"]
    return rows


def _write(path, rows):
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=["program", "file", "description", "predicted_s", "measured_s"],
                       lineterminator="\n")
    w.writeheader()
    w.writerows(rows)
    path.write_text(buf.getvalue())


def test_fit_of_the_plan_programs_alone_finds_one_factor_and_the_deceleration_ratio(vs, tmp_path):
    """The README's two measured times (the chosen program and the path program) fitted: one factor
    on every axis' acceleration and the deceleration ratio; the settling time kept."""
    start = load_params(vs)
    true = replace(start, accel=start.accel * 1.25, decel=start.accel * 1.25 * 0.8)
    for target in ("denso-rc7", "denso-rc8"):
        folder = _plan_folder(tmp_path / target, target)
        _write(folder / "times.csv", _measure(vs, target, folder, true))
        r = CliRunner().invoke(main, ["calibrate", "--robot", "vs6556g", "--fit", str(folder / "times.csv")])
        assert r.exit_code == 0, r.output
        assert "one factor on every axis' acceleration and the deceleration ratio fitted to 2 times" in r.output
        assert "GAMOVE_PATH" in r.output
        from gen2pac.execution.params import load_params as lp

        fitted = lp(vs, folder / "controller.toml")
        np.testing.assert_allclose(fitted.accel, true.accel, rtol=2e-3)  # the file holds 0.1 deg/s^2
        np.testing.assert_allclose(fitted.decel, true.decel, rtol=2e-3)
        assert fitted.settle_s == pytest.approx(start.settle_s)
        assert "kept" in fitted.provenance["settle_s"] and "one factor" in fitted.provenance["ptp_accel_deg_s2"]


def test_fit_of_the_chosen_program_alone_cannot_tell_deceleration_apart(vs, tmp_path):
    start = load_params(vs)
    folder = _plan_folder(tmp_path)
    rows = _measure(vs, "denso-rc7", folder, replace(start, accel=start.accel * 0.9, decel=start.decel * 0.9))[:1]
    res = fit(vs, "denso-rc7", [dict(rows[0], measured_s=float(rows[0]["measured_s"]), line=2,
                                     path=str(folder / "GAMOVE.pac"))], start)
    assert res.mode == "one factor" and not res.chains_measured
    np.testing.assert_allclose(res.params.accel, start.accel * 0.9, rtol=1e-6)
    np.testing.assert_allclose(res.params.decel / res.params.accel, start.decel / start.accel)


@pytest.mark.slow
def test_fit_takes_the_plan_programs_beside_the_calibration_set(vs, tmp_path):
    """The README's test of the pass-motion model: the two rows appended to cal/times.csv, their
    files given from cal/; with the model true, their residuals vanish with the others'."""
    true = truth(vs)
    folder = _plan_folder(tmp_path)
    cal = tmp_path / "cal"
    cal.mkdir()
    rows = [{"program": m["program"], "file": m["file"] + ".pac", "description": "", "predicted_s": "",
             "measured_s": f"{m['measured_s']:.6f}"} for m in measured_times(vs, "denso-rc7", true, 0.0)]
    rows += _measure(vs, "denso-rc7", folder, true, rel="../project/denso-rc7/")
    _write(cal / "times.csv", rows)
    from gen2pac.workflow.fit import read_times, row_target

    measured = read_times(cal / "times.csv")
    assert {row_target(r) for r in measured} == {"denso-rc7"}
    res = fit(vs, "denso-rc7", measured, load_params(vs), where=str(cal / "times.csv"))
    assert res.mode == "per axis" and res.chains_measured
    by = {r["program"]: r for r in res.rows}
    assert abs(by["GAMOVE_PATH"]["residual"]) < 1e-5 and abs(by["GAMOVE"]["residual"]) < 1e-5
    np.testing.assert_allclose(res.params.accel, true.accel, rtol=1e-4)


def test_a_row_outside_the_set_needs_its_program_file(vs, tmp_path):
    p = tmp_path / "times.csv"
    p.write_text("program,file,description,predicted_s,measured_s\nMYPROG,denso-rc7/MYPROG.pac,d,1.0,1.2\n")
    r = CliRunner().invoke(main, ["calibrate", "--robot", "vs6556g", "--fit", str(p)])
    assert r.exit_code == 2, r.output
    assert f"{p}:2: program 'MYPROG' is not in vs6556g's calibration set" in r.stderr
    assert "'denso-rc7/MYPROG.pac' is not there" in r.stderr and len(r.stderr.strip().splitlines()) == 1
    folder = _plan_folder(tmp_path)
    p.write_text("program,file,description,predicted_s,measured_s\nGAMOVE,project/denso-rc7/GAMOVE.pac,d,1,1.2\n")
    r = CliRunner().invoke(main, ["calibrate", "--robot", "vs6556g", "--target", "kuka-krc4", "--fit", str(p)])
    assert r.exit_code == 2 and "is not a kuka-krc4 program" in r.stderr, r.output
    assert (folder / "GAMOVE.pac").is_file()
    # 1.2 s: faster than the move back to the start alone can be; not a silent absurd fit
    r = CliRunner().invoke(main, ["calibrate", "--robot", "vs6556g", "--fit", str(p)])
    assert r.exit_code == 2 and "cannot be matched: one factor on every axis' acceleration ran to its limit" in r.stderr
    assert not (tmp_path / "controller.toml").exists()


# ----------------------------------------------------------------------------- fits that do not describe the times
def _j1_j2_rows(vs, scale=lambda row: 1.0):
    return [dict(r, measured_s=r["measured_s"] * scale(r)) for r in measured_times(vs, "denso-rc7", truth(vs), 0.0)
            if r["program"].startswith(("CAL_J1_", "CAL_J2_"))]


def _times_csv(path, rows):
    path.write_text("program,file,description,predicted_s,measured_s\n"
                    + "".join(f"{r['program']},denso-rc7/{r['program']}.pac,,,{r['measured_s']:.5f}\n" for r in rows))


def test_a_fit_that_misses_the_measured_times_is_refused_naming_the_worst_rows(vs, tmp_path):
    """Issue 24 list item 3: a fit left 38.8 % rms and was written as measured (estimated =
    false). Here 30 % noise on the J1 / J2 rows: the fit's best misses them by 27 % rms."""
    rng = np.random.default_rng(5)
    rows = _j1_j2_rows(vs, lambda _r: 1.0 + 0.3 * rng.standard_normal())
    _times_csv(tmp_path / "times.csv", rows)
    r = CliRunner().invoke(main, ["calibrate", "--robot", "vs6556g", "--fit", str(tmp_path / "times.csv")])
    assert r.exit_code == 2, r.output
    msg = r.stderr.strip()
    assert len(msg.splitlines()) == 1 and msg.startswith(f"error: {tmp_path / 'times.csv'}: "), msg
    assert "27.0 % rms" in msg and "within 5 % rms and 10 % on every row" in msg, msg
    # the worst row, as measured and as the fitted model predicts it
    assert "CAL_J2_5_100 measured 0.6450 s, predicted 0.2961 s, -54.1 %" in msg, msg
    assert "nothing written" in msg and not (tmp_path / "controller.toml").exists()


def test_one_row_far_off_is_refused_even_when_the_rms_is_small(vs):
    from gen2pac.errors import UserError

    rows = _j1_j2_rows(vs, lambda r: 1.3 if r["program"] == "CAL_J1_45_100" else 1.0)
    with pytest.raises(UserError) as exc:
        fit(vs, "denso-rc7", rows, load_params(vs), where="t.csv")
    msg = str(exc.value)
    assert "CAL_J1_45_100 measured" in msg and "worst rows" in msg, msg
    rms = float(msg.split(" % rms")[0].rsplit(" ", 1)[1])
    assert rms < 5.0, msg  # the rms alone would have passed


def test_a_fit_to_implausible_accelerations_is_refused_naming_them(vs, tmp_path):
    """Issue 24 list item 3 wrote J2 126.5 deg/s^2. Times of a controller whose J2 ramps at 150 /
    120 deg/s^2 (1.6 s / 2 s to its 240 deg/s, no industrial arm's ramp): the model matches them
    (one deceleration ratio for both: within 3 %), and the fit is refused for its figures, J2's named, J1's not."""
    slow = truth(vs)
    acc, dec = slow.accel.copy(), slow.decel.copy()
    acc[1], dec[1] = np.radians(150.0), np.radians(120.0)
    slow = replace(slow, accel=acc, decel=dec)
    rows = [r for r in measured_times(vs, "denso-rc7", slow, 0.0) if r["program"].startswith(("CAL_J1_", "CAL_J2_"))]
    _times_csv(tmp_path / "times.csv", rows)
    r = CliRunner().invoke(main, ["calibrate", "--robot", "vs6556g", "--fit", str(tmp_path / "times.csv")])
    assert r.exit_code == 2, r.output
    msg = r.stderr.strip()
    assert len(msg.splitlines()) == 1 and "implausible" in msg and "rms" not in msg, msg
    import re

    got = {m[0]: (float(m[1]), float(m[2])) for m in
           re.findall(r"J2's (\w+) ([\d.]+) deg/s\^2 \(it would take ([\d.]+) s to reach its 240 deg/s", msg)}
    assert set(got) == {"acceleration", "deceleration"}, msg  # one deceleration ratio for J1 and J2: not exact
    assert got["acceleration"][0] == pytest.approx(150.0, rel=0.03) and got["acceleration"][1] > 1.5, msg
    assert got["deceleration"][0] == pytest.approx(120.0, rel=0.03) and got["deceleration"][1] > 1.9, msg
    assert "at least 240, within 1 s" in msg and "J1's" not in msg, msg
    assert not (tmp_path / "controller.toml").exists()


def test_an_acceleration_beyond_the_physics_models_reach_is_named(vs):
    from gen2pac.errors import UserError
    from gen2pac.execution.params import torque_reach
    from gen2pac.workflow.fit import REACH_FACTOR, check_plausible

    reach = torque_reach(vs)
    assert np.all(reach > load_params(vs).accel)  # the shipped figures are within it
    start = load_params(vs)
    acc = start.accel.copy()
    acc[0] = 1.1 * REACH_FACTOR * reach[0]
    with pytest.raises(UserError) as exc:
        check_plausible(vs, replace(start, accel=acc), range(vs.dof), "t.csv")
    msg = str(exc.value)
    assert "J1's acceleration" in msg and f"{np.degrees(reach[0]):.0f} deg/s^2 its torque limit" in msg, msg
    assert "J1's deceleration" not in msg and "J2" not in msg
    check_plausible(vs, start, range(vs.dof), "t.csv")  # the robot's own figures pass
