"""FANUC TP joint moves for gen2pac: the target row (what a gen2pac family provides), the reader and
the virtual controller, registered through the entry point ``fanuc = "gen2pac_fanuc"`` of the group
``gen2pac.targets`` (pyproject.toml).

- ``fanuc-tp``: one ASCII ``{name}.ls`` (``/PROG``, ``/ATTR``, ``/MN`` with ``J P[n] s% FINE`` /
  ``CNT100`` joint moves, ``/POS`` with every planned point as joint angles in degrees, ``/END``)
  and README.txt. What the program does is emit.py's, what the controller does with it
  controller.py's (gen2pac's assumptions, not FANUC's: see README.md), read.py reads it back.
"""

from __future__ import annotations

from pathlib import Path

from gen2pac.targets.base import Target

TEMPLATES = Path(__file__).resolve().parent / "templates"

# instruction words of the TP language (and the position types), refused as program names
_TP_RESERVED = frozenset(
    """ABORT CALL CNT DI DO ELSE END ENDFOR ENDIF FINE FOR GO GI IF JMP LBL MESSAGE OFFSET PAUSE
    PAYLOAD PR R RUN SELECT SKIP TIMER TOOL_OFFSET UFRAME UFRAME_NUM UTOOL UTOOL_NUM WAIT J L C P
    ON OFF AND OR NOT""".split()
)


def _choose(program, options):
    from gen2pac_fanuc.emit import choose

    return choose(program, options)


def _extra(target, program, ctx, choices):
    from gen2pac_fanuc.emit import context_extra

    return context_extra(target, program, ctx, choices)


TP = Target(
    name="fanuc-tp",
    folder="fanuc-tp",
    description="FANUC TP (ASCII .ls): joint moves J P[n] s% FINE / CNT100 (plug-in example)",
    files=(
        ("program.ls.j2", "{name}.ls"),
        ("README.txt.j2", "README.txt"),
    ),
    encoding="ascii",
    newline="\r\n",
    decimals=3,
    name_pattern=r"[A-Z][A-Z0-9_]*",
    name_max=8,
    reserved=_TP_RESERVED,
    name_rule="a capital letter, then capitals, digits or _, at most 8 characters (the limit older FANUC "
    "controllers set for TP program names)",
    extra=_extra,
    choose=_choose,
    max_axes=6,  # GP1: J1..J6 (extended axes E1.. are not written)
    templates=str(TEMPLATES),
)

TARGETS = (TP,)
SUFFIXES = (".ls",)
LANGUAGE = "FANUC TP"


def read_program(path):
    """A .ls program read back (read.py)."""
    from gen2pac_fanuc.read import read_ls_file

    return read_ls_file(path)


def predict_program(program, robot, params, ext_speed: float = 100.0):
    """The virtual controller on a program that was read (controller.py)."""
    from gen2pac_fanuc.controller import predict as run

    return run(program, robot, params, ext_speed)
