"""How planning time grows with a move's via points (gen2pac import of a long pass chain).

A DENSO program of one move through N pass points (``MOVE P, @P`` on an arc of J1 and J2, not on
the straight joint-space line), read by ``gen2pac import`` and planned on one process with the
import's default intervals (about 40 a move, at least 4 per segment). Prints N, the wall time of
the plan and the time per via point, as a markdown table; the power law fitted to them
(seconds = c N^p, least squares on the logarithms) is what
``gen2pac import`` uses for its warning (workflow/import_vias.py).

    python bench/import_vias.py              # N = 10, 20, 40: about 9 min on a loaded 2-core machine
    python bench/import_vias.py --vias 10,20
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse  # noqa: E402
import math  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402


def chain_program(n: int) -> str:
    """One exact start, ``n`` pass points on an arc, one exact goal (PAC)."""
    pts = []
    for k in range(n + 2):
        s = k / (n + 1)
        pts.append((-60 + 120 * s, 20 * math.sin(math.pi * s), 90 - 20 * math.sin(math.pi * s), 0, 60, 0))
    lines = ["PROGRAM CHAIN"] + [f"  J{k} = ({', '.join(f'{x:.3f}' for x in p)})" for k, p in enumerate(pts)]
    lines += ["  MOVE P, @E J0"] + [f"  MOVE P, @P J{k}" for k in range(1, n + 1)] + [f"  MOVE P, @E J{n + 1}", "END"]
    return "\n".join(lines) + "\n"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--vias", default="10,20,40")
    ap.add_argument("--robot", default="vs6556g")
    args = ap.parse_args()
    from gen2pac.model.robot import load_robot
    from gen2pac.workflow.importer import read_import
    from gen2pac.workflow.plan import plan_job

    robot = load_robot(name=args.robot)
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for n in (int(x) for x in args.vias.split(",")):
            path = Path(tmp) / "CHAIN.pac"
            path.write_text(chain_program(n))
            imp = read_import(path, robot)
            t0 = time.perf_counter()
            plan_job(imp.job, jobs=1)
            rows.append((n, imp.job.settings.intervals, time.perf_counter() - t0))
            print(f"  N = {n}: {rows[-1][2]:.1f} s", flush=True)
    n, s = np.array([r[0] for r in rows], float), np.array([r[2] for r in rows])
    p, log_c = np.polyfit(np.log(n), np.log(s), 1)
    print("\n| via points | intervals per segment | plan, s | s per via |\n|---:|---:|---:|---:|")
    for (k, iv, t) in rows:
        print(f"| {k} | {iv} | {t:.1f} | {t / k:.3f} |")
    print(f"\nfit: seconds = {np.exp(log_c):.3f} N^{p:.2f}")


if __name__ == "__main__":
    main()
