"""``gen2pac calibrate``: write a calibration set, or fit controller parameters to measured times."""

from __future__ import annotations

import math

import click

from gen2pac.cli.common import handle_errors, write_out


@click.command()
@click.option("--robot", "robot_name", metavar="NAME", help="Shipped robot.")
@click.option("--urdf", type=click.Path(dir_okay=False), metavar="FILE", help="Your own robot's URDF.")
@click.option("--target", "target", metavar="NAME", help="Controller language (default: the robot's controller): "
              "denso-rc7, denso-rc8, kuka-krc4 or abb-irc5.")
@click.option("--out", "out", type=click.Path(), metavar="DIR", help="Write the calibration set into DIR.")
@click.option("--fit", "fit_csv", type=click.Path(dir_okay=False), metavar="TIMES_CSV",
              help="Fit the controller parameters to the measured times in TIMES_CSV (the set's times.csv); "
                   "refused, nothing written, above 5 % rms residual, a row above 10 % or an implausible figure.")
@click.option("--params-out", "params_out", type=click.Path(dir_okay=False), metavar="FILE",
              help="With --fit: where to write the fitted parameters (default: controller.toml beside TIMES_CSV).")
@click.option("--controller-params", "controller_params", type=click.Path(dir_okay=False), metavar="FILE",
              help="Start from these parameters instead of the robot's own.")
@click.option("--start-index", "start_index", type=int, default=None, metavar="N",
              help="With --out: number the programs' points from N (DENSO J variables JN.., default 80: clear "
                   "of taught points and of plan's J10..).")
@click.option("--force", is_flag=True, help="Replace an existing --out folder / --params-out file that gen2pac wrote.")
@click.option("--debug", is_flag=True, help="Show tracebacks.")
@handle_errors
def calibrate(robot_name, urdf, target, out, fit_csv, params_out, controller_params, start_index, force, debug):
    """Measure the controller: write programs to time (--out DIR), then fit the virtual controller's
    parameters to the measured times (--fit times.csv).

    \b
    Example:
      gen2pac calibrate --robot vs6556g --out cal/        # then measure, fill in cal/times.csv
      gen2pac calibrate --robot vs6556g --fit cal/times.csv
      gen2pac plan --robot vs6556g --out project/ --controller-params cal/controller.toml
    """
    from pathlib import Path

    from gen2pac.workflow.calibrate import CAL_START_INDEX, DRIVER_NAME, FAMILIES, calibration_files
    from gen2pac.workflow.fit import fit, params_toml, read_times, row_target
    from gen2pac.execution.params import load_params
    from gen2pac.errors import UserError
    from gen2pac.output.folder import check_destination
    from gen2pac.model.robot import load_robot

    if (out is None) == (fit_csv is None):
        raise UserError("give either --out DIR (write the calibration set) or --fit TIMES_CSV (fit measured times)")
    robot = load_robot(name=robot_name, urdf=urdf) if (robot_name or urdf) else load_robot(name="vs6556g")
    params = load_params(robot, controller_params)
    if out is not None:
        tgt = target or robot.controller
        if tgt not in FAMILIES:
            raise UserError(f"--target {tgt!r}: calibration programs exist for {', '.join(FAMILIES)}"
                            + ("" if target else f" (the robot's controller is {tgt}; give --target)"))
        out_path = Path(out)
        check_destination(out_path, force)
        files = calibration_files(robot, tgt, params, CAL_START_INDEX if start_index is None else start_index)
        write_out(out_path, files, force)
        n = sum(1 for k in files if k.startswith(tgt + "/CAL_") and not k.endswith(".dat")
                and not k.startswith(f"{tgt}/{DRIVER_NAME}."))
        click.echo(f"{robot.name}: wrote {n} calibration programs for {tgt}, the driver {DRIVER_NAME} that runs "
                   f"and times them, and times.csv into {out_path}/; measure them as README.txt says, then: "
                   f"gen2pac calibrate --robot {robot.name} --fit {out_path / 'times.csv'}")
        return
    if start_index is not None:
        raise UserError("--start-index goes with --out (the numbers of the programs written); --fit reads times")
    rows = read_times(fit_csv)
    tgts = {row_target(r) for r in rows}
    if target is None and (len(tgts) != 1 or not tgts <= set(FAMILIES)):
        raise UserError(f"{fit_csv}: the file column names programs in the folders {sorted(tgts)}; a times.csv holds "
                        f"one target's programs, each in a folder named after its target ({', '.join(FAMILIES)}), "
                        "or give --target")
    tgt = target or tgts.pop()
    if tgt not in FAMILIES:
        raise UserError(f"--target {tgt!r}: calibration programs exist for {', '.join(FAMILIES)}")
    dest = Path(params_out) if params_out else Path(fit_csv).parent / "controller.toml"
    if dest.exists() and not force:
        raise UserError(f"--params-out {str(dest)!r} exists; add --force to replace it or choose another file")
    result = fit(robot, tgt, rows, params, where=str(fit_csv))
    click.echo(f"{robot.name} ({tgt}): {len(rows)} measured programs, rms residual {100 * result.rms:.2f} %")
    click.echo(f"  {'program':<24} {'measured s':>10} {'fitted s':>9} {'residual':>9}")
    for r in result.rows:
        click.echo(f"  {r['program']:<24} {r['measured_s']:10.4f} {r['predicted_s']:9.4f} {100 * r['residual']:8.2f} %")
    p = result.params
    click.echo("  fitted: ptp_accel_deg_s2 = [" + ", ".join(f"{math.degrees(x):.1f}" for x in p.accel) + "]")
    click.echo("          ptp_decel_deg_s2 = [" + ", ".join(f"{math.degrees(x):.1f}" for x in p.decel) + "]")
    if result.mode == "one factor":
        click.echo(f"          settle_s = {p.settle_s:.4f} (kept)")
        click.echo("  no calibration-set program measured: one factor on every axis' acceleration"
                   + (" and the deceleration ratio" if result.chains_measured else "")
                   + f" fitted to {len(rows)} time{'s' if len(rows) != 1 else ''}; measure the calibration set "
                   "(--out DIR) for each axis and the settling time")
    else:
        click.echo(f"          settle_s = {p.settle_s:.4f}" + ("" if result.chains_measured else
                                                              " (no pass-motion program measured: deceleration = "
                                                              "acceleration)"))
    if result.kept:
        click.echo(f"  kept: {', '.join(result.kept)} (no measured program moves them): their figures are those of "
                   f"{params.origin}")
    tmp = dest.with_name(f".{dest.name}.gen2pac-tmp")
    try:
        tmp.write_bytes(params_toml(result, robot))
        tmp.replace(dest)
    except OSError as exc:
        tmp.unlink(missing_ok=True)
        raise UserError(f"--params-out {str(dest)!r}: cannot write it ({exc.strerror or exc})") from None
    click.echo(f"wrote {dest}: use it with gen2pac plan / simulate --controller-params {dest}")
