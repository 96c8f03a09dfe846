"""Carry lines of an old PAC / PacScript program over into gen2pac's new one (``gen2pac import``):
where in the emitted program (templates/denso-rc7/motion.pac.j2, denso-rc8/motion.pcs.j2) each
kind of line goes. Positions: "top" (``#INCLUDE`` and declarations outside the program: after
the title line), "decl" (declarations inside it: after ``PROGRAM`` / ``Sub Main``), "before"
(before the move to the start point), "start" (after it: what the old program did after its first
motion, before the first move), ("after", k) (after move k's actions: before the comment of
move k + 2, or before ``GIVEARM`` after the last move)."""

from __future__ import annotations

from gen2pac.targets.source import insert_lines


def carry(files: dict[str, bytes], folder: str, name: str, placed: dict, legs: int) -> tuple[dict, list[str]]:
    """``files`` with the lines of ``placed`` ({position: [text]}) inserted; and the lines that could
    not be (not ASCII, or no place for them)."""
    rc8 = folder == "denso-rc8"
    path = f"{folder}/{name}.{'pcs' if rc8 else 'pac'}"
    if path not in files:
        return files, [t for lines in placed.values() for t in lines]
    text = files[path].decode("ascii")
    left: list[str] = []
    give = r"^\s*GiveArm\b" if rc8 else r"^\s*GIVEARM\b"
    for pos, lines in placed.items():
        ok = [t for t in lines if t.isascii()]
        left += [t for t in lines if not t.isascii()]
        if not ok:
            continue
        if pos == "top":
            new = insert_lines(text, "\r\n", r"^'!TITLE", ok, "", after=True)
        elif pos == "decl":
            new = insert_lines(text, "\r\n", r"^Sub Main\b" if rc8 else r"^PROGRAM\s", ok, "  ", after=True)
        elif pos == "before":
            new = insert_lines(text, "\r\n", r"to the start point", ok, "  ")
        elif pos == "start":
            new = insert_lines(text, "\r\n", r"to the start point", ok, "  ", after=True)
        else:
            k = pos[1]
            new = insert_lines(text, "\r\n", rf"^\s*' move {k + 2}:", ok, "  ") if k + 1 < legs else None
            new = new if new is not None else insert_lines(text, "\r\n", give, ok, "  ")
        if new is None:
            left += ok
        else:
            text = new
    return {**files, path: text.encode("ascii")}, left
