"""``gen2pac stream``: read the planned folder, check the setpoints, run the b-CAP slave-mode session on
a DENSO RC8 (or write its packets with --dry-run), print what was done."""

from __future__ import annotations

import math
import sys

import click

from gen2pac.cli.common import handle_errors
from gen2pac.errors import UserError
from gen2pac.targets.denso import stream
from gen2pac.targets.denso.bcap import DEFAULT_PORT, check_host, open_transport
from gen2pac.targets.denso.stream import (
    DRY_CONTROLLER_HANDLE, DRY_ROBOT_HANDLE, LATE_FACTOR, MAX_LATE, MOVE_SPEED_PCT, STRETCH_FACTOR, SLAVE_AXES, START_TOLERANCE_DEG,
    DryRunController, PacketLog, SlaveSession, _fan_out, check_setpoints, formats_for, load_job, resample,
)
from gen2pac.targets.denso.stream.ramps import check_stop_ramps, stream_range
from gen2pac.targets.denso.stream.setpoints import check_command
from gen2pac.types import peak_index


def ramp_text(ramps: dict, names) -> str:
    """The stop ramps' check, in words."""
    if not ramps["ramps"]:
        return "no stop ramp needed (the setpoints never move)"
    (tu, jt), (margin, jm) = ramps["torque"], ramps["margin_deg"]
    return (f"a stop at any setpoint ramps to rest within the range and torque limits ({ramps['ramps']} stop ramps "
            f"checked, at most {ramps['longest']} setpoints; peak torque {100 * tu:.1f} % ({names[jt]}), closest "
            f"{margin:.1f} deg to a range end ({names[jm]}))")


def cycle_text(res) -> str:
    """The measured reply-to-reply cycle against the planned period, in words."""
    if not res.cycles:
        return "reply-to-reply cycle not measured (one setpoint)"
    return (f"measured reply-to-reply cycle median {1000 * res.cycle_median_s:.1f} ms, worst "
            f"{1000 * res.cycle_worst_s:.1f} ms (planned {1000 * res.period:g} ms; {res.late} replies more than "
            f"{LATE_FACTOR:g} periods after the previous)")


def lag_warning(res) -> str | None:
    """The warning when the replies lagged (SessionResult.lagged: the median cycle over LATE_FACTOR x
    the period, or all of them over STRETCH_FACTOR x the planned time)."""
    if not res.lagged:
        return None
    if res.cycle_median_s > LATE_FACTOR * res.period:
        how = (f"measured median reply-to-reply cycle {1000 * res.cycle_median_s:.1f} ms against the planned "
               f"{1000 * res.period:g} ms (over {LATE_FACTOR:g} x)")
    else:
        how = (f"{res.late} late replies made the reply-to-reply cycles together {100 * (res.stretch - 1):.0f} % "
               f"longer than planned (over {100 * (STRETCH_FACTOR - 1):.0f} %)")
    return (f"warning: the controller's replies lagged: {how}; "
            f"the stream took {res.elapsed_s:.3f} s (measured) for {(res.sent - 1) * res.period:.3f} s of setpoints "
            "(planned): the robot "
            "did not follow the planned timing; stream from an unloaded PC on a direct wired link")


def controller_note(robot) -> str:
    """What is assumed about the controller; refuses a robot that no DENSO controller runs (b-CAP
    slave mode is an RC8 feature: DENSO, Specifications of b-CAP Communication for RC8)."""
    family = str(getattr(robot, "controller", "") or "")
    if family == "denso-rc8":
        return ""
    if family.startswith("denso"):
        return (f" Assumed: the arm is on an RC8 (robot.toml names {family}; b-CAP slave mode is an RC8 "
                "feature, an RC7 does not offer it).")
    raise UserError(
        f"{robot.name} is run by a {family or 'non-DENSO'} controller; gen2pac stream speaks DENSO b-CAP slave "
        "mode, an RC8 feature: run the program gen2pac plan wrote for that controller instead"
    )


