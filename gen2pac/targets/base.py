"""The Target interface, program-name rules, number and text formatting, and the one Jinja
environment that renders every target.

Templates contain no arithmetic: every number reaches them as a formatted string, built by
:func:`context` from the controller-neutral :class:`~gen2pac.types.Program`. A target that needs
more than the generic context names a function in :attr:`Target.extra`, called at the end of
:func:`context`; its keys are added, the generic ones are never changed.
"""

from __future__ import annotations

import functools
import re
from dataclasses import dataclass
from typing import TYPE_CHECKING, Callable

from gen2pac.errors import UserError
from gen2pac.resources import templates_dir

if TYPE_CHECKING:
    from gen2pac.types import Program


@dataclass(frozen=True)
class Target:
    """One controller output.

    Attributes:
        name: the ``--target`` value.
        folder: output sub-folder, and template folder under ``templates/``.
        description: one line for ``gen2pac targets``.
        files: (template file, output file name pattern) pairs; the pattern is filled from the
            template context (``{name}``, or another key the target's context sets, e.g.
            ``{path_name}``). A third element names a context key: the file is written only when
            that key is true (a program the user may leave out).
        encoding, newline: of the emitted text files.
        decimals: fixed decimals of joint angles (degrees).
        name_pattern, name_max: the rule for program names; reserved: names the language reserves.
        max_point_number: the last variable index the controller has (None: no limit).
        name_suffix_len: characters the target appends to the name for a second program.
        name_rule: the naming rule in words, for error messages.
        trajectory_files: (file name, degrees) of sampled trajectories written beside the programs.
        extra: ``extra(target, program, ctx, choices) -> dict`` of target-specific context keys, or
            None.
        choose: ``choose(program, options) -> tuple[ProgramChoice, ...]``: the programs the target's
            virtual controller picks (targets/choice.py), one per program file; None for targets
            without a controller (csv). Targets sharing a ``choose`` share its result.
        max_axes: the most robot axes a program of this language holds (None: any).
        io_signals: how the language names digital I/O: "numbers" (IO[n], $OUT[n]), "names" (ABB
            signal names), None (the target writes no actions).
        templates: the folder holding this target's templates as ``<folder>/<template>`` (a
            plug-in's own; None: gen2pac's ``templates/``). gen2pac's folder is searched after it,
            so its templates may include ``_shared/...``.
    """

    name: str
    folder: str
    description: str
    files: tuple[tuple[str, ...], ...]
    encoding: str
    newline: str
    decimals: int
    name_pattern: str
    name_max: int
    reserved: frozenset[str]
    max_point_number: int | None = None
    name_suffix_len: int = 0
    name_rule: str = ""
    trajectory_files: tuple[tuple[str, bool], ...] = ()
    extra: Callable[["Target", "Program", dict, tuple], dict] | None = None
    choose: Callable | None = None
    max_axes: int | None = None
    io_signals: str | None = None
    templates: str | None = None

    def cannot_take(self, robot) -> str | None:
        """Why this target cannot write programs for ``robot`` (None: it can)."""
        if self.max_axes is not None and robot.dof > self.max_axes:
            return f"{self.name} writes at most {self.max_axes} robot axes; the robot has {robot.dof}"
        return None


def check_name(target: Target, name: str, label: str = "--name") -> None:
    """Reject a program name the target's language would not accept; ``label`` names where it was
    given (the option, or a job file's key)."""
    limit = target.name_max - target.name_suffix_len
    if not re.fullmatch(target.name_pattern, name or "") or len(name) > limit:
        raise UserError(f"{label} {name!r} is not a valid {target.name} program name: use {target.name_rule}")
    if name.upper() in target.reserved:
        raise UserError(f"{label} {name!r} is a reserved word of {target.name}; choose another name")


def check_signal(target: Target, action, label: str) -> None:
    """Reject an I/O action the target cannot write as given: a number without a signal name for
    a language that names its signals (ABB), a name for one that numbers them (DENSO, KUKA)."""
    if action.kind not in ("output", "wait_input") or target.io_signals is None:
        return
    what = "output" if action.kind == "output" else "input"
    if target.io_signals == "names" and isinstance(action.signal, int) and not action.name:
        raise UserError(f"{label}: {what} {action.signal} has no signal name, and {target.name} writes I/O by "
                        f"signal name: give name = \"<the controller's signal>\" beside the number (e.g. "
                        f"{{ {what} = {action.signal}, name = \"{'do' if what == 'output' else 'di'}Grip\" }}), "
                        f"or leave {target.name} out of the targets")
    if target.io_signals == "numbers" and not isinstance(action.signal, int):
        raise UserError(f"{label}: {what} {action.signal!r} is a signal name, and {target.name} writes I/O by number: "
                        f"give {what} = <n> (and name = {action.signal!r} for ABB), or leave {target.name} out of "
                        "the targets")


# ---------------------------------------------------------------------------- formatting
def fmt(x: float, decimals: int) -> str:
    """Fixed decimals, never ``-0.000``."""
    s = f"{float(x):.{decimals}f}"
    if s.startswith("-") and float(s) == 0.0:
        s = s[1:]
    return s


def safe_text(text: str, forbidden: str = '"') -> str:
    """Free text for a comment or title: printable ASCII only, no line breaks, no ``forbidden``
    characters (each replaced by ``_``), at most 200 characters."""
    out = []
    for ch in str(text)[:200]:
        if " " <= ch <= "~" and ch not in forbidden:
            out.append(ch)
        else:
            out.append("_")
    return "".join(out)


