"""Read KUKA KRL programs (a ``.src`` with its ``.dat``): the subset gen2pac writes, and what the
virtual controller (controller.py) can time in programs others wrote (syntax sources in
docs/syntax-sources.md; keywords case-insensitive, ``;`` comments, so ``;FOLD`` lines too).

- ``.dat``: ``DEFDAT name [PUBLIC]`` ... ``ENDDAT`` with ``DECL E6AXIS name={A1 x,...,E6 x}`` (deg;
  missing axes 0), ``DECL AXIS``, ``DECL PDAT name={VEL v,ACC a,APO_DIST d...}``; skipped: ``EXT
  BAS (...)``, other ``DECL`` lines (INT, FDAT, LDAT, ``LAST_BASIS``, Cartesian E6POS / POS / FRAME);
- ``.src``: ``DEF name( )`` ... ``END`` (further DEFs are local subprograms, run where called:
  ``name( )``, as is ``name.src`` beside the program); ``BAS(#INITMOV,0)``, ``BAS(#PTP_PARAMS, v)``,
  ``BAS(#PTP_DAT)``, ``BAS(#VEL_PTP, v)``, ``BAS(#ACC_PTP, a)``, ``PDAT_ACT = name``,
  ``$VEL_AXIS[i]``, ``$ACC_AXIS[i]``, ``$APO.CPTP``, ``PTP name [C_PTP|C_DIS]`` (``PTP XHOME``: from
  the .dat, else ``$config.dat``, else KSS's factory home, said in :attr:`KrlProgram.notes`),
  ``PTP {A1 x, ...}`` (missing axes: where the robot stands), ``PTP_SPLINE`` ... ``ENDSPLINE`` with
  ``SPTP name [C_SPL]`` and ``TIME_BLOCK START`` / ``PART = x`` / ``END = t``, ``WAIT SEC t``,
  ``WAIT FOR [NOT] $IN[n] [== TRUE|FALSE]``, ``$OUT[n] = TRUE|FALSE``, ``CONTINUE``; skipped
  (:class:`~gen2pac.targets.source.Skipped`): DECL lines, interrupts, ``$BWDSTART``, ``FDAT_ACT``,
  ``$H_POS``, ``$ADVANCE``, tool / base / load set-up, CP settings, ``PULSE``, ``$OUT_C`` and
  assignments to variables that are not points.

Anything else (``LIN``, ``CIRC``, loops, branches, ``HALT``) raises
:class:`~gen2pac.errors.UserError` naming the file, line and statement.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field, replace
from pathlib import Path

from gen2pac.errors import UserError
from gen2pac.targets.source import KEEP_BODY, KEEP_DECLARATION, Skipped, find_beside, read_bytes
from gen2pac.targets.source import NUM as _NUM

_NAME = r"[A-Za-z_$][A-Za-z0-9_]*"

_RE_DECL = re.compile(rf"^(?:GLOBAL\s+)?(?:DECL\s+)?(?:GLOBAL\s+)?(?P<type>E6AXIS|AXIS)\s+(?P<name>{_NAME})\s*=\s*"
                      rf"\{{(?P<body>[^}}]*)\}}$", re.I)
_RE_PDAT = re.compile(rf"^(?:DECL\s+)?PDAT\s+(?P<name>{_NAME})\s*=\s*\{{(?P<body>[^}}]*)\}}$", re.I)
_RE_CART = re.compile(rf"^(?:GLOBAL\s+)?(?:DECL\s+)?(?:GLOBAL\s+)?(?:E6POS|POS|FRAME)\s+(?P<name>{_NAME})\s*=", re.I)
_RE_OTHER_DECL = re.compile(r"^(?:GLOBAL\s+)?(?:DECL\s+|(?:INT|REAL|BOOL|CHAR|SIGNAL|STRUC|ENUM)\s+)", re.I)
_RE_EXT = re.compile(r"^EXT(?:FCT)?\s+", re.I)
_RE_AXISVAL = re.compile(rf"^(?P<ax>A[1-6]|E[1-6])\s+(?P<v>{_NUM})$", re.I)
_RE_DEFDAT = re.compile(rf"^DEFDAT\s+(?P<name>{_NAME})(?:\s+PUBLIC)?$", re.I)
_RE_DEF = re.compile(rf"^(?:GLOBAL\s+)?DEF\s+(?P<name>{_NAME})\s*\((?P<params>[^)]*)\)$", re.I)
_RE_AXIS_SET = re.compile(rf"^\$(?P<kind>VEL_AXIS|ACC_AXIS)\s*\[\s*(?P<i>[1-6])\s*\]\s*=\s*(?P<v>{_NUM})$", re.I)
_RE_CPTP = re.compile(rf"^\$APO\.CPTP\s*=\s*(?P<v>{_NUM})$", re.I)
_RE_PTP = re.compile(rf"^PTP\s+(?:(?P<name>{_NAME})|\{{(?P<agg>[^}}]*)\}})(?:\s+(?P<blend>C_PTP|C_DIS))?$", re.I)
_RE_SPTP = re.compile(rf"^SPTP\s+(?P<name>{_NAME})(?:\s+(?P<blend>C_SPL))?$", re.I)
_RE_TB_PART = re.compile(rf"^TIME_BLOCK\s+PART\s*=\s*(?P<v>{_NUM})$", re.I)
_RE_TB_END = re.compile(rf"^TIME_BLOCK\s+END\s*=\s*(?P<v>{_NUM})$", re.I)
_RE_WAIT_SEC = re.compile(rf"^WAIT\s+SEC\s+(?P<v>{_NUM})$", re.I)
_RE_WAIT_FOR = re.compile(r"^WAIT\s+FOR\s+\(?\s*(?P<not>NOT\s+)?\$IN\s*\[\s*(?P<n>\d+)\s*\]\s*(?:==\s*(?P<v>TRUE|FALSE))?\s*\)?$", re.I)
_RE_OUT = re.compile(r"^\$OUT\s*\[\s*(?P<n>\d+)\s*\]\s*=\s*(?P<v>TRUE|FALSE)$", re.I)
_RE_INITMOV = re.compile(r"^BAS\s*\(\s*#INITMOV\s*,\s*0\s*\)$", re.I)
_RE_BAS = re.compile(rf"^BAS\s*\(\s*#(?P<cmd>\w+)\s*(?:,\s*(?P<v>{_NUM})\s*)?\)$", re.I)
_RE_PDAT_ACT = re.compile(rf"^PDAT_ACT\s*=\s*(?P<name>{_NAME})$", re.I)
_RE_CALL = re.compile(rf"^(?P<name>{_NAME})\s*\(\s*(?P<args>[^)]*)\)$", re.I)
_RE_ASSIGN = re.compile(rf"^(?P<name>\$?{_NAME})(?P<sel>(?:\.\w+|\[[^\]]*\])*)\s*=(?!=)", re.I)
_RE_FLOW = re.compile(r"^(FOR|ENDFOR|WHILE|ENDWHILE|LOOP|ENDLOOP|REPEAT|UNTIL|IF|ELSE|ENDIF|SWITCH|CASE|DEFAULT|"
                      r"ENDSWITCH|GOTO|EXIT|HALT|RETURN|BRAKE|RESUME)\b", re.I)
_RE_CP_MOVE = re.compile(r"^(LIN|CIRC|LIN_REL|CIRC_REL|SLIN|SCIRC|SLIN_REL|SCIRC_REL|SPL|SPLINE|PTP_REL|SPTP_REL)\b", re.I)
FACTORY_HOME = (0.0, -90.0, 90.0, 0.0, 0.0, 0.0) + (0.0,) * 6  # KSS's XHOME as delivered ($config.dat)
# skipped .src statements: (pattern, kind, keep, why)
_SKIPS = (
    (re.compile(r"^(?:GLOBAL\s+)?INTERRUPT\b", re.I), "interrupts", KEEP_BODY, ""),
    (re.compile(r"^\$BWDSTART\s*=|^FDAT_ACT\s*=|^\$H_POS\s*=|^LDAT_ACT\s*=", re.I), "inline-form bookkeeping", None,
     "the new program's moves carry their own speeds"),
    (re.compile(r"^\$(?:TOOL|BASE|LOAD|IPO_MODE|ACT_TOOL|ACT_BASE)\b", re.I), "tool and base set-up", KEEP_BODY, ""),
    (re.compile(r"^\$(?:VEL|ACC|APO)\.(?:CP|ORI1|ORI2|CDIS|CVEL|CORI)\b|^\$ORI_TYPE\b|^\$CIRC_TYPE\b|^\$ADVANCE\b",
                re.I), "CP settings", KEEP_BODY, ""),
    (re.compile(r"^PULSE\s*\(|^\$OUT_C\s*\[|^\$ANOUT\b|^ANOUT\b", re.I), "I/O set-up", KEEP_BODY, ""),
)


@dataclass(frozen=True)
class KrlAxes:
    """``$VEL_AXIS[i] = v`` (kind "VEL") or ``$ACC_AXIS[i] = v`` (kind "ACC"), percent."""

    kind: str
    axis: int
    value: float
    line: int | None = None
    file: str | None = field(default=None, compare=False, repr=False)


@dataclass(frozen=True)
class KrlSetting:
    """``BAS(#INITMOV,0)`` (kind "INITMOV"), ``$APO.CPTP = c`` (kind "CPTP", value %),
    ``BAS(#PTP_PARAMS, v)`` ("PTP_PARAMS", v %), ``BAS(#PTP_DAT)`` ("PTP_DAT"), ``BAS(#VEL_PTP, v)``
    ("VEL_PTP"), ``BAS(#ACC_PTP, a)`` ("ACC_PTP") or ``PDAT_ACT = name`` ("PDAT", ``name``)."""

    kind: str
    value: float | None = None
    line: int | None = None
    file: str | None = field(default=None, compare=False, repr=False)
    name: str | None = None


@dataclass(frozen=True)
class KrlPtp:
    """``PTP point [C_PTP|C_DIS]`` (blend None: exact); ``axes``: an inline aggregate's values
    ((axis 0..11, value), ...), None for a named point."""

    point: str
    blend: str | None = None
    line: int | None = None
    file: str | None = field(default=None, compare=False, repr=False)
    axes: tuple[tuple[int, float], ...] | None = None


@dataclass(frozen=True)
class KrlSptp:
    """``SPTP point [C_SPL]`` inside a spline block."""

    point: str
    blend: str | None = None
    line: int | None = None
    file: str | None = field(default=None, compare=False, repr=False)


@dataclass(frozen=True)
class KrlSpline:
    """A ``PTP_SPLINE`` block: its segments, and its TIME_BLOCK if any: ``timed_from`` = the index
    of the first segment after ``TIME_BLOCK START`` (None: no time block), ``parts`` one per timed
    segment, ``total_s`` the END time."""

    segments: tuple[KrlSptp, ...]
    timed_from: int | None = None
    parts: tuple[float, ...] = ()
    total_s: float | None = None
    line: int | None = None
    file: str | None = field(default=None, compare=False, repr=False)


@dataclass(frozen=True)
class KrlWait:
    """``WAIT SEC t`` (kind "SEC"), ``WAIT FOR $IN[n]`` (kind "FOR", ``value``), ``$OUT[n] = v``
    (kind "OUT"); ``continued``: a ``CONTINUE`` stood before it (the advance run goes on)."""

    kind: str
    seconds: float = 0.0
    io: int | None = None
    value: bool = True
    continued: bool = False
    line: int | None = None
    file: str | None = field(default=None, compare=False, repr=False)


KrlStatement = KrlAxes | KrlSetting | KrlPtp | KrlSpline | KrlWait


@dataclass
class KrlProgram:
    """A program: ``points`` name (upper case) -> axis values (A1..A6 then E1..E6, degrees)."""

    name: str | None = None
    filename: str | None = None
    points: dict[str, tuple[float, ...]] = field(default_factory=dict)
    statements: list[KrlStatement] = field(default_factory=list)
    pdats: dict[str, tuple[float, float, float]] = field(default_factory=dict)  # name -> VEL, ACC, APO_DIST %
    cartesian: set[str] = field(default_factory=set)  # E6POS / POS / FRAME points of the .dat
    skipped: list[Skipped] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    files: list[str] = field(default_factory=list)
    call_sites: list[tuple[int, str, int]] = field(default_factory=list)  # (statement index, name, line)
    assigned: list[tuple[str, int, str]] = field(default_factory=list)  # (variable, line, text) set in the .src
    local_defs: dict[str, "KrlProgram"] = field(default_factory=dict, repr=False)
    def_line: int = 0

    @property
    def motions(self) -> list:
        return [s for s in self.statements if isinstance(s, (KrlPtp, KrlSpline))]


def _lines(text: str):
    for lineno, raw in enumerate(text.splitlines(), start=1):
        line = raw.split(";", 1)[0].strip()
        if line and not line.startswith("&"):
            yield lineno, raw, line


def _text(source: str | bytes) -> str:
    return source if isinstance(source, str) else source.decode("latin-1")


def _axis_values(body: str, fail) -> dict[str, float]:
    vals: dict[str, float] = {}
    for item in filter(None, (x.strip() for x in body.split(","))):
        am = _RE_AXISVAL.match(item)
        if not am:
            fail(f"cannot read the axis value {item!r}")
        vals[am.group("ax").upper()] = float(am.group("v"))
    return vals


_AXES = (*(f"A{i}" for i in range(1, 7)), *(f"E{i}" for i in range(1, 7)))


@dataclass
class KrlData:
    """What a .dat declares: its DEFDAT name, axis points, PDATs, Cartesian point names, skipped lines."""

    name: str | None = None
    points: dict[str, tuple[float, ...]] = field(default_factory=dict)
    pdats: dict[str, tuple[float, float, float]] = field(default_factory=dict)
    cartesian: set[str] = field(default_factory=set)
    skipped: list[Skipped] = field(default_factory=list)


def read_dat(source: str | bytes, filename: str | None = None, lenient: bool = False) -> KrlData:
    """The DEFDAT name and its E6AXIS / AXIS points (and PDATs; module docstring). ``lenient``
    ($config.dat): every other line is ignored, not recorded."""
    where = filename or "<dat text>"
    data, open_ = KrlData(), False
    for lineno, raw, line in _lines(_text(source)):
        def fail(why: str) -> None:
            raise UserError(f"{where}:{lineno}: {why}: {raw.strip()[:120]!r}")

        def skip(kind: str, keep: str | None, why: str = "") -> None:
            if not lenient:
                data.skipped.append(Skipped(where, lineno, raw.strip(), kind, keep, why, -1, "dat"))

        m = _RE_DEFDAT.match(line)
        if m:
            if open_ or data.name is not None:
                fail("a second DEFDAT")
            data.name, open_ = m.group("name"), True
            continue
        if re.fullmatch(r"ENDDAT", line, re.I):
            if not open_:
                fail("ENDDAT without DEFDAT")
            open_ = False
            continue
        if not open_ and not lenient:
            fail("a declaration outside DEFDAT ... ENDDAT")
        m = _RE_DECL.match(line)
        if m:
            vals = {k: 0.0 for k in _AXES} | _axis_values(m.group("body"), fail)
            data.points[m.group("name").upper()] = tuple(vals[k] for k in _AXES)
            if not lenient:
                skip("point data", None, "the new program declares the points it moves to")
            continue
        m = _RE_PDAT.match(line)
        if m:
            items = dict(re.findall(rf"([A-Za-z_]+)\s+({_NUM})", m.group("body")))
            items = {k.upper(): float(v) for k, v in items.items()}
            data.pdats[m.group("name").upper()] = (items.get("VEL", 100.0), items.get("ACC", 100.0),
                                                   items.get("APO_DIST", 100.0))
            skip("motion data", None, "the new program's moves carry their own speeds")
            continue
        if lenient:
            continue
        m = _RE_CART.match(line)
        if m:
            data.cartesian.add(m.group("name").upper())
            skip("point data", None, "the new program declares the points it moves to")
            continue
        if re.match(r"^(?:DECL\s+)?(?:FDAT|LDAT|BASIS_SUGG_T)\b", line, re.I):
            skip("motion data", None, "the inline forms' data of the old moves")
            continue
        if _RE_EXT.match(line) or _RE_OTHER_DECL.match(line):
            skip("declarations", KEEP_DECLARATION)
            continue
        fail("gen2pac reads declarations (DECL ...) in a .dat")
    if open_ and not lenient:
        raise UserError(f"{where}: DEFDAT is not closed (ENDDAT missing)")
    return data


def read_src(source: str | bytes, filename: str | None = None) -> KrlProgram:
    """The statements of a .src (points come from its .dat, see :func:`read_krl`); further DEF
    blocks of the file are in ``local_defs``; calls are recorded in ``call_sites``."""
    where = filename or "<src text>"
    blocks: list[KrlProgram] = []
    prog: KrlProgram | None = None
    spline: dict | None = None
    continued = False
    for lineno, raw, line in _lines(_text(source)):
        def fail(why: str) -> None:
            raise UserError(f"{where}:{lineno}: {why}: {raw.strip()[:120]!r}")

        def skip(kind: str, keep: str | None = KEEP_BODY, why: str = "") -> None:
            prog.skipped.append(Skipped(where, lineno, raw.strip(), kind, keep, why, len(prog.statements), "src"))

        m = _RE_DEF.match(line)
        if m:
            if prog is not None:
                fail("DEF inside another DEF (END missing)")
            prog = KrlProgram(name=m.group("name"), filename=filename, files=[where], def_line=lineno)
            if m.group("params").strip() and not blocks:
                fail("the program takes parameters; gen2pac reads a main program DEF name( )")
            continue
        if re.fullmatch(r"END", line, re.I):
            if prog is None or spline is not None:
                fail("END without DEF (or inside a spline block)")
            blocks.append(prog)
            prog = None
            continue
        if prog is None:
            if re.match(r"^(?:GLOBAL\s+)?DEFFCT\b", line, re.I):
                fail("a function (DEFFCT) is outside the subset gen2pac reads")
            fail("a statement outside DEF ... END")
        if spline is not None:
            if re.fullmatch(r"ENDSPLINE", line, re.I):
                if spline["timed_from"] is not None and spline["total"] is None:
                    fail("TIME_BLOCK START without TIME_BLOCK END")
                if spline["timed_from"] is not None and len(spline["parts"]) != len(spline["segs"]) - spline["timed_from"]:
                    fail("every SPTP after TIME_BLOCK START needs its TIME_BLOCK PART (gen2pac reads that form)")
                prog.statements.append(KrlSpline(tuple(spline["segs"]), spline["timed_from"], tuple(spline["parts"]),
                                                 spline["total"], spline["line"]))
                spline = None
                continue
            m = _RE_SPTP.match(line)
            if m:
                if spline["total"] is not None:
                    fail("SPTP after TIME_BLOCK END")
                spline["segs"].append(KrlSptp(m.group("name").upper(), m.group("blend"), lineno))
                continue
            if re.fullmatch(r"TIME_BLOCK\s+START", line, re.I):
                if spline["timed_from"] is not None:
                    fail("a second TIME_BLOCK START in one spline block")
                spline["timed_from"] = len(spline["segs"])
                continue
            m = _RE_TB_PART.match(line)
            if m:
                if spline["timed_from"] is None:
                    fail("TIME_BLOCK PART before TIME_BLOCK START")
                if len(spline["parts"]) >= len(spline["segs"]) - spline["timed_from"]:
                    fail("TIME_BLOCK PART without a segment before it")
                v = float(m.group("v"))
                if v < 0:
                    fail("a TIME_BLOCK PART must be >= 0")
                spline["parts"].append(v)
                continue
            m = _RE_TB_END.match(line)
            if m:
                if spline["timed_from"] is None:
                    fail("TIME_BLOCK END before TIME_BLOCK START")
                v = float(m.group("v"))
                if not v > 0:
                    fail("TIME_BLOCK END needs a time > 0 s")
                spline["total"] = v
                continue
            m = _RE_AXIS_SET.match(line)
            if m:  # allowed in the block's set-up? keep it simple: only before the block
                fail("set $VEL_AXIS / $ACC_AXIS before PTP_SPLINE, not inside the block")
            fail("statement outside the spline subset gen2pac reads (SPTP, TIME_BLOCK)")
        if re.fullmatch(r"PTP_SPLINE", line, re.I):
            spline = {"segs": [], "timed_from": None, "parts": [], "total": None, "line": lineno}
            continue
        if re.fullmatch(r"CONTINUE", line, re.I):
            continued = True
            continue
        m = _RE_AXIS_SET.match(line)
        if m:
            v = float(m.group("v"))
            if not 0 < v <= 100:
                fail(f"${m.group('kind').upper()}[{m.group('i')}] = {v:g} is outside 0 < % <= 100")
            prog.statements.append(KrlAxes(m.group("kind").upper()[:3], int(m.group("i")), v, lineno))
            continue
        m = _RE_CPTP.match(line)
        if m:
            v = float(m.group("v"))
            if not 0 <= v <= 100:
                fail("$APO.CPTP is a percentage 0 .. 100")
            prog.statements.append(KrlSetting("CPTP", v, lineno))
            continue
        if _RE_INITMOV.match(line):
            prog.statements.append(KrlSetting("INITMOV", None, lineno))
            continue
        m = _RE_BAS.match(line)
        if m:
            cmd, v = m.group("cmd").upper(), m.group("v")
            if cmd in ("PTP_PARAMS", "VEL_PTP", "ACC_PTP"):
                if v is None or not 0 < float(v) <= 100:
                    fail(f"BAS(#{cmd}, v) takes a percentage 0 < v <= 100")
                prog.statements.append(KrlSetting(cmd, float(v), lineno))
            elif cmd == "PTP_DAT":
                prog.statements.append(KrlSetting(cmd, None, lineno))
            elif cmd in ("TOOL", "BASE", "FRAMES", "EX_AX_IPO", "OUT_ACT"):
                skip("tool and base set-up")
            else:  # #CP_PARAMS, #VEL_CP, #ACC_CP, #CP_DAT: CP motion only
                skip("CP settings")
            continue
        m = _RE_PDAT_ACT.match(line)
        if m:
            prog.statements.append(KrlSetting("PDAT", None, lineno, name=m.group("name").upper()))
            continue
        m = _RE_PTP.match(line)
        if m:
            blend = (m.group("blend") or "").upper() or None
            if m.group("agg") is not None:
                vals = _axis_values(m.group("agg"), fail)
                if not vals:
                    fail("an empty axis aggregate")
                axes = tuple((_AXES.index(k), v) for k, v in vals.items())
                prog.statements.append(KrlPtp("{" + m.group("agg").strip() + "}", blend, lineno, axes=axes))
            else:
                prog.statements.append(KrlPtp(m.group("name").upper(), blend, lineno))
            continue
        m = _RE_WAIT_SEC.match(line)
        if m:
            prog.statements.append(KrlWait("SEC", seconds=float(m.group("v")), continued=continued, line=lineno))
            continued = False
            continue
        m = _RE_WAIT_FOR.match(line)
        if m:
            value = (m.group("v") or "TRUE").upper() == "TRUE"
            if m.group("not"):
                value = not value
            prog.statements.append(KrlWait("FOR", io=int(m.group("n")), value=value, continued=continued, line=lineno))
            continued = False
            continue
        m = _RE_OUT.match(line)
        if m:
            prog.statements.append(KrlWait("OUT", io=int(m.group("n")), value=m.group("v").upper() == "TRUE",
                                           continued=continued, line=lineno))
            continued = False
            continue
        if _RE_CP_MOVE.match(line):
            fail(f"a {line.split()[0].upper()} motion (linear, circular or relative) cannot be timed: gen2pac's "
                 "controller model reads PTP / SPTP to axis points")
        if _RE_FLOW.match(line):
            fail(f"{line.split()[0].upper()}: loops, branches and program stops cannot be timed; write the cycle "
                 "out as one run of moves")
        if re.match(r"^(?:DECL\b|(?:INT|REAL|BOOL|CHAR|E6AXIS|AXIS|E6POS|POS|FRAME)\s+\w)", line, re.I):
            skip("declarations", KEEP_DECLARATION)
            continue
        hit = next(((kind, keep, why) for rx, kind, keep, why in _SKIPS if rx.match(line)), None)
        if hit:
            skip(*hit)
            continue
        m = _RE_CALL.match(line)
        if m:
            if m.group("args").strip():
                fail(f"a call of {m.group('name')} with arguments: gen2pac reads calls of programs without parameters")
            prog.call_sites.append((len(prog.statements), m.group("name").upper(), lineno))
            continue
        m = _RE_ASSIGN.match(line)
        if m and m.group("name").startswith("$"):
            fail(f"{m.group('name').upper()} is a system variable gen2pac does not model; setting it may change the "
                 "motion, so it cannot be timed")
        if m:
            prog.assigned.append((m.group("name").upper(), lineno, raw.strip()))
            skip("assignments")
            continue
        fail("statement outside the subset gen2pac reads")
    if prog is not None or spline is not None:
        raise UserError(f"{where}: {'PTP_SPLINE' if spline is not None else 'DEF'} is not closed")
    if not blocks:
        return KrlProgram(filename=filename, files=[where])
    for b in blocks:
        b.statements = [replace(st, file=where) for st in b.statements]
    main = blocks[0]
    main.local_defs = {b.name.upper(): b for b in blocks[1:]}
    return main


def _with_dat(prog: KrlProgram, dat: KrlData | None, dat_name: str | None) -> KrlProgram:
    if dat is None:
        return prog
    if dat.name is not None and prog.name is not None and dat.name.upper() != prog.name.upper():
        raise UserError(f"{dat_name}: DEFDAT {dat.name} does not match DEF {prog.name} of {prog.filename}")
    prog.points, prog.pdats, prog.cartesian = dat.points, dat.pdats, dat.cartesian
    prog.skipped = dat.skipped + prog.skipped
    if dat_name:
        prog.files.append(dat_name)
    for var, line, text in prog.assigned:
        if var in dat.points or var in dat.cartesian:
            raise UserError(f"{prog.filename}:{line}: the program changes the point {var}; gen2pac times moves to "
                            f"points the .dat declares: {text[:120]!r}")
    return prog


def resolve_calls(prog: KrlProgram, load, _stack: tuple[str, ...] = ()) -> KrlProgram:
    """``prog`` with every call replaced by the called program (a DEF of its file, else
    ``load(name)``: ``name.src`` with its .dat): its statements in place, its points beside the
    caller's (the caller's win)."""
    if not prog.call_sites:
        return prog
    where = prog.filename or prog.name or "<src text>"
    if len(_stack) >= 8:
        raise UserError(f"{where}: calls nest deeper than 8 programs")
    statements: list = []
    points, pdats, cart = {}, {}, set()
    skipped: list[Skipped] = []
    files = list(prog.files)
    notes = list(prog.notes)
    added = []
    pos = 0
    for idx, name, line in prog.call_sites:
        statements.extend(prog.statements[pos:idx])
        pos = idx
        if name in _stack or (prog.name and name == prog.name.upper()):
            raise UserError(f"{where}:{line}: {name}( ): the program calls itself; gen2pac reads programs without "
                            "recursion")
        callee = prog.local_defs.get(name)
        if callee is not None:
            callee.points, callee.pdats, callee.cartesian = prog.points, prog.pdats, prog.cartesian
            callee.local_defs = prog.local_defs
        else:
            callee = load(name)
        if callee is None:
            raise UserError(f"{where}:{line}: {name}( ): no DEF {name} in this file and no {name}.src beside it; "
                            "gen2pac reads the programs a program calls (function calls and system routines "
                            "cannot be timed)")
        sub = resolve_calls(callee, load, _stack + ((prog.name or "").upper(),))
        base = len(statements)
        skipped.append(Skipped(where, line, f"{name}( )", "calls", None,
                               f"{name} is read in its place (its moves, waits and points)", base, "src"))
        statements.extend(sub.statements)
        skipped.extend(replace(s, after=s.after if s.part == "dat" else base + s.after) for s in sub.skipped)
        added.append((idx, line, len(sub.statements)))
        points.update(sub.points)
        pdats.update(sub.pdats)
        cart |= sub.cartesian
        files.extend(f for f in sub.files if f not in files)
        notes.extend(n for n in sub.notes if n not in notes)
    statements.extend(prog.statements[pos:])

    def moved(s: Skipped) -> Skipped:
        if s.part == "dat":
            return s
        return s.after_inlining(added)

    skipped.extend(moved(s) for s in prog.skipped)
    skipped.sort(key=lambda s: s.after)
    points.update(prog.points)
    pdats.update(prog.pdats)
    out = KrlProgram(prog.name, prog.filename, points, statements, pdats, cart | prog.cartesian, skipped, notes, files)
    return out


def _home(prog: KrlProgram, config: KrlData | None, config_name: str | None) -> None:
    """XHOME (and any other point the .dat lacks) from ``$config.dat``, else KSS's factory XHOME;
    PDATs the .dat lacks (PDEFAULT) likewise, else KSS's factory PDEFAULT (100 %, 100 %, 100 %)."""
    for name, vals in (config.pdats if config is not None else {}).items():
        prog.pdats.setdefault(name, vals)
    prog.pdats.setdefault("PDEFAULT", (100.0, 100.0, 100.0))
    used = {st.point for st in prog.motions if isinstance(st, KrlPtp) and st.axes is None}
    used |= {sg.point for st in prog.motions if isinstance(st, KrlSpline) for sg in st.segments}
    for name in sorted(used - set(prog.points)):
        if config is not None and name in config.points:
            prog.points[name] = config.points[name]
            prog.notes.append(f"{name} from {config_name}")
        elif name == "XHOME":
            prog.points[name] = FACTORY_HOME
            prog.notes.append("XHOME is not in the .dat and no --config-dat was given: taken as KSS's factory home "
                              "{A1 0, A2 -90, A3 90, A4 0, A5 0, A6 0}; give the robot's $config.dat with --config-dat")


def read_krl(src: str | bytes, dat: str | bytes | None, src_name: str | None = None,
             dat_name: str | None = None) -> KrlProgram:
    """A .src with the points of its .dat (a .dat must have the .src's name); local DEFs only."""
    prog = _with_dat(read_src(src, src_name), None if dat is None else read_dat(dat, dat_name), dat_name)
    defs = prog.local_defs
    prog = resolve_calls(prog, lambda name: None)
    _uncalled(prog, defs)
    _home(prog, None, None)
    return prog


def _uncalled(prog: KrlProgram, defs: dict) -> None:
    """Local DEFs the program never calls, listed as skipped (they are not run)."""
    called = {s.text.split("(")[0].strip().upper() for s in prog.skipped if s.kind == "calls"}
    for name, d in defs.items():
        if name not in called:
            prog.skipped.append(Skipped(d.filename or "<src text>", d.def_line, f"DEF {d.name}( ) ... END",
                                        "routines the program does not run", None,
                                        "not called by the program, so not run; not carried over", -1, "src"))


def read_krl_file(path: str | Path, config_dat: str | Path | None = None) -> KrlProgram:
    """The .src ``path`` with its .dat, the programs it calls (``name.src`` beside it) and the
    points it needs from ``config_dat`` ($config.dat; XHOME: see :func:`_home`)."""
    p = Path(path)

    def load_file(q: Path) -> KrlProgram:
        dat = find_beside(q, q.stem, ".dat")
        src = read_src(read_bytes(q, "a KUKA KRL program (.src)"), str(q))
        if dat is None and any(getattr(m, "axes", None) is None and str(getattr(m, "point", "")).upper() != "XHOME"
                               for m in src.motions):
            raise UserError(f"{q}: {q.stem}.dat not found beside it in {str(q.parent)!r}; a KRL program's points are "
                            "in the .dat of the same name: copy it next to the .src")
        return _with_dat(src, None if dat is None else read_dat(read_bytes(dat, "a KUKA KRL data list (.dat)"), str(dat)), None if dat is None else str(dat))

    def load(name: str) -> KrlProgram | None:
        q = find_beside(p, name, ".src")
        return None if q is None else load_file(q)

    top = load_file(p)
    prog = resolve_calls(top, load)
    _uncalled(prog, top.local_defs)
    config = None
    if config_dat is not None:
        config = read_dat(read_bytes(config_dat, "a KUKA KRL data list ($config.dat)"), str(config_dat), lenient=True)
        if not config.points:
            raise UserError(f"--config-dat {str(config_dat)!r}: declares no E6AXIS / AXIS point (XHOME ...)")
    _home(prog, config, None if config_dat is None else str(config_dat))
    return prog
