"""The measured cycle of `gen2pac stream` when the controller's replies come late: the default move
of the VS-6556G streamed to the fake RC8 of the tests (127.0.0.1 only, an 8 ms clock), its replies
on time and each delayed by 5, 10 and 20 ms, with and without the default stop after 5 late replies.

    python bench/stream.py

Each row: the measured total, the measured reply-to-reply cycle (median, worst), the number of late
replies (more than 1.5 periods after the previous one), whether the summary warned, and how the
run ended. Timing figures of a shared PC: read the medians, not the last digit.
"""

from __future__ import annotations

import re
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "bench"))
sys.path.insert(0, str(ROOT / "tests"))
from common import code_version  # noqa: E402

from bcap_server import LOCALHOST, FakeRC8, Faults  # noqa: E402
from click.testing import CliRunner  # noqa: E402

from gen2pac.cli import main  # noqa: E402

START = [-90.0, -90.0, 0.0, 0.0, 0.0, 0.0]  # the VS-6556G's default move starts here
CASES = [(0.0, "5"), (0.005, "5"), (0.010, "5"), (0.020, "1000000"), (0.020, "5")]


def run(folder: Path, late_s: float, max_late: str) -> str:
    faults = Faults(slow_from=1, slow_by=late_s) if late_s else Faults()
    with FakeRC8(START, period=0.008, faults=faults) as srv:
        r = CliRunner().invoke(main, ["stream", str(folder), "--host", LOCALHOST, "--port", str(srv.port), "--yes",
                                      "--timeout", "1000", "--max-late", max_late])
        srv.wait_idle()
    out = r.output
    m = re.search(r"in ([\d.]+) s measured \(measured reply-to-reply cycle median ([\d.]+) ms, worst ([\d.]+) ms "
                  r"\(planned 8 ms; (\d+) replies", out)
    if m:
        total, med, worst, late = m.groups()
        end = f"done, {len(srv.taken)} setpoints taken"
    else:
        total = med = worst = late = "-"
        stop = re.search(r"stopped at setpoint (\d+) of (\d+)", out)
        end = f"stopped at {stop.group(1)} of {stop.group(2)}, exit {r.exit_code}" if stop else out.strip()[:80]
    warned = "yes" if "replies lagged" in out else "no"
    return f"| {1000 * late_s:.0f} ms | {max_late} | {total} | {med} | {worst} | {late} | {warned} | {end} |"


def main_() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp) / "project"
        subprocess.run([sys.executable, "-m", "gen2pac", "plan", "--robot", "vs6556g", "--target", "denso-rc8",
                        "--out", str(folder)], check=True, capture_output=True)
        print(f"code {code_version()}; the VS-6556G's default move, planned 1.368 s, 178 setpoints")
        print()
        print("| each reply late by | --max-late | total s (measured) | median ms | worst ms | late replies | warned "
              "| end |")
        print("|---|---|---|---|---|---|---|---|")
        for late_s, max_late in CASES:
            print(run(folder, late_s, max_late))


if __name__ == "__main__":
    main_()
