"""Reading a FANUC TP ASCII program (.ls) back: the joint moves and actions of ``/MN`` and the joint
positions of ``/POS``, as the emitter writes them (and as other people's simple programs look).

Read: ``n:J P[i] s% FINE ;`` / ``CNTk`` (``P[i:comment]`` too), ``n:  DO[k]=ON|OFF ;``,
``n:  WAIT DI[k]=ON|OFF ;``, ``n:  WAIT t(sec) ;``, remarks ``n:  ! text ;`` and empty lines; in
``/POS`` joint positions ``J1= <deg> deg, ...``. Anything else in ``/MN`` (a linear move, a
Cartesian position, a jump) is an error naming the file, the line and the statement.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

from gen2pac.errors import UserError
from gen2pac.targets.source import NUM, read_bytes


@dataclass(frozen=True)
class TpMove:
    """``J P[point] speed% term``: term "FINE" or "CNT<k>"."""

    point: int
    speed: float
    term: str
    line: int | None = None


@dataclass(frozen=True)
class TpAction:
    """``DO[io]=ON|OFF`` (kind "DO"), ``WAIT DI[io]=ON|OFF`` (kind "DI") or ``WAIT t(sec)``
    (kind "SEC", ``seconds``)."""

    kind: str
    io: int | None = None
    on: bool = True
    seconds: float = 0.0
    line: int | None = None


@dataclass
class TpProgram:
    """What :func:`read_ls` found: the name, positions (P index -> degrees) and statements."""

    name: str | None = None
    filename: str | None = None
    points: dict[int, tuple[float, ...]] = field(default_factory=dict)
    statements: list[TpMove | TpAction] = field(default_factory=list)

    @property
    def moves(self) -> list[TpMove]:
        return [s for s in self.statements if isinstance(s, TpMove)]


_MOVE = re.compile(rf"^J\s+P\[(\d+)(?::[^\]]*)?\]\s+({NUM})%\s+(FINE|CNT\d+)(?:\s+ACC100)?$", re.I)
_DO = re.compile(r"^DO\[(\d+)\]\s*=\s*(ON|OFF)$", re.I)
_DI = re.compile(r"^WAIT\s+DI\[(\d+)\]\s*=\s*(ON|OFF)$", re.I)
_SEC = re.compile(rf"^WAIT\s+({NUM})\s*\(sec\)$", re.I)
_POS_START = re.compile(r"^P\[(\d+)(?::[^\]]*)?\]\s*\{$")
_JOINT = re.compile(rf"\bJ(\d+)\s*=\s*({NUM})\s*deg\b")


def read_ls(source: str | bytes, filename: str | None = None) -> TpProgram:
    """The program of one .ls text (module docstring)."""
    text = source.decode("ascii", errors="replace") if isinstance(source, bytes) else source
    where = filename or "program"
    prog = TpProgram(filename=filename)
    section = None
    pos: int | None = None
    joints: dict[int, float] = {}
    for no, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip()
        if line.startswith("/"):
            word = line.split()[0].upper()
            if word == "/PROG":
                prog.name = line.split()[1] if len(line.split()) > 1 else None
            section = word
            continue
        if section == "/MN":
            body = re.sub(r"^\d+:", "", line).strip()
            body = body[:-1].strip() if body.endswith(";") else body
            if not body or body.startswith("!"):
                continue
            if m := _MOVE.match(body):
                prog.statements.append(TpMove(int(m[1]), float(m[2]), m[3].upper(), no))
            elif m := _DO.match(body):
                prog.statements.append(TpAction("DO", int(m[1]), m[2].upper() == "ON", line=no))
            elif m := _DI.match(body):
                prog.statements.append(TpAction("DI", int(m[1]), m[2].upper() == "ON", line=no))
            elif m := _SEC.match(body):
                prog.statements.append(TpAction("SEC", seconds=float(m[1]), line=no))
            else:
                raise UserError(f"{where}:{no}: {body!r} is not a statement gen2pac's FANUC reader times (J P[n] "
                                "s% FINE|CNTk, DO[n]=ON|OFF, WAIT DI[n]=ON|OFF, WAIT t(sec))")
        elif section == "/POS":
            if m := _POS_START.match(line):
                pos, joints = int(m[1]), {}
            elif line.startswith("}"):
                if pos is not None:
                    if not joints:
                        raise UserError(f"{where}:{no}: P[{pos}] holds no joint angles (J1= .. deg); gen2pac reads "
                                        "joint positions only")
                    prog.points[pos] = tuple(joints[k] for k in sorted(joints))
                pos = None
            elif pos is not None:
                joints.update({int(a): float(b) for a, b in _JOINT.findall(line)})
    missing = sorted({m.point for m in prog.moves} - set(prog.points))
    if missing:
        raise UserError(f"{where}: P[{missing[0]}] is moved to but not in /POS")
    return prog


def read_ls_file(path: str | Path) -> TpProgram:
    return read_ls(read_bytes(path), str(path))
