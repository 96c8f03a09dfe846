"""What the program readers (targets/*/read.py) share: how a number is written, reading a
program file with one clear error if it cannot be read, and the statements a reader skips.

A reader skips a statement that changes no motion (a declaration, an assignment to a variable no
move uses, I/O set-up, arm control) and records it as :class:`Skipped`, so ``simulate`` can list
them once and ``import`` can carry them over or say what replaced them; a statement that changes
motion and cannot be timed is an error naming the file, line and statement.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path

from gen2pac.errors import UserError

# a decimal number as PAC, PacScript, KRL and RAPID write one: sign, digits, point, exponent
NUM = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"

# where ``import`` puts a skipped line in the new program (same language only):
KEEP_DECLARATION = "declaration"  # in the declaration part (program / module / .dat level)
KEEP_BODY = "body"  # verbatim among the moves: before the first motion, or after the exact stop it follows
# None: not carried over, the new program does it its own way (say what in ``why``)


@dataclass(frozen=True)
class Skipped:
    """A statement that changes no motion: where (``file``, ``line``), its text, its ``kind`` (the
    summary's word: "declarations", "I/O set-up", ...), ``keep`` (KEEP_DECLARATION, KEEP_BODY or
    None) and, when not kept, ``why`` (what replaces it in a new program). ``after``: how many
    motions of the program came before it (set by the reader; -1 in a declaration part)."""

    file: str
    line: int
    text: str
    kind: str
    keep: str | None = KEEP_BODY
    why: str = ""
    after: int = -1
    part: str = ""  # the file part it belongs to, when a program has two (KRL: "src" or "dat")

    def after_inlining(self, added) -> "Skipped":
        """This line with ``after`` also counting the statements of the programs read in place of
        calls before it (``added``: (statement index, source line, statements added) per call)."""
        return replace(self, after=self.after + sum(n for i, ln, n in added
                                                    if i < self.after or (i == self.after and ln < self.line)))


def skipped_summary(skipped) -> str:
    """``skipped: 12 lines (5 declarations, 4 arm control, 3 I/O set-up); they change no motion``
    (empty text when nothing was skipped)."""
    if not skipped:
        return ""
    counts: dict[str, int] = {}
    for s in skipped:
        counts[s.kind] = counts.get(s.kind, 0) + 1
    parts = ", ".join(f"{n} {k}" for k, n in sorted(counts.items(), key=lambda kv: (-kv[1], kv[0])))
    n = len(skipped)
    return f"skipped: {n} line{'s' if n != 1 else ''} ({parts}); they change no motion"


def read_bytes(path: str | Path, expected: str | None = None) -> bytes:
    """The file's bytes, or a UserError naming it and why it cannot be read; with ``expected``
    (what the file should be, e.g. "a KUKA KRL program"), one also if it is not text at all."""
    from gen2pac.textfile import check_text

    p = Path(path)
    try:
        data = p.read_bytes()
    except OSError as exc:
        raise UserError(f"{str(p)!r}: cannot read ({exc.strerror or exc})") from None
    if expected is not None:
        check_text(data, repr(str(p)), expected)
    return data


def find_beside(path: Path, name: str, suffix: str) -> Path | None:
    """The file ``name + suffix`` in ``path``'s folder, matched case-insensitively (controllers'
    file names are), or None."""
    folder = Path(path).parent
    exact = folder / f"{name}{suffix}"
    if exact.is_file():
        return exact
    want = f"{name}{suffix}".lower()
    try:
        hits = sorted(p for p in folder.iterdir() if p.is_file() and p.name.lower() == want)
    except OSError:
        return None
    return hits[0] if hits else None


# ------------------------------------------------------------------ what ``import`` reads from a program
@dataclass(frozen=True)
class ReadMotion:
    """A motion as ``import`` carries it over: its target (URDF rad), whether the program stops
    there (``exact``; else it passes), the point's name as written, where it stands, and the index
    of its row in the program's prediction (``record``); ``settle``: whether an exact stop waits for
    the axes to settle (DENSO ``@E``; ``@0`` ends when the command arrives); ``speed_kept``: whether
    the speed it was commanded at is a % of the axes' speed a new program can keep (``gen2pac
    import``; ABB speed data limit the TCP speed instead: False)."""

    q: object
    exact: bool
    label: str
    line: int | None
    file: str | None
    record: int
    note: str = ""
    statement: int = -1  # index of the statement it came from (in the program's statements)
    settle: bool = True
    speed_kept: bool = True


@dataclass(frozen=True)
class ReadAction:
    """An I/O statement or a wait as a job action (gen2pac.types.Action); ``note``: what of it a
    job cannot hold (a timeout)."""

    action: object
    line: int | None
    file: str | None
    record: int
    note: str = ""
    statement: int = -1


@dataclass(frozen=True)
class ReadSetting:
    """A speed or acceleration setting: the new program sets its own (``what``: the statement's kind)."""

    line: int | None
    file: str | None
    what: str
    statement: int = -1


def insert_lines(text: str, newline: str, anchor: str, lines: list[str], indent: str, after: bool = False,
                 last: bool = False) -> str | None:
    """``text`` with ``lines`` (each possibly several lines: re-indented by ``indent`` as a block)
    inserted before (``after``: after) the first line matching the regular expression ``anchor``
    (``last``: the last such line); None if no line matches."""
    import re
    import textwrap

    rows = text.split(newline)
    hits = [i for i, r in enumerate(rows) if re.search(anchor, r)]
    if not hits:
        return None
    at = (hits[-1] if last else hits[0]) + (1 if after else 0)
    block = []
    for item in lines:
        body = textwrap.dedent(item.replace("\r\n", "\n")).strip("\n").split("\n")
        block += [(indent + b).rstrip() for b in body]
    return newline.join(rows[:at] + block + rows[at:])
