"""Two geometric choices of `nbv`'s motion, pure functions of the plan and the pose.

- `sweep_angle`: on arrival at a viewpoint, the in-place turn that brings every direction with
  unknown in sight into the 60° view, the shorter way round;
- `clear_chord`: the pure-pursuit target, the farthest route point whose straight chord from the
  robot keeps the route's own clearance beside it, so that pursuit never cuts the corner round a
  wall end nor leaves the middle of a narrow gap.
"""

from __future__ import annotations

import math

import numpy as np

from mazebot.explore.nbv_plan import ViewPlan
from mazebot.msgs import wrap_angle


def sweep_angle(gains: np.ndarray, yaw_rad: float, fov_half_rad: float) -> float:
    """The signed in-place rotation (rad) that brings every direction with a gain into view,
    turning the shorter way; 0 when all are in view already. `gains[k]` is for world angle
    k·2π/len(gains)."""
    n = len(gains)
    ks = np.flatnonzero(gains > 0)
    if len(ks) == 0:
        return 0.0
    rel = np.array([wrap_angle(k * 2 * math.pi / n - yaw_rad) for k in ks])
    out = np.abs(rel) > fov_half_rad
    if not out.any():
        return 0.0
    ccw = float(np.max(np.mod(rel[out], 2 * math.pi))) - fov_half_rad
    cw = float(np.max(np.mod(-rel[out], 2 * math.pi))) - fov_half_rad
    return ccw if ccw <= cw else -cw


def clear_chord(
    plan: ViewPlan,
    x_m: float,
    y_m: float,
    pts: np.ndarray,
    k: int,
    j: int,
    c_now_m: float,
    lethal_m: float,
) -> int:
    """The farthest route point in `pts[k+1..j]` whose straight chord from the robot keeps,
    at every sample, the clearance of the route where it passes beside it (the nearest route
    point up to the chord's end; 2 cm slack), never asking more than the robot's own clearance
    now nor less than lethal_m: pure pursuit must neither cut the corner round a wall end nor
    leave the middle of a gap the route keeps to (a 0.46 m gap leaves 2.6 cm a side)."""
    seg = pts[k : j + 1]
    cl = np.array([plan.obstacle_clearance_at(float(x), float(y)) for x, y in seg])
    cap = max(c_now_m, lethal_m)
    for jj in range(j, k, -1):
        ex, ey = float(pts[jj, 0]) - x_m, float(pts[jj, 1]) - y_m
        n = int(math.hypot(ex, ey) / 0.025)
        upto = seg[: jj - k + 1]
        ok = True
        for i in range(2, n + 1):
            sx, sy = x_m + ex * i / n, y_m + ey * i / n
            near = int(np.argmin((upto[:, 0] - sx) ** 2 + (upto[:, 1] - sy) ** 2))
            if plan.obstacle_clearance_at(sx, sy) < min(float(cl[near]) - 0.02, cap):
                ok = False
                break
        if ok:
            return jj
    return min(k + 1, len(pts) - 1)
