"""Carry lines of an old KRL program over into gen2pac's new ones (``gen2pac import``): where in
the emitted ``.src`` / ``.dat`` (templates/kuka-krc4) each kind of line goes, in both the PTP and
the spline program. Positions: "decl" (the .src's declarations: after ``DEF``), "dat" (the .dat's:
before ``ENDDAT``), "before" (before the move to the start point, after ``BAS(#INITMOV,0)``),
"start" (after the move to the start point: what the old program did after its first motion),
("after", k) (after move k's actions: before the comment of move k + 2, or before ``END``)."""

from __future__ import annotations

from gen2pac.targets.source import insert_lines


def carry(files: dict[str, bytes], folder: str, name: str, placed: dict, legs: int) -> tuple[dict, list[str]]:
    """``files`` with the lines of ``placed`` ({position: [text]}) inserted; and the lines that could
    not be (not ASCII, or no place for them)."""
    out = dict(files)
    left: list[str] = []
    for stem in (name, f"{name}_S"):
        for suffix in (".src", ".dat"):
            path = f"{folder}/{stem}{suffix}"
            if path not in out:
                continue
            text = out[path].decode("ascii")
            for pos, lines in placed.items():
                if (pos == "dat") != (suffix == ".dat"):
                    continue
                ok = [t for t in lines if t.isascii()]
                if stem == name:
                    left += [t for t in lines if not t.isascii()]
                if not ok:
                    continue
                if pos == "dat":
                    new = insert_lines(text, "\r\n", r"^ENDDAT\s*$", ok, "")
                elif pos in ("decl", "top", "routines"):
                    new = insert_lines(text, "\r\n", r"^DEF\s", ok, "", after=True)
                elif pos == "before":
                    new = insert_lines(text, "\r\n", r"^; to the start point", ok, "")
                elif pos == "start":  # after the first PTP, or the inline form (fold) holding it
                    folded = ";FOLD PTP " in text
                    new = insert_lines(text, "\r\n", r"^;ENDFOLD" if folded else r"^PTP ", ok, "", after=True)
                else:
                    k = pos[1]
                    new = insert_lines(text, "\r\n", rf"^; move {k + 2}:", ok, "") if k + 1 < legs else None
                    new = new if new is not None else insert_lines(text, "\r\n", r"^END\s*$", ok, "", last=True)
                if new is None:
                    if stem == name:
                        left += ok
                else:
                    text = new
            out[path] = text.encode("ascii")
    return out, left
