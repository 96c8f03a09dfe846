"""Interrupts at random moments: Ctrl-C (SIGINT to the process group), two Ctrl-C 0.2 s apart, and
SIGTERM to the command alone, sent to a real ``gen2pac plan --job`` (the golden cell job, 7 moves)
or ``gen2pac import`` (a 16-motion KRL program) planning on the pool (``--jobs 2``). Counts what
tests/cli/test_interrupts.py asserts per run: exit code (130 / 143), one ``error:`` line and no
traceback text, no process of the command left, all of them gone within 1.5 s of the signal.

    python bench/interrupts.py                       # 27 runs of plan --job, this checkout's gen2pac
    python bench/interrupts.py --max-delay 7         # signals up to 7 s in (a busy machine plans slower)
    python bench/interrupts.py --command import --runs 18 --max-delay 15
    python bench/interrupts.py --tree /tmp/old       # another tree's code (python -m gen2pac.cli there),
                                                     # e.g. `git archive 35ccce7 | tar -x -C /tmp/old`
"""

from __future__ import annotations

import argparse
import random
import signal
import sys
import tempfile
from collections import Counter
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "tests"))
sys.path.insert(0, str(HERE.parent / "tests" / "cli"))
from test_interrupts import GRACE_S, IMPORT, interrupt  # noqa: E402

KINDS = {"Ctrl-C": (signal.SIGINT, True, None), "Ctrl-C twice": (signal.SIGINT, True, 0.2),
         "SIGTERM": (signal.SIGTERM, False, None)}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=27)
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--command", choices=["plan", "import"], default="plan")
    ap.add_argument("--max-delay", type=float, default=5.0, help="latest signal, s after the start (>= 0.5)")
    ap.add_argument("--tree", type=Path, help="run this tree's code with python -m gen2pac.cli")
    a = ap.parse_args()
    rng = random.Random(a.seed)
    extra = {} if a.command == "plan" else {"what": IMPORT}
    if a.tree is not None:
        extra.update(exe=(sys.executable, "-m", "gen2pac.cli"), cwd=a.tree)
    rows: dict[str, Counter] = {k: Counter() for k in KINDS}
    worst = {k: 0.0 for k in KINDS}
    for i in range(a.runs):
        kind = rng.choice(list(KINDS))
        sig, group, twice = KINDS[kind]
        delay = rng.uniform(0.5, a.max_delay)
        code, elapsed, err, left = interrupt(Path(tempfile.mkdtemp()), delay, sig, group=group, twice=twice, **extra)
        lines = [ln for ln in err.splitlines() if ln.strip()]
        if elapsed < 0:  # the command ended before the signal: not an interrupt
            rows[kind]["ended before the signal"] += 1
            print(f"{i:3d} {kind:13} at {delay:5.2f} s: ended before it (exit {code})", file=sys.stderr)
            continue
        want = 130 if sig == signal.SIGINT else 143
        c = rows[kind]
        c["interrupted"] += 1
        c["hung (30 s)"] += code is None
        c["process left"] += bool(left)
        c["traceback text"] += "Traceback" in err or "Process " in err
        c["no line"] += not any(ln.startswith("error: ") for ln in lines)
        c[f"exit {code}"] += 1
        clean = code == want and not left and len(lines) == 1 and lines[0].startswith("error: ") and elapsed < GRACE_S
        c["clean"] += clean
        if code is not None:
            worst[kind] = max(worst[kind], elapsed)
        print(f"{i:3d} {kind:13} at {delay:5.2f} s: exit {code}, {elapsed:5.2f} s, "
              f"{'clean' if clean else lines[:2]}{'; left: ' + ', '.join(left) if left else ''}", file=sys.stderr)
    keys = ["interrupted", "clean", "traceback text", "no line", "process left", "hung (30 s)",
            "ended before the signal"]
    exits = sorted({k for c in rows.values() for k in c if k.startswith("exit ")})
    print(f"\n{a.command}, {a.runs} runs (seed {a.seed}, signals 0.5 .. {a.max_delay:g} s after the start)"
          f"{'' if a.tree is None else f', code of {a.tree}'}\n")
    print("| signal | " + " | ".join(keys + exits) + " | slowest end (s) |")
    print("|---" * (len(keys) + len(exits) + 2) + "|")
    for kind, c in rows.items():
        print(f"| {kind} | " + " | ".join(str(c[k]) for k in keys + exits) + f" | {worst[kind]:.2f} |")


if __name__ == "__main__":
    main()
