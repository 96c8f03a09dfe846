"""What of the old program's form ``gen2pac import`` keeps besides its motions: its name (without
a suffix a target appends, so that program keeps the source's name) and the pendant's inline forms
of its KRL motions (their tool and base)."""

from __future__ import annotations

import re
from pathlib import Path


def unsuffixed(name: str, tgts, path: Path, notes: list[str]) -> str:
    """The job's name for a program whose name ends in the suffix a target appends to one of its
    programs (KUKA's spline program ``{name}_S``): without it, so that program keeps the source's
    name (TEND_S.src -> TEND.src and TEND_S.src, not TEND_S.src and TEND_S_S.src)."""
    for t in tgts:
        for template, pattern, *_ in t.files:
            m = re.fullmatch(r"\{name\}([A-Za-z0-9_]+)\.[A-Za-z0-9]+", pattern)
            if m and name.upper().endswith(m.group(1).upper()) and len(name) > len(m.group(1)):
                base = name[: -len(m.group(1))]
                plain = next((p for _t, p, *_ in t.files if p.startswith("{name}.")), pattern).format(name=base)
                notes.append(f"note: the new programs are {plain} and {pattern.format(name=base)}: {t.name} appends "
                             f"{m.group(1)} to its {template.split('.')[0]} program's name, so that one keeps "
                             f"{path.name}'s name (not {pattern.format(name=name)}); --name sets another")
                return base
    return name


_FDAT = re.compile(r"FDAT\s+\w+\s*=\s*\{[^}]*TOOL_NO\s+(\d+)[^}]*BASE_NO\s+(\d+)", re.I)


def inline_forms(skipped, notes: list[str]) -> tuple[int, int] | None:
    """(tool, base) of the pendant's inline forms when the program's motions were written as such
    (its reader skipped their bookkeeping lines): the new program writes its motions the same way,
    with the tool and base of the first FDAT the program declares; None: plain motions."""
    if not any(s.kind == "inline-form bookkeeping" for s in skipped):
        return None
    hits = [m for m in (_FDAT.search(s.text) for s in skipped) if m]
    if not hits:
        notes.append("note: the new motions are inline forms like the old ones, with Tool[0] Base[0] (the program's "
                     "FDAT is not in its .dat)")
        return 0, 0
    tool, base = int(hits[0].group(1)), int(hits[0].group(2))
    if len({(m.group(1), m.group(2)) for m in hits}) > 1:
        notes.append(f"note: the new motions are inline forms like the old ones, all with Tool[{tool}] Base[{base}] "
                     "(the first FDAT of the program; it used several)")
    return tool, base
