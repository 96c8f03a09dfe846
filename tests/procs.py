"""The live processes of a process group or of a parent, read from /proc (Linux), for the tests
that check that no worker process is left behind."""

from __future__ import annotations

import os
from pathlib import Path


def live(*, group: int | None = None, parent: int | None = None) -> list[str]:
    """'pid state command' of every process (not zombie) in process group ``group`` or child of ``parent``."""
    found = []
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            stat = Path(f"/proc/{entry}/stat").read_text()
        except OSError:
            continue
        fields = stat[stat.rindex(")") + 2:].split()  # state, ppid, pgrp, ...
        if fields[0] != "Z" and (int(fields[2]) == group or int(fields[1]) == parent):
            found.append(f"{entry} {fields[0]} {stat[stat.index('(') + 1:stat.rindex(')')]}")
    return found
