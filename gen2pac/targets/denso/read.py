"""Read DENSO PAC (RC7) / PacScript (RC8) programs: the subset gen2pac writes, and what the virtual
controller (controller.py) can time in programs others wrote.

Understood, one statement a line (keywords case-insensitive, as in PAC; syntax sources in
docs/syntax-sources.md):

- the title comment ``'!TITLE "<title>"`` (line 1), other comments (``'`` to the end of the line,
  also after a statement) and blank lines;
- ``PROGRAM <name>`` ... ``END`` (RC7) and ``Sub <name>`` ... ``End Sub`` (RC8; the program is
  ``Sub Main``, else the first Sub; the others are called with ``CALL``);
- J and P variables: ``J10 = (a, b, ...)`` / ``J[10] = (...)`` (RC7), ``J[10] = J(...)`` (RC8);
  ``P1 = (x, y, z, rx, ry, rz[, fig])`` (RC7), ``P[1] = P(...)`` (RC8): a pose of the flange
  (TOOL0) in the base frame (WORK0), solved by inverse kinematics (controller.py);
- moves ``MOVE P, @E J10, S=20`` (RC7), ``Move P, @P J[11], Speed = 80``, ``Move P, @0, P10`` and
  chains ``Move P, @P J[2], @P J[5], J[8], Speed = 30`` (RC8): interpolation ``P`` only, pass
  mode ``@P``, ``@E``, ``@0`` or ``@<n>`` (omitted: ``0``) per target, J or P targets, options
  ``S=`` / ``SPEED=`` / ``Speed =``, ``ACCEL=``, ``DECEL=`` and ``NEXT`` (for every target);
- speed settings ``SPEED s``, ``ACCEL a[, d]``, ``DECEL d``, ``EXTSPEED s[, a, d]``;
- ``DELAY ms``, ``SET IO[n]``, ``RESET IO[n]``, ``WAIT IO[n] [= ON|OFF][, ms]``;
- ``CALL <name>``: the called program (a Sub of the same file, or ``<name>.pac`` / ``.pcs``
  beside it, see :func:`read_pac_main`) runs in its place (:attr:`PacProgram.call_sites`).

Skipped (they change no motion; :class:`~gen2pac.targets.source.Skipped`, listed by ``simulate``
and ``import``): ``#INCLUDE`` / ``#DEFINE`` lines, declarations (``DEFINT``, ``DEFSTR``, ``DEFSNG``,
``DEFDBL``, ... and ``Dim``), assignments to declared variables and to the global I, F, D, S and V
variables, ``TAKEARM`` (any arguments), ``GIVEARM``, ``MOTOR ON|OFF``, ``CHANGETOOL n``,
``CHANGEWORK n`` (a P move after a tool or work other than 0 is an error: its offsets are the
controller's).

Anything else raises :class:`~gen2pac.errors.UserError` naming the file, line and statement.
This module imports nothing heavy.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Callable, Mapping

from gen2pac.errors import UserError
from gen2pac.targets.source import KEEP_BODY, KEEP_DECLARATION, Skipped, find_beside, read_bytes
from gen2pac.targets.source import NUM as _NUM

_NAME = r"[A-Za-z][A-Za-z0-9_]*"
_IOREF = r"IO\s*\[\s*(?P<io>\d+)\s*\]"
_VARREF = r"(?P<type>[JP])\s*(?:\[\s*(?P<n>\d+)\s*\]|(?P<n2>\d+))"

_RE_TITLE = re.compile(r"'!TITLE\s+\"(?P<title>[^\"]*)\"\s*$", re.I)
_RE_PROGRAM = re.compile(rf"PROGRAM\s+(?P<name>{_NAME})(?:\s*\(.*\))?$", re.I)
_RE_SUB = re.compile(rf"SUB\s+(?P<name>{_NAME})(?:\s*\(\s*\))?$", re.I)
_RE_END = re.compile(r"END(?:\s+SUB)?$", re.I)
_RE_POINT = re.compile(r"^" + _VARREF + r"\s*=\s*(?P<rhs>.*)$", re.I)
_RE_LITERAL = re.compile(r"^(?P<typed>[JP]\s*)?\(\s*(?P<vals>[^()]*)\)$", re.I)
_RE_TARGET = re.compile(r"^" + _VARREF + r"$", re.I)
_RE_MOVE = re.compile(r"^MOVE\s+(?P<interp>[A-Za-z]+)\s*,\s*(?P<rest>.*)$", re.I)
_RE_PASS = re.compile(r"^@\s*(?P<mode>P|E|\d+)\b\s*(?P<target>.*)$", re.I)
_RE_OPTION = re.compile(r"^(?P<key>S|SPEED|ACCEL|DECEL)\s*=\s*(?P<v>" + _NUM + r")$", re.I)
_RE_SETTING = re.compile(r"^(?P<key>SPEED|ACCEL|DECEL|EXTSPEED)\s+(?P<vals>" + _NUM + r"(?:\s*,\s*" + _NUM + r")*)$", re.I)
_RE_DELAY = re.compile(r"^DELAY\s+(?P<ms>" + _NUM + r")$", re.I)
_RE_SETIO = re.compile(r"^(?P<op>SET|RESET)\s+" + _IOREF + r"$", re.I)
_RE_WAITIO = re.compile(r"^WAIT\s+" + _IOREF + r"(?:\s*=\s*(?P<state>ON|OFF|1|0))?(?:\s*,\s*(?P<ms>" + _NUM + r"))?$", re.I)
_RE_ARM = re.compile(r"^(?:TAKEARM\b.*|GIVEARM(?:\s+.*)?|MOTOR\s+(?:ON|OFF)(?:\s*,\s*\d+)?)$", re.I)
_RE_FRAMES = re.compile(r"^(?P<kind>CHANGETOOL|CHANGEWORK)\s+(?P<n>\d+)$", re.I)
_RE_CALL = re.compile(rf"^CALL\s+(?P<name>{_NAME})(?:\s*\(.*\))?$", re.I)
_RE_PRE = re.compile(r"^#\s*(?:INCLUDE|DEFINE|IFDEF|IFNDEF|ENDIF|UNDEF)\b", re.I)
_RE_DECL = re.compile(r"^(?:DEF(?:INT|SNG|DBL|STR|VEC|POS|JNT|TRN|IO|OBJ)|DIM|PRIVATE|PUBLIC)\s+(?P<names>.+)$", re.I)
_RE_ASSIGN = re.compile(rf"^(?:LET\s+)?(?P<name>{_NAME})\s*(?:\[[^\]]*\])?\s*=\s*(?P<rhs>.+)$", re.I)
_RE_GLOBAL = re.compile(r"^[IFDSV]\s*(?:\[\s*\d+\s*\]|\d+)$", re.I)

# how many values each setting takes (EXTSPEED: the speed, optionally the external accel and decel)
_SETTING_ARITY = {"SPEED": (1, 1), "ACCEL": (1, 2), "DECEL": (1, 1), "EXTSPEED": (1, 3)}
MAX_CALL_DEPTH = 8


@dataclass(frozen=True)
class PacMove:
    """One ``MOVE P`` target: pass mode ("P", "E", "0" or the pulse count as digits), variable
    number, the options given on the line (None when absent): speed, accel, decel in %, and the
    variable type ``var``: "J" (joint angles) or "P" (a pose, solved by inverse kinematics)."""

    mode: str
    number: int
    speed: int | float | None = None
    accel: int | float | None = None
    decel: int | float | None = None
    line: int | None = None
    file: str | None = field(default=None, compare=False, repr=False)
    var: str = "J"

    @property
    def key(self) -> tuple:
        """(mode, number, speed): what identifies the move in a program gen2pac wrote."""
        return (self.mode, self.number, self.speed)

    @property
    def label(self) -> str:
        return f"{self.var}{self.number}"


@dataclass(frozen=True)
class PacSetting:
    """``SPEED s``, ``ACCEL a[, d]``, ``DECEL d`` or ``EXTSPEED s[, a, d]`` (values in %)."""

    kind: str
    values: tuple[float, ...]
    line: int | None = None
    file: str | None = field(default=None, compare=False, repr=False)


@dataclass(frozen=True)
class PacWait:
    """``DELAY ms`` (kind "DELAY", ``ms``), ``SET``/``RESET IO[n]`` (kind "SET"/"RESET", ``io``) or
    ``WAIT IO[n] = ON|OFF[, ms]`` (kind "WAIT", ``io``, ``state``, optional timeout ``ms``)."""

    kind: str
    io: int | None = None
    state: bool = True
    ms: float | None = None
    line: int | None = None
    file: str | None = field(default=None, compare=False, repr=False)


PacStatement = PacMove | PacSetting | PacWait


@dataclass
class PacProgram:
    """What :func:`read_pac` found. ``dialect``: "rc7" (PROGRAM ... END) or "rc8" (Sub ... End Sub);
    ``subs``: RC8 Sub names in file order; ``points``: J number -> joint angles (degrees);
    ``poses``: P number -> (x, y, z, rx, ry, rz[, fig]) (mm, deg); ``statements``: what the
    program does, in order; ``moves``: its moves only; ``call_sites``: (index into statements,
    name, line) of every CALL not yet read in (:func:`resolve_calls`); ``skipped``: what changes no
    motion; ``files``: every file the program was read from, main first."""

    name: str | None = None
    title: str | None = None
    dialect: str | None = None
    filename: str | None = None
    points: dict[int, tuple[float, ...]] = field(default_factory=dict)
    statements: list[PacStatement] = field(default_factory=list)
    calls: list[str] = field(default_factory=list)
    subs: list[str] = field(default_factory=list)
    poses: dict[int, tuple[float, ...]] = field(default_factory=dict)
    call_sites: list[tuple[int, str, int]] = field(default_factory=list)
    skipped: list[Skipped] = field(default_factory=list)
    local_subs: dict[str, "PacProgram"] = field(default_factory=dict, repr=False)
    files: list[str] = field(default_factory=list)
    start_line: int = 0

    @property
    def moves(self) -> list[PacMove]:
        return [s for s in self.statements if isinstance(s, PacMove)]


def _strip_comment(line: str) -> str:
    """The line without a trailing ``'`` comment (a ``'`` inside a string does not start one)."""
    in_str = False
    for i, ch in enumerate(line):
        if ch == '"':
            in_str = not in_str
        elif ch == "'" and not in_str:
            return line[:i]
    return line


def _split_top(text: str) -> list[str]:
    """``text`` split at the commas outside parentheses and strings."""
    out, depth, in_str, cur = [], 0, False, []
    for ch in text:
        if ch == '"':
            in_str = not in_str
        elif not in_str and ch == "(":
            depth += 1
        elif not in_str and ch == ")":
            depth -= 1
        elif not in_str and depth == 0 and ch == ",":
            out.append("".join(cur))
            cur = []
            continue
        cur.append(ch)
    out.append("".join(cur))
    return [x.strip() for x in out]


def _decode(source: str | bytes) -> str:
    if isinstance(source, str):
        return source
    try:
        return source.decode("ascii")
    except UnicodeDecodeError:
        try:
            return source.decode("cp932")  # WINCAPS files with Japanese comments
        except UnicodeDecodeError:
            return source.decode("latin-1")


def _vnum(m: re.Match) -> int:
    return int(m.group("n") if m.group("n") is not None else m.group("n2"))


def _number(text: str) -> int | float:
    v = float(text)
    return int(v) if v.is_integer() and re.fullmatch(r"[-+]?\d+", text.strip()) else v


def _percent(value: int | float, what: str, fail) -> None:
    if not 0 < float(value) <= 100:
        fail(f"{what} {value} is outside 0 < % <= 100")


def point_values(kind: str, vals_text: str, fail) -> tuple[float, ...]:
    """The numbers of a J or P literal's parentheses (J: up to 8 joints; P: x, y, z, rx, ry, rz and
    an optional integer FIG)."""
    vals = [v.strip() for v in vals_text.split(",")]
    if not vals or not all(re.fullmatch(_NUM, v) for v in vals):
        fail(f"a {kind} value must be a list of numbers")
    if kind == "J" and len(vals) > 8:
        fail("a J value has at most 8 joints")
    if kind == "P":
        if len(vals) not in (6, 7):
            fail("a P value is (X, Y, Z, RX, RY, RZ[, FIG]): 6 numbers and an optional FIG")
        if len(vals) == 7 and not re.fullmatch(r"[-+]?\d+", vals[6]):
            fail(f"FIG {vals[6]!r} must be an integer")
    return tuple(float(v) for v in vals)


class _Block:
    """One PROGRAM or Sub while it is read."""

    def __init__(self, name: str, line: int):
        self.prog = PacProgram(name=name)
        self.line = line


def _parse_move(line: str, lineno: int, fail, frames: dict) -> list[PacMove]:
    m = _RE_MOVE.match(line)
    if not m:
        fail("cannot read this MOVE (gen2pac reads MOVE P, @mode J<n>|P<n>[, S=n][, ACCEL=n][, DECEL=n])")
    if m.group("interp").upper() != "P":
        fail(f"interpolation {m.group('interp')!r} (linear or circular) cannot be timed: gen2pac's controller model "
             "reads MOVE P (joint-space PTP) only")
    targets: list[tuple[str, str, int]] = []
    opts: dict[str, int | float] = {}
    pending = None
    for item in _split_top(m.group("rest")):
        om = _RE_OPTION.match(item)
        if om:
            key = {"S": "speed", "SPEED": "speed"}.get(om.group("key").upper(), om.group("key").lower())
            if key in opts:
                fail(f"{key} given twice")
            opts[key] = _number(om.group("v"))
            _percent(opts[key], key, fail)
            continue
        if item.upper() == "NEXT":
            continue
        pm = _RE_PASS.match(item)
        if pm:
            mode, text = pm.group("mode").upper(), pm.group("target").strip()
            if not text:
                if pending is not None:
                    fail("two pass options without a target between them")
                pending = mode
                continue
        else:
            mode, text = (pending or "0"), item
        pending = None
        tm = _RE_TARGET.match(text)
        if not tm:
            fail(f"move target or option {text!r} is outside the subset (J10, J[10], P10, P[10]; S=, Speed =, "
                 "ACCEL=, DECEL=, NEXT)")
        kind = tm.group("type").upper()
        if kind == "P" and (frames["CHANGETOOL"] or frames["CHANGEWORK"]):
            which = "CHANGETOOL" if frames["CHANGETOOL"] else "CHANGEWORK"
            fail(f"a P move after {which} {frames[which]}: that frame's offsets are set on the controller, so "
                 "gen2pac cannot solve the pose (it reads P values of TOOL0 in WORK0); use J variables")
        targets.append((mode, kind, _vnum(tm)))
    if pending is not None or not targets:
        fail("a MOVE needs a target after its pass option")
    return [PacMove(mode, n, line=lineno, var=kind, **opts) for mode, kind, n in targets]


def read_pac(source: str | bytes, filename: str | None = None) -> PacProgram:
    """Parse one PAC / PacScript program text (str or bytes); see the module docstring. CALLs are
    recorded (``call_sites``), not followed: :func:`resolve_calls` reads them in."""
    where = filename or "<pac text>"
    text = _decode(source)
    title = None
    blocks: list[_Block] = []
    block: _Block | None = None
    dialect = None
    declared: set[str] = set()
    frames = {"CHANGETOOL": 0, "CHANGEWORK": 0}
    outer_skipped: list[Skipped] = []

    for lineno, raw in enumerate(text.splitlines(), start=1):

        def fail(why: str) -> None:
            raise UserError(f"{where}:{lineno}: {why}: {raw.strip()[:120]!r}")

        def skip(kind: str, keep: str | None = KEEP_BODY, why: str = "") -> None:
            target = block.prog if block is not None else None
            after = len(target.statements) if target is not None else -1
            item = Skipped(where, lineno, raw.strip(), kind, keep, why, after)
            (target.skipped if target is not None else outer_skipped).append(item)

        if lineno == 1:
            m = _RE_TITLE.match(raw.strip())
            if m:
                title = m.group("title")
                continue
        line = _strip_comment(raw).strip()
        if not line:
            continue
        if _RE_PRE.match(line):
            skip("declarations", KEEP_DECLARATION)
            continue
        m = _RE_DECL.match(line)
        if m:
            for part in _split_top(m.group("names")):
                nm = re.match(rf"\s*({_NAME})", part)
                if nm:
                    declared.add(nm.group(1).upper())
            skip("declarations", KEEP_DECLARATION)
            continue
        m = _RE_PROGRAM.match(line)
        if m:
            if block is not None or blocks:
                fail("a second PROGRAM (one program per file)")
            dialect = "rc7"
            block = _Block(m.group("name"), lineno)
            continue
        m = _RE_SUB.match(line)
        if m:
            if block is not None:
                fail("Sub inside another block")
            if dialect == "rc7":
                fail("Sub in an RC7 PROGRAM file")
            dialect = "rc8"
            block = _Block(m.group("name"), lineno)
            continue
        m = _RE_END.match(line)
        if m:
            is_sub = len(line.split()) > 1
            if block is None or (dialect == "rc8") != is_sub:
                fail("END without a matching PROGRAM / Sub")
            blocks.append(block)
            block = None
            continue
        if block is None:
            fail("a statement outside PROGRAM ... END / Sub ... End Sub")
        prog = block.prog
        m = _RE_POINT.match(line)
        if m:
            kind, num = m.group("type").upper(), _vnum(m)
            lit = _RE_LITERAL.match(m.group("rhs").strip())
            if not lit:
                fail(f"{kind}{num} is set to an expression; gen2pac reads {kind} variables assigned a literal "
                     f"({kind}10 = (..., ...)), so it cannot time moves to it")
            typed = (lit.group("typed") or "").strip().upper()
            if typed and typed != kind:
                fail(f"a {typed}(...) literal assigned to a {kind} variable")
            vals = point_values(kind, lit.group("vals"), fail)
            table = prog.points if kind == "J" else prog.poses
            used = {(mv.var, mv.number) for mv in prog.moves}
            if (kind, num) in used and table.get(num) != vals:
                fail(f"{kind}{num} is assigned again after a move to it; gen2pac reads one value per variable")
            table[num] = vals
            continue
        if re.match(r"^MOVE\b", line, re.I):
            prog.statements.extend(_parse_move(line, lineno, fail, frames))
            continue
        m = _RE_SETTING.match(line)
        if m:
            kind = m.group("key").upper()
            vals = tuple(float(v) for v in m.group("vals").split(","))
            lo, hi = _SETTING_ARITY[kind]
            if not lo <= len(vals) <= hi:
                fail(f"{kind} takes {lo}{'' if lo == hi else f' to {hi}'} value{'s' if hi > 1 else ''}")
            for v in vals:
                _percent(v, kind, fail)
            prog.statements.append(PacSetting(kind, vals, lineno))
            continue
        m = _RE_DELAY.match(line)
        if m:
            ms = float(m.group("ms"))
            if ms < 0:
                fail("DELAY needs a time >= 0 ms")
            prog.statements.append(PacWait("DELAY", ms=ms, line=lineno))
            continue
        m = _RE_SETIO.match(line)
        if m:
            prog.statements.append(PacWait(m.group("op").upper(), io=int(m.group("io")), line=lineno))
            continue
        m = _RE_WAITIO.match(line)
        if m:
            state = (m.group("state") or "ON").upper() in ("ON", "1")
            ms = None if m.group("ms") is None else float(m.group("ms"))
            prog.statements.append(PacWait("WAIT", io=int(m.group("io")), state=state, ms=ms, line=lineno))
            continue
        m = _RE_CALL.match(line)
        if m:
            prog.calls.append(m.group("name"))
            prog.call_sites.append((len(prog.statements), m.group("name"), lineno))
            continue
        if _RE_ARM.match(line):
            skip("arm control", None, "the new program takes the arm and switches the motor on itself")
            continue
        m = _RE_FRAMES.match(line)
        if m:
            frames[m.group("kind").upper()] = int(m.group("n"))
            skip("tool and work set-up")
            continue
        m = _RE_ASSIGN.match(line)
        if m and (m.group("name").upper() in declared or _RE_GLOBAL.match(line.split("=")[0].strip())):
            skip("assignments")
            continue
        if m:
            fail(f"assignment to {m.group('name')}, which is not declared (DEFINT, DEFSTR, ... or Dim) nor a "
                 "global I, F, D, S or V variable")
        fail("statement outside the subset gen2pac reads")
    if block is not None:
        raise UserError(f"{where}: {'Sub' if dialect == 'rc8' else 'PROGRAM'} is not closed "
                        f"(END{' Sub' if dialect == 'rc8' else ''} missing)")
    if not blocks:
        return PacProgram(title=title, filename=filename, skipped=outer_skipped, files=[where])
    for b in blocks:
        b.prog.statements = [replace(st, file=where) for st in b.prog.statements]
    main = next((b for b in blocks if b.prog.name.upper() == "MAIN"), blocks[0]) if dialect == "rc8" else blocks[0]
    prog = main.prog
    prog.title, prog.dialect, prog.filename, prog.files = title, dialect, filename, [where]
    prog.skipped = outer_skipped + prog.skipped
    prog.subs = [b.prog.name for b in blocks]
    for b in blocks:
        if b is not main:
            b.prog.dialect, b.prog.filename, b.prog.files, b.prog.start_line = dialect, filename, [where], b.line
            prog.local_subs[b.prog.name.upper()] = b.prog
    if dialect == "rc8":
        prog.name = Path(filename).stem if filename else None  # a PacScript program's name is its file name
    return prog


def resolve_calls(prog: PacProgram, load: Callable[[str], PacProgram | None], _stack: tuple[str, ...] = ()) -> PacProgram:
    """``prog`` with every CALL replaced by what the called program does (a Sub of its file, else
    ``load(name)``), to MAX_CALL_DEPTH levels: statements in place, the callees' J / P values
    before the caller's own, their skipped lines in order."""
    if not prog.call_sites:
        return prog
    where = prog.filename or prog.name or "<pac text>"
    if len(_stack) >= MAX_CALL_DEPTH:
        raise UserError(f"{where}: CALLs nest deeper than {MAX_CALL_DEPTH} programs")
    statements: list[PacStatement] = []
    points: dict[int, tuple[float, ...]] = {}
    poses: dict[int, tuple[float, ...]] = {}
    skipped: list[Skipped] = []
    files = list(prog.files)
    added: list[tuple[int, int, int]] = []  # (index, line, statements read in there)
    pos = 0
    for idx, name, line in prog.call_sites:
        statements.extend(prog.statements[pos:idx])
        pos = idx
        key = name.upper()
        if key in _stack or (prog.name and key == prog.name.upper()):
            raise UserError(f"{where}:{line}: CALL {name}: the program calls itself; gen2pac reads programs without "
                            "recursion")
        callee = prog.local_subs.get(key) or load(name)
        if callee is None:
            raise UserError(f"{where}:{line}: CALL {name}: no Sub {name} in this file and no {name}.pac / .pcs beside "
                            "it; give the called program's file beside the program (or its J values with --jtable)")
        callee.local_subs = {**prog.local_subs, **callee.local_subs}
        sub = resolve_calls(callee, load, _stack + ((prog.name or "").upper(),))
        base = len(statements)
        skipped.append(Skipped(where, line, f"CALL {name}", "calls", None,
                               f"{name} is read in its place (its moves, waits and values)", base))
        statements.extend(sub.statements)
        skipped.extend(replace(s, after=-1 if s.after < 0 else base + s.after) for s in sub.skipped)
        added.append((idx, line, len(sub.statements)))
        points.update(sub.points)
        poses.update(sub.poses)
        files.extend(f for f in sub.files if f not in files)
    statements.extend(prog.statements[pos:])

    def moved(s: Skipped) -> Skipped:
        if s.after < 0:
            return s
        return s.after_inlining(added)

    skipped.extend(moved(s) for s in prog.skipped)
    skipped.sort(key=lambda s: s.after)
    points.update(prog.points)
    poses.update(prog.poses)
    return PacProgram(name=prog.name, title=prog.title, dialect=prog.dialect, filename=prog.filename, points=points,
                      statements=statements, calls=list(prog.calls), subs=list(prog.subs), poses=poses,
                      skipped=skipped, local_subs=prog.local_subs, files=files)


