"""How an emitted file is compared with its golden file.

Programs and texts (``.pac``, ``.pcs``, ``.src``, ``.dat``, ``.mod``, ``.ls``, ``README.txt``, ...)
byte for byte: what a controller reads must not change. Numeric tables (``.csv``) value by value:
the same header, the same rows, the same text cells, and every number within

    |got - golden| <= ABS_TOL + REL_TOL * |golden|

because the last printed digit of a float is not a property of gen2pac: it differs between CPUs,
OpenBLAS kernels and numpy's SIMD paths (an AMD EPYC gave 0.48707326 where the golden file has
0.48707327, 8th decimal of a joint acceleration in rad/s^2). The bars are a hundred units of the
8th decimal (joint values) and one unit of the 6th (times, torques); any change of the planner or
an emitter moves the numbers by far more.
"""

from __future__ import annotations

import csv
import io
import math

ABS_TOL = 1e-6
REL_TOL = 1e-6
NUMERIC_SUFFIXES = (".csv",)


def _number(cell: str) -> float | None:
    try:
        value = float(cell)
    except ValueError:
        return None
    return value if math.isfinite(value) else None


def table_difference(got: bytes, golden: bytes) -> str | None:
    """None if the two CSV tables are the same within the tolerance, else the first difference in words."""
    lines_got, lines_golden = got.count(b"\n"), golden.count(b"\n")
    if lines_got != lines_golden or got.endswith(b"\r\n") != golden.endswith(b"\r\n"):
        return f"{lines_got} lines against the golden file's {lines_golden} (or other line endings)"
    rows_got = list(csv.reader(io.StringIO(got.decode())))
    rows_golden = list(csv.reader(io.StringIO(golden.decode())))
    for i, (a, b) in enumerate(zip(rows_got, rows_golden), start=1):
        if len(a) != len(b):
            return f"line {i}: {len(a)} cells against {len(b)}"
        for j, (x, y) in enumerate(zip(a, b), start=1):
            if x == y:
                continue
            fx, fy = _number(x), _number(y)
            if fx is None or fy is None:
                return f"line {i}, cell {j}: {x!r} against {y!r}"
            if abs(fx - fy) > ABS_TOL + REL_TOL * abs(fy):
                return f"line {i}, cell {j}: {x} against {y} (beyond {ABS_TOL:g} + {REL_TOL:g} x |value|)"
    return None


def difference(name: str, got: bytes, golden: bytes) -> str | None:
    """None if ``got`` matches its golden file by the rule of its kind (module docstring)."""
    if got == golden:
        return None
    if name.endswith(NUMERIC_SUFFIXES):
        return table_difference(got, golden)
    return "differs byte for byte (a program or text)"