@click.command("stream")
@click.argument("folder", metavar="FOLDER", type=click.Path(file_okay=False))
@click.option("--host", metavar="ADDRESS", help="The RC8's address (its b-CAP server); needed unless --dry-run.")
@click.option("--port", type=click.IntRange(1, 65535), default=DEFAULT_PORT, show_default=True, help="b-CAP port.")
@click.option("--udp", is_flag=True, help="b-CAP over UDP instead of TCP (same port).")
@click.option("--speed", type=float, default=100.0, show_default=True, metavar="PCT",
              help="Run the whole trajectory at PCT % of its planned speed (1..100), by time scaling; "
                   "re-sampled every 8 ms and re-checked against the limits.")
@click.option("--move-to-start", is_flag=True,
              help="If the robot is more than 0.5 deg from the trajectory's start on any axis, move it there "
                   "(exact PTP at 10 % speed) instead of refusing.")
@click.option("--yes", "-y", is_flag=True, help="Do not ask for confirmation before the robot moves.")
@click.option("--timeout", "timeout_ms", type=click.IntRange(1, 10000), default=50, show_default=True, metavar="MS",
              help="Longest wait for the reply to one setpoint; a later reply stops the run (slave mode is left).")
@click.option("--max-late", type=click.IntRange(1, 1000000), default=MAX_LATE, show_default=True, metavar="N",
              help=f"Stop (with the stop ramp) after N replies in a row that each came more than {LATE_FACTOR:g} "
                   "control periods after the previous one: the robot no longer follows the planned timing.")
@click.option("--log", "log_path", type=click.Path(dir_okay=False), metavar="FILE",
              help="Record every packet sent and received: seconds, direction, hex bytes, decoded call.")
@click.option("--dry-run", "dry_path", type=click.Path(dir_okay=False), metavar="FILE",
              help="Connect to nothing; write the packets a run would send, one a line: hex bytes, a tab, the "
                   "decoded call.")
@click.option("--robot", "robot_name", metavar="NAME",
              help="Robot for the limits check (default: the shipped robot plan.json names).")
