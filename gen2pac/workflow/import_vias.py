"""How long ``gen2pac import`` will plan a move with many via points, said before it starts.

Measured with ``bench/import_vias.py`` (one move through N pass points on an arc, VS-6556G, one
process, 4 intervals per segment, this project's 2-core machine under load, 2026-12-23): 19.1 s at
N = 10, 59.5 s at 20, 446 s at 40. Planning grows faster than N (every segment is planned on its
own, then the whole path together, whose problem grows with N): the least-squares power law
through the three, t = 0.088 N^2.27 s, is the estimate; a faster machine divides it, the shape
stays.
"""

from __future__ import annotations

PLAN_S_COEFF = 0.088  # s, bench/import_vias.py (module docstring)
PLAN_S_POWER = 2.27
WARN_AFTER_S = 60.0  # warn when a move alone is estimated to plan for longer than this


def plan_estimate_s(vias: int) -> float:
    """The estimated planning time of one move through ``vias`` via points, s (module docstring)."""
    return PLAN_S_COEFF * max(vias, 1) ** PLAN_S_POWER


def _duration(s: float) -> str:
    if s < 120:
        return f"{s:.0f} s"
    if s < 7200:
        return f"{s / 60:.0f} min"
    if s < 172800:
        return f"{s / 3600:.0f} h"
    return f"{s / 86400:.0f} days"


def many_vias_warning(legs, free_via: bool) -> str | None:
    """One line when a move has so many via points that planning it takes long: the estimate and
    what makes it short (``--free-via``); None otherwise (or with ``--free-via``)."""
    if free_via:
        return None
    worst = max(range(len(legs)), key=lambda k: len(legs[k].vias))
    n = len(legs[worst].vias)
    est = sum(plan_estimate_s(len(leg.vias)) for leg in legs if leg.vias)
    if plan_estimate_s(n) <= WARN_AFTER_S:
        return None
    return (f"warning: move {worst + 1} ({legs[worst].start_name} -> {legs[worst].goal_name}) has {n} via points: "
            f"planning takes about {_duration(est)} on one process (measured: about 0.09 N^2.3 s for N via points, "
            "bench/import_vias.py); --free-via lets the planner drop them (minutes become seconds), Ctrl-C stops")
