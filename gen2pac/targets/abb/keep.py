"""Carry lines of an old RAPID module over into gen2pac's new one (``gen2pac import``): where in
the emitted module (templates/abb-irc5/module.mod.j2) each kind of line goes. Positions: "top" /
"decl" (the module's declarations: before ``PROC main()``), "routines" (routines main does not run:
after main's ``ENDPROC``), "before" (before the move to the start point), "start" (after it: what the old program did after its
first motion), ("after", k) (after
move k's actions: before the comment of move k + 2, or before main's ``ENDPROC``)."""

from __future__ import annotations

from gen2pac.targets.source import insert_lines


def carry(files: dict[str, bytes], folder: str, name: str, placed: dict, legs: int) -> tuple[dict, list[str]]:
    """``files`` with the lines of ``placed`` ({position: [text]}) inserted; and the lines that could
    not be (not ASCII, or no place for them)."""
    path = f"{folder}/{name}.mod"
    if path not in files:
        return files, [t for lines in placed.values() for t in lines]
    text = files[path].decode("ascii")
    left: list[str] = []
    for pos, lines in placed.items():
        ok = [t for t in lines if t.isascii()]
        left += [t for t in lines if not t.isascii()]
        if not ok:
            continue
        if pos in ("top", "decl"):
            new = insert_lines(text, "\n", r"^\s*PROC main\(\)", ok, "    ")
        elif pos == "routines":
            new = insert_lines(text, "\n", r"^\s*ENDPROC", ok, "    ", after=True)
        elif pos == "before":
            new = insert_lines(text, "\n", r"! to the start point", ok, "        ")
        elif pos == "start":
            new = insert_lines(text, "\n", r"^\s*MoveAbsJ\s", ok, "        ", after=True)
        else:
            k = pos[1]
            new = insert_lines(text, "\n", rf"^\s*! move {k + 2}:", ok, "        ") if k + 1 < legs else None
            new = new if new is not None else insert_lines(text, "\n", r"^\s*ENDPROC", ok, "        ")
        if new is None:
            left += ok
        else:
            text = new
    return {**files, path: text.encode("ascii")}, left
