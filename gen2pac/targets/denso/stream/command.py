"""The controller's command limits on streamed setpoints: the framed sequence, its check, the ramps.

An RC8 in b-CAP slave mode checks every setpoint it takes against a per-axis command speed and
command acceleration limit (DENSO, *Specifications of b-CAP Communication for RC8* v1.0.1, section
4.7: 0x8420405n / 0x8420404n, slave mode released), computed as the controller sees the points:
``(q[k+1] - q[k]) / T`` and ``(q[k+1] - 2 q[k] + q[k-1]) / T^2`` (T: the control period, 8 ms).

- :func:`framed`: what is sent: ``START_COPIES`` copies of the start position first (the
  controller's buffer filled with the position it stands at, as start-jsk/denso
  ``denso_controller/src/main.cpp`` ``bCapFillBuffer`` does with 4 copies of ``CurJnt``, and as
  DENSORobot/denso_robot_ros ``denso_robot_control/src/denso_robot_hw.cpp`` starts from the read
  position), the trajectory, and its final point repeated ``END_REPEATS`` times (section 4.4: to
  stop, send the same point at least twice).
- :func:`first_excess` / :func:`peak_use`: the check, on exactly those points.
- :func:`stop_ramp`: from the last sent position and velocity to rest with every axis's
  deceleration within ``RAMP_MARGIN`` of its limit (all axes stop together, along the last
  velocity), for a stream stopped early (Ctrl-C, a late reply, an error of ours).
- :func:`approach`: a rest-to-rest move between two nearby positions within the limits (the
  measured position after the exact move to the start, to the trajectory's first point).

Pure Python on lists of controller degrees (the session uses it; ``gen2pac --help`` stays cheap).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

START_COPIES = 4  # copies of the measured start position sent first (start-jsk/denso bCapFillBuffer: 4)
END_REPEATS = 2  # the final point is sent 1 + END_REPEATS times (b-CAP guide 4.4: at least twice)
RAMP_MARGIN = 0.95  # a stop ramp or an approach uses at most 95 % of each command acceleration limit
RANGE_MARGIN = 0.995  # a stop ramp that would end outside the range at 95 % brakes at 99.5 % (plans keep 99 %)


@dataclass(frozen=True)
class CommandLimits:
    """Per-axis command limits (controller deg/s, deg/s^2; None: not given) and the period T (s)."""

    speed: tuple | None
    accel: tuple | None
    period: float
    source: str = "robot.toml"
    estimated: bool = False

    @property
    def label(self) -> str:
        return self.source + (", ESTIMATED" if self.estimated else "")


def framed(points: Sequence[Sequence[float]], start: Sequence[float] | None = None) -> list[list[float]]:
    """``START_COPIES`` x ``start`` (default: the first point), the points, the last point
    ``END_REPEATS`` more times."""
    pts = [list(map(float, p)) for p in points]
    first = list(map(float, start)) if start is not None else pts[0]
    return [list(first) for _ in range(START_COPIES)] + pts + [list(pts[-1]) for _ in range(END_REPEATS)]


def _uses(points, limits: CommandLimits):
    """Yield (kind, k, j, value, limit): for every step k (the setpoint k, 0-based, whose arrival
    makes it), the speed (q[k] - q[k-1]) / T and the acceleration (q[k] - 2 q[k-1] + q[k-2]) / T^2."""
    T = limits.period
    for k in range(1, len(points)):
        a, b = points[k - 1], points[k]
        for j in range(min(len(a), len(limits.speed or limits.accel or ()))):
            if limits.speed is not None:
                yield "speed", k, j, (b[j] - a[j]) / T, limits.speed[j]
            if limits.accel is not None and k >= 2:
                z = points[k - 2]
                yield "acceleration", k, j, (b[j] - 2 * a[j] + z[j]) / (T * T), limits.accel[j]


def first_excess(points, limits: CommandLimits, rel: float = 1e-9):
    """The largest use over 1 of any limit, as (kind, k, j, value, limit), or None if none is over."""
    worst = None
    for kind, k, j, value, limit in _uses(points, limits):
        use = abs(value) / limit
        if use > 1 + rel and (worst is None or use > abs(worst[3]) / worst[4]):
            worst = (kind, k, j, value, limit)
    return worst


def peak_use(points, limits: CommandLimits) -> dict:
    """{"speed": (use, j), "acceleration": (use, j)}: the highest fraction of a limit and its axis."""
    out = {"speed": (0.0, 0), "acceleration": (0.0, 0)}
    for kind, _k, j, value, limit in _uses(points, limits):
        use = abs(value) / limit
        if use > out[kind][0]:
            out[kind] = (use, j)
    return out


def stop_ramp(prev: Sequence[float], last: Sequence[float], limits: CommandLimits,
              range_deg: tuple | None = None) -> list[list[float]]:
    """Points after ``last`` that bring the motion (velocity ``(last - prev) / T``) to rest: every
    axis's speed falls linearly to 0 in the same number of periods, the fewest that keep each
    axis's deceleration within ``RAMP_MARGIN`` of its limit. Ends with the rest point (not
    repeated); empty when already at rest. With ``range_deg`` (lo, hi per axis): where that ramp
    would end outside the range, the ramp at ``RANGE_MARGIN`` of the limit (plans brake at up to
    99 %, so from a point of the plan this stops before the plan would); whether that is inside is for the caller to check
    (``ramps.check_stop_ramps`` does, before anything is streamed)."""
    ramp = _ramp(prev, last, limits, RAMP_MARGIN)
    if range_deg is not None and ramp and not _inside(ramp[-1], range_deg):
        return _ramp(prev, last, limits, RANGE_MARGIN)
    return ramp


def _inside(point: Sequence[float], range_deg: tuple) -> bool:
    lo, hi = range_deg
    return all(lo[j] - 1e-6 <= point[j] <= hi[j] + 1e-6 for j in range(len(point)))


def _ramp(prev: Sequence[float], last: Sequence[float], limits: CommandLimits, margin: float) -> list[list[float]]:
    """Every axis's speed falls by the same fraction ``1 / r`` of the last velocity each period, ``r``
    the most periods any axis needs at ``margin`` of its limit (the binding axis brakes at exactly
    that deceleration), to 0 at the first step where it would cross 0: the shortest synchronised
    ramp within the margin. The last step is the rest point."""
    T = limits.period
    dof = len(last)
    v = [(last[j] - prev[j]) / T for j in range(dof)]
    r = 0.0
    for j in range(dof):
        if abs(v[j]) < 1e-12:
            continue
        a = limits.accel[j] * margin if limits.accel is not None and j < len(limits.accel) else math.inf
        r = max(r, abs(v[j]) / (a * T) if math.isfinite(a) else 1.0)
    n = math.ceil(r - 1e-9) if r > 0 else 0
    out, q = [], list(map(float, last))
    for i in range(1, n + 1):
        f = max(1.0 - i / r, 0.0)
        q = [q[j] + v[j] * f * T for j in range(dof)]
        out.append(list(q))  # the n-th step has speed 0: the rest point
    return out


def approach(a: Sequence[float], b: Sequence[float], limits: CommandLimits) -> list[list[float]]:
    """Rest-to-rest points from ``a`` (excluded) to ``b`` (included): a smooth (quintic) profile
    over the fewest periods whose speeds and accelerations stay within ``RAMP_MARGIN`` of the
    limits, checked on the points themselves."""
    d = [b[j] - a[j] for j in range(len(a))]
    scaled = CommandLimits(
        None if limits.speed is None else tuple(x * RAMP_MARGIN for x in limits.speed),
        None if limits.accel is None else tuple(x * RAMP_MARGIN for x in limits.accel),
        limits.period,
    )
    for n in range(1, 10000):
        pts = []
        for i in range(1, n + 1):
            u = i / n
            s = u ** 3 * (10 - 15 * u + 6 * u * u)
            pts.append([a[j] + d[j] * s for j in range(len(a))])
        seq = [list(a), list(a)] + pts + [list(b), list(b)]
        if first_excess(seq, scaled) is None:
            return pts
    raise ValueError("no approach within the command limits")  # unreachable for finite limits
