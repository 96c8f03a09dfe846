"""``gen2pac robots`` and ``gen2pac targets``: what is shipped and what plug-ins add (with their
package and version), and one line per plug-in that could not be loaded."""

from __future__ import annotations

import click

from gen2pac.cli.common import handle_errors


@click.command()
@click.option("--debug", is_flag=True, help="Show tracebacks.")
@handle_errors
def robots(debug):
    """List the named robots (shipped and from plug-ins, with their package), their joint limits
    (estimated figures are marked) and command limits; a plug-in that could not be loaded is listed
    as broken, in one line."""
    import math

    from gen2pac.execution.params import load_params
    from gen2pac.model.registry import broken, robot_sources
    from gen2pac.model.robot import format_deg, known_robots, load_robot

    sources = robot_sources()
    for name in known_robots():
        r = load_robot(name=name)
        est = f"  [estimated: {', '.join(r.estimated)}]" if r.estimated else ""
        src = f" ({sources[name].source})" if name in sources else ""
        click.echo(f"{r.name}: {r.title}, default target {r.controller}{est}{src}")
        click.echo(f"  {'joint':6} {'range (deg)':>18} {'speed (deg/s)':>14} {'torque (N m)':>13} "
                   f"{'planning accel (deg/s^2)':>25}")
        for row in r.limits_table():
            acc = "-" if row["max_accel_deg_s2"] is None else f"{row['max_accel_deg_s2']:.0f}"
            rng = f"{format_deg(row['min_deg'])} .. {format_deg(row['max_deg'])}"
            click.echo(f"  {row['joint']:6} {rng:>18} {row['max_speed_deg_s']:>14.1f} {row['max_torque_Nm']:>13.1f} "
                       f"{acc:>25}")
        p = load_params(r)
        click.echo("  planning accel: the physics model's joint acceleration limit ('-': none, the torque limits bound it); plans also keep the command limits below")
        click.echo(f"  the controller's PTP accelerations ({'ESTIMATED, ' if p.estimated else ''}{p.origin}): "
                   + ", ".join(f"{math.degrees(float(a)):.0f}" for a in p.accel) + " deg/s^2")
        click.echo("  " + command_limits_line(r))
    for b in broken():
        click.echo(f"broken: {b.line}")


def command_limits_line(robot) -> str:
    """The controller's command limits (what a streamed setpoint may ask for), or that none are known."""
    from gen2pac.execution.params import load_params

    cmd = load_params(robot).command_dict()
    if cmd is None or (cmd["stream_speed_deg_s"] is None and cmd["stream_accel_deg_s2"] is None):
        period = "" if cmd is None or cmd["stream_period_s"] is None else f" (stream period {cmd['stream_period_s']:g} s)"
        return f"controller command limits: none known{period}; plans keep the limits above alone"
    est = ", ESTIMATED" if cmd["estimated"] else ""
    parts = [f"{word} {', '.join(f'{x:g}' for x in cmd[key])} {unit}"
             for key, word, unit in (("stream_speed_deg_s", "speed", "deg/s"), ("stream_accel_deg_s2", "acceleration",
                                                                                "deg/s^2")) if cmd[key] is not None]
    period = "" if cmd["stream_period_s"] is None else f", period {cmd['stream_period_s']:g} s"
    return (f"controller command limits (robot.toml [controller]{est}; every plan keeps them unless "
            f"--limits physics): {'; '.join(parts)}{period}")


@click.command()
@click.option("--debug", is_flag=True, help="Show tracebacks.")
@handle_errors
def targets(debug):
    """List the controller outputs (--target values), with the package that provides each; a
    plug-in that could not be loaded is listed as broken, in one line."""
    from gen2pac.targets.registry import broken, registry

    for fam in registry()[0]:
        for t in fam.targets:
            click.echo(f"{t.name:12} {t.description} [{fam.source}]")
    for b in broken():
        click.echo(f"broken: {b.line}")
