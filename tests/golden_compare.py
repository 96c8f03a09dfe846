"""How an emitted file is compared with its golden file.

Programs and texts (``.pac``, ``.pcs``, ``.src``, ``.dat``, ``.mod``, ``.ls``, ``README.txt``, ...)
byte for byte: what a controller reads must not change. Numeric tables (``.csv``) value by value:
the same header, the same rows, the same text cells, and every number within; ``plan.json`` the
same way: the same keys, lists of the same length, the same strings and booleans, numbers within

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
import json
import math

ABS_TOL = 1e-6
REL_TOL = 1e-6
NUMERIC_SUFFIXES = (".csv",)
JSON_SUFFIXES = (".json",)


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
            if not _close(fx, fy):
                return f"line {i}, cell {j}: {x} against {y} (beyond {ABS_TOL:g} + {REL_TOL:g} x |value|)"
    return None


def _close(x: float, y: float) -> bool:
    return abs(x - y) <= ABS_TOL + REL_TOL * abs(y)


def json_difference(got, golden, where: str = "") -> str | None:
    """None if two parsed JSON values agree within the tolerance, else the first difference and its key path."""
    if isinstance(golden, bool) or isinstance(got, bool) or not (
            isinstance(golden, (int, float)) and isinstance(got, (int, float))):
        if type(got) is not type(golden):
            return f"{where or 'top'}: {type(got).__name__} against {type(golden).__name__}"
    if isinstance(golden, dict):
        if sorted(got) != sorted(golden):
            return f"{where or 'top'}: keys {sorted(set(got) ^ set(golden))} differ"
        for k in golden:
            why = json_difference(got[k], golden[k], f"{where}.{k}" if where else k)
            if why:
                return why
        return None
    if isinstance(golden, list):
        if len(got) != len(golden):
            return f"{where}: {len(got)} items against {len(golden)}"
        for i, (a, b) in enumerate(zip(got, golden)):
            why = json_difference(a, b, f"{where}[{i}]")
            if why:
                return why
        return None
    if isinstance(golden, (int, float)) and not isinstance(golden, bool):
        return None if _close(got, golden) else f"{where}: {got} against {golden}"
    return None if got == golden else f"{where}: {got!r} against {golden!r}"


def difference(name: str, got: bytes, golden: bytes) -> str | None:
    """None if ``got`` matches its golden file by the rule of its kind (module docstring)."""
    if got == golden:
        return None
    if name.endswith(NUMERIC_SUFFIXES):
        return table_difference(got, golden)
    if name.endswith(JSON_SUFFIXES):
        return json_difference(json.loads(got), json.loads(golden))
    return "differs byte for byte (a program or text)"