def execution_context(choice, planned_s: float) -> dict:
    """Planned, predicted and naive times of one chosen program, formatted (seconds, 3 decimals)."""
    pred, naive = choice.prediction, choice.naive
    return {
        "planned": fmt(planned_s, 3),
        "predicted": fmt(pred.cycle_s, 3),
        "naive": fmt(naive.cycle_s, 3),
        "deviation": fmt(choice.deviation_deg, 2),
        "chosen_points": str(choice.points),
        "params_estimated": bool(pred.parameters_estimated),
        "model": safe_text(choice.model),
        "assumptions": [safe_text(a) for a in pred.assumptions],
        "reasons": [safe_text(f"leg {c.leg + 1}: {c.candidate.label}; {c.reason}") for c in choice.legs],
        "off_plan": choice.off_plan,
    }


def percent(fraction: float) -> str:
    """A limit-use fraction as ``'97.3 %'``."""
    return f"{100.0 * fraction:.1f} %"


def six_axes(target: Target, program: "Program", zero: str) -> list[list[str]]:
    """Per point, six robot-axis values (degrees, formatted); axes beyond the robot's joints are
    ``zero``. A robot with more than six joints cannot be written."""
    n = len(program.joint_names)
    if n > 6:
        raise UserError(f"{target.name}: the robot has {n} joints; this target writes at most 6 robot axes")
    return [[fmt(x, target.decimals) for x in p.deg] + [zero] * (6 - n) for p in program.points]


def lazy(module: str, name: str, doc: str) -> Callable:
    """``module.name``, imported on the first call: how a family's ``__init__`` offers its reader
    interface (targets/registry.py) without importing numpy and its controller at import time."""

    def call(*args, **kwargs):
        import importlib

        return getattr(importlib.import_module(module), name)(*args, **kwargs)

    call.__name__, call.__qualname__, call.__doc__ = name, name, doc
    return call


# ---------------------------------------------------------------------------- rendering
@functools.lru_cache(maxsize=None)
def _env(templates: str | None = None):
    """The Jinja environment: ``templates`` (a plug-in's folder) first, then gen2pac's own."""
    import jinja2

    folders = ([str(templates)] if templates is not None else []) + [str(templates_dir())]
    return jinja2.Environment(
        loader=jinja2.FileSystemLoader(folders),
        undefined=jinja2.StrictUndefined,
        trim_blocks=True,
        lstrip_blocks=True,
        keep_trailing_newline=True,
        autoescape=False,
    )


def render(target: Target, ctx: dict) -> dict[str, bytes]:
    """Render every file of ``target``; returns {file name: encoded bytes}."""
    env = _env(target.templates)
    out: dict[str, bytes] = {}
    for tmpl, pattern, *when in target.files:
        if when and not ctx.get(when[0]):
            continue
        text = env.get_template(f"{target.folder}/{tmpl}").render(**ctx)
        text = text.replace("\r\n", "\n").replace("\n", target.newline)
        try:
            out[pattern.format_map(ctx)] = text.encode(target.encoding)
        except UnicodeEncodeError as exc:  # a bug: user text is sanitised before it gets here
            raise UserError(f"{target.name}: output is not {target.encoding}: {exc}") from None
    return out


def context(target: Target, program: "Program", choices: tuple = ()) -> dict:
    """Everything a template may show, formatted for ``target`` (``choices``: its controller-aware
    programs, see Target.choose)."""
    d = target.decimals
    prov = program.provenance
    pts = [
        {
            "num": str(p.number),
            "joints": ", ".join(fmt(x, d) for x in p.deg),
            "joint_list": [fmt(x, d) for x in p.deg],
            "time": fmt(p.time_s, 3),
        }
        for p in program.points
    ]
    moves = [
        {
            "num": pts[s.point]["num"],
            "mode": s.pass_mode,
            "exact": s.pass_mode == "E",
            "speed": str(s.speed_pct),
            "accel": None if s.accel_pct is None else str(s.accel_pct),
            "decel": None if s.decel_pct is None else str(s.decel_pct),
            "time": fmt(s.time_s, 3),
        }
        for s in program.segments
    ]
    tor, vel = program.peak("torque"), program.peak("velocity")
    ctx = {
        "name": program.name,
        "title": safe_text(program.title),
        "robot_title": safe_text(program.robot_title),
        "robot_name": program.robot_name,
        "estimated": program.estimated,
        "estimated_items": [safe_text(e) for e in prov.estimated],
        "limits_text": safe_text(prov.limits),
        "limits_short": safe_text(prov.limits_short),
        "joint_names": [safe_text(j) for j in program.joint_names],
        "points": pts,
        "start": pts[0],
        "goal": pts[-1],
        "moves": moves,
        "approach_speed": str(program.approach_speed_pct),
        "duration": fmt(program.duration_s, 3),
        "n_points": str(len(pts)),
        "points_text": safe_text(program.points_text),
        "waypoints_only": program.table == "waypoints",
        "table_note": safe_text(program.table_note),
        "table_advice": safe_text(program.table_advice),
        "first_num": pts[0]["num"],
        "last_num": pts[-1]["num"],
        "version": prov.version,
        "method": safe_text(prov.method),
        "seed": str(prov.seed),
        "peak_torque": f"{percent(tor.torque)} ({tor.joint})",
        "peak_velocity": f"{percent(vel.velocity)} ({vel.joint})",
        "dt": fmt(prov.dt, 4) if prov.dt is not None else "0",
        "limit_use": [
            {
                "joint": safe_text(u.joint),
                "torque": f"{100.0 * u.torque:5.1f} %",
                "velocity": f"{100.0 * u.velocity:5.1f} %",
                "acceleration": "-" if u.acceleration is None else f"{100.0 * u.acceleration:5.1f} %",
            }
            for u in program.limit_use
        ],
        "check_period": f"{1000.0 * prov.check_period_s:.1f} ms",
    }
    if target.extra is not None:
        ctx.update(target.extra(target, program, ctx, choices))
    return ctx