@click.option("--urdf", type=click.Path(dir_okay=False), metavar="PATH", help="Your own robot's URDF instead.")
@click.option("--debug", is_flag=True, help="Show tracebacks.")
@handle_errors
def stream_command(folder, host, port, udp, speed, move_to_start, yes, timeout_ms, max_late, log_path, dry_path,
                   robot_name, urdf, debug):
    """Run a planned trajectory on a DENSO RC8: b-CAP slave mode, one joint setpoint per 8 ms.

    FOLDER is the output folder of `gen2pac plan` (trajectory.csv, plan.json).

    \b
    Examples:
      gen2pac stream project/ --host 192.168.0.1            # asks, then runs
      gen2pac stream project/ --host 192.168.0.1 --speed 10 --yes
      gen2pac stream project/ --dry-run packets.log          # no network
    Exit codes: 0 done, 1 the (scaled) trajectory breaks a limit, 2 bad input,
    4 controller or connection failure, 130 Ctrl-C (slave mode left first).
    """
    if not math.isfinite(speed) or not 1.0 <= speed <= 100.0:
        raise UserError(f"--speed {speed:g}: give a percentage of the planned speed from 1 to 100")
    if dry_path is None and not host:
        raise UserError("give --host ADDRESS (the controller) or --dry-run FILE (no network)")
    if host and dry_path is None:
        check_host(host)  # a malformed name is bad input (exit 2), before anything is read or sent
    job = load_job(folder, robot_name, urdf)
    assumed = controller_note(job.robot)
    sp = resample(job, speed)
    cmd = check_command(job, sp)  # the controller's own check first: the message a user most needs
    peaks = check_setpoints(job, sp)
    ramps = check_stop_ramps(job, sp)  # what a stop at any setpoint would send, checked like the trajectory
    names = job.robot.controller_names
    formats = formats_for(job.robot)
    io = [w for w in formats.words(formats.send)]
    io_note = (f"; slvSendFormat {formats.send} / slvRecvFormat {formats.recv}" + (
        f" (each setpoint writes the {' and '.join(io)} outputs as 0, as DENSO's driver does)" if io else ""))
    jt, jv = peak_index(peaks["torque"]), peak_index(peaks["velocity"])  # the rule of every summary
    (cv, jcv), (ca, jca) = cmd["speed"], cmd["acceleration"]
    planned = job.planned_s if job.planned_s is not None else job.duration
    sent = sp.count + stream.START_COPIES + stream.END_REPEATS
    what = (
        f"{job.program} ({job.robot.title}): {sent} setpoints every 8 ms ({stream.START_COPIES} start copies, "
        f"{sp.count} of the trajectory, the last {1 + stream.END_REPEATS} times), {sp.duration:.3f} s at {speed:g} % "
        f"(planned {planned:.3f} s); peak torque {100 * peaks['torque'][jt]:.1f} % ({names[jt]}), "
        f"peak speed {100 * peaks['velocity'][jv]:.1f} % ({names[jv]}); peak command speed {100 * cv:.1f} % "
        f"({names[jcv]}), command acceleration {100 * ca:.1f} % ({names[jca]}) of the command limits "
        f"({job.command.label}); {ramp_text(ramps, names)}{io_note}"
    )
    points = sp.deg.tolist()
    log = PacketLog(log_path) if log_path else None
    try:
        if dry_path is not None:
            dry = PacketLog(dry_path, dry=True)
            try:
                start = points[0] + [0.0] * max(SLAVE_AXES - len(points[0]), 0)
                session = SlaveSession(lambda: DryRunController(start, udp), points, names,
                                       move_to_start=move_to_start, on_packet=_fan_out(dry, log),
                                       limits=job.command, range_deg=tuple(map(list, stream_range(job))),
                                       formats=formats, max_late=max_late)
                session.run()
            finally:
                dry.close()
            click.echo(
                f"dry run: wrote {dry.count} packets to {dry_path}, nothing sent; {what}.{assumed} Assumed: the robot at the "
                f"start, controller handle {DRY_CONTROLLER_HANDLE} and robot handle {DRY_ROBOT_HANDLE} (a controller "
                "assigns its own)"
            )
            return
        peer = f"{host}:{port} ({'UDP' if udp else 'TCP'})"
        if not yes:
            first = (f" First an exact move to the start at {MOVE_SPEED_PCT} % speed if it is more than "
                     f"{START_TOLERANCE_DEG} deg away." if move_to_start else "")
            try:
                ok = click.confirm(f"Stream {what} to {peer}?{assumed} The robot will move.{first} Continue",
                                   default=False)
            except click.Abort:
                ok = False
            if not ok:
                click.echo("cancelled: nothing was sent to the controller", err=True)
                sys.exit(1)
        session = SlaveSession(lambda: open_transport(host, port, udp), points, names,
                               move_to_start=move_to_start, slave_timeout=timeout_ms / 1000.0, on_packet=log,
                               limits=job.command, range_deg=tuple(map(list, stream_range(job))),
                               formats=formats, max_late=max_late)
        res = session.run()
    finally:
        if log is not None:
            log.close()
    click.echo(
        f"streamed {res.sent} setpoints to {peer} in {res.elapsed_s:.3f} s measured ({cycle_text(res)}; longest wait "
        f"for a reply {1000 * res.longest_gap_s:.1f} ms{f', {res.buf_full} E_BUF_FULL resends' if res.buf_full else ''}); "
        f"{what}{f'; {res.approach} setpoints inserted from the measured start' if res.approach else ''}; "
        f"shutdown: {', '.join(res.shutdown)}.{assumed}"
    )
    warning = lag_warning(res)
    if warning:
        click.echo(warning, err=True)