def read_pac_file(path: str | Path) -> PacProgram:
    return read_pac(read_bytes(path, "a DENSO PAC / PacScript program"), filename=str(path))


def read_pac_project(files: Mapping[str, str | bytes], main: str) -> PacProgram:
    """Read the program file ``main`` of ``files`` ({file name: text or bytes}) with the programs it
    CALLs (found by program name, case-insensitive, among ``files``; see :func:`resolve_calls`)."""
    if main not in files:
        raise UserError(f"{main!r} is not among the files {sorted(files)}")
    progs: dict[str, PacProgram] = {}

    def load(name: str) -> PacProgram | None:
        for fname, data in files.items():
            if fname == main:
                continue
            if fname not in progs:
                progs[fname] = read_pac(data, filename=fname)
            p = progs[fname]
            if p.name and p.name.upper() == name.upper():
                return p
        return None

    return resolve_calls(read_pac(files[main], filename=main), load)


def read_pac_main(path: str | Path, jtable: Mapping[str, Mapping[int, tuple[float, ...]]] | None = None) -> PacProgram:
    """Read the program file ``path`` and the programs it CALLs (``<name>.pac`` / ``.pcs`` beside it,
    matched case-insensitively; no other file of the folder is read), with the J / P values of
    ``jtable`` ({"J": {n: values}, "P": {n: values}}: variables taught on the controller) under the
    program's own."""
    path = Path(path)
    top = read_pac_file(path)

    def load(name: str) -> PacProgram | None:
        for suffix in (path.suffix, ".pac", ".pcs"):
            found = find_beside(path, name, suffix)
            if found is not None:
                return read_pac_file(found)
        return None

    prog = resolve_calls(top, load)
    called = {s.text.split()[-1].upper() for s in prog.skipped if s.kind == "calls"}
    for key, sub in top.local_subs.items():
        if key not in called:
            prog.skipped.append(Skipped(sub.filename or str(path), sub.start_line, f"Sub {sub.name} ... End Sub",
                                        "routines the program does not run", None,
                                        "not called by the program, so not run; not carried over", -1))
    if jtable:
        prog.points = {**jtable.get("J", {}), **prog.points}
        prog.poses = {**jtable.get("P", {}), **prog.poses}
    return prog
