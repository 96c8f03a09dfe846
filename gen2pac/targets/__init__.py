"""The controller outputs: one subpackage (or module) per controller family, each owning what
knows its language (naming rules, context, templates under ``templates/<target>/``, reader).

:data:`TARGETS` is the table of every target, in the order outputs are listed and written: gen2pac's
own families and the installed plug-ins, all loaded through :mod:`gen2pac.targets.registry`
(entry points of the group ``gen2pac.targets``). It is built on first use; importing this package
is cheap (no numpy), so ``gen2pac targets`` stays fast.
"""

from __future__ import annotations

from gen2pac.errors import UserError
from gen2pac.targets.base import Target, check_name, check_signal, context, fmt, render, safe_text

render_target = render  # the name the pipeline calls (its own render() renders a whole job)

__all__ = ["TARGETS", "Target", "check_name", "check_signal", "context", "fmt", "known_targets", "render", "render_target",
           "resolve_targets", "safe_text"]


def _table() -> dict[str, Target]:
    from gen2pac.targets.registry import targets_table

    return targets_table()


def __getattr__(name: str):
    if name == "TARGETS":  # built on first use: the registry loads the families and plug-ins
        return _table()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def _unknown(n: str, table: dict) -> str:
    """The error for an unknown target: the valid ones, and the plug-ins that failed to load."""
    from gen2pac.targets.registry import broken

    text = f"unknown target {n!r}; valid: {', '.join(table)}, all"
    bad = broken()
    if bad:
        text += "; not loaded: " + "; ".join(b.line for b in bad)
    return text


def known_targets() -> list[str]:
    return list(_table())


def resolve_targets(names: tuple[str, ...] | list[str], default: str, robot=None,
                    skipped: list[str] | None = None) -> list[Target]:
    """``--target`` values (repeatable, or ``all``) -> targets, in table order, without repeats.

    With ``robot``, checked before any planning: a target named explicitly that cannot take the
    robot (too many axes) is an error; ``all`` leaves such targets out and appends the reason to
    ``skipped``."""
    TARGETS = _table()
    wanted = list(names) or [default]
    if "all" in wanted:
        out = []
        for t in TARGETS.values():
            why = None if robot is None else t.cannot_take(robot)
            if why is None:
                out.append(t)
            elif skipped is not None:
                skipped.append(f"target {t.name} skipped: {why}")
        return out
    out = []
    for n in wanted:
        if n not in TARGETS:
            raise UserError(_unknown(n, TARGETS))
        if TARGETS[n] not in out:
            out.append(TARGETS[n])
        why = None if robot is None else TARGETS[n].cannot_take(robot)
        if why is not None:
            fit = [t.name for t in TARGETS.values() if t.cannot_take(robot) is None]
            raise UserError(f"--target {n}: {why}; targets that can take this robot: {', '.join(fit)}")
    return sorted(out, key=lambda t: list(TARGETS).index(t.name))


def max_point_number(targets) -> int | None:
    """The last J variable number every one of ``targets`` has (None: no limit)."""
    return min((tg.max_point_number for tg in targets if tg.max_point_number is not None), default=None)
