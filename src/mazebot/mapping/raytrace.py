"""Log-odds ray casting into a grid (numba): every valid beam clears its cells and marks its end.

`integrate_scan` walks each beam from the laser origin with an exact grid traversal
(Amanatides & Woo), subtracting `miss` from every cell it crosses and adding `hit` to the cell
of the end point, clamped to ±`clamp`. Non-finite ranges are skipped; beams flagged as
"no return" (`hit_mask` False) clear free space up to their length without marking a hit.
"""

from __future__ import annotations

import math

import numba
import numpy as np


@numba.njit(cache=True, inline="always")
def _cell(v: float, occ: float, free: float) -> int:  # pragma: no cover - compiled
    if v > occ:
        return 100
    if v < free:
        return 0
    return -1


@numba.njit(cache=True)
def integrate_scan(
    log_odds: np.ndarray,
    origin_x_m: float,
    origin_y_m: float,
    resolution_m: float,
    laser_x_m: float,
    laser_y_m: float,
    laser_yaw_rad: float,
    angles_rad: np.ndarray,
    ranges_m: np.ndarray,
    hit_mask: np.ndarray,
    hit: float,
    miss: float,
    clamp: float,
    data: np.ndarray,
    occ_threshold: float,
    free_threshold: float,
) -> int:  # pragma: no cover - compiled
    """Fold one scan into `log_odds` in place; returns how many beams were used.

    `data` (int8, same shape) is kept equal to the thresholded map (−1/0/100) for every cell
    touched, so callers never re-threshold the whole grid.
    """
    h, w = log_odds.shape
    used = 0
    gx0 = (laser_x_m - origin_x_m) / resolution_m
    gy0 = (laser_y_m - origin_y_m) / resolution_m
    for k in range(ranges_m.shape[0]):
        r = ranges_m[k]
        if not math.isfinite(r) or r <= 0.0:
            continue
        used += 1
        a = laser_yaw_rad + angles_rad[k]
        dx, dy = math.cos(a), math.sin(a)
        gx1 = gx0 + dx * r / resolution_m
        gy1 = gy0 + dy * r / resolution_m
        cx, cy = int(math.floor(gx0)), int(math.floor(gy0))
        ex, ey = int(math.floor(gx1)), int(math.floor(gy1))
        step_x = 1 if dx > 0 else -1
        step_y = 1 if dy > 0 else -1
        t_dx = abs(1.0 / dx) if abs(dx) > 1e-12 else 1e30
        t_dy = abs(1.0 / dy) if abs(dy) > 1e-12 else 1e30
        t_mx = ((cx + 1 - gx0) if dx > 0 else (gx0 - cx)) * t_dx
        t_my = ((cy + 1 - gy0) if dy > 0 else (gy0 - cy)) * t_dy
        n_steps = abs(ex - cx) + abs(ey - cy)
        for _ in range(n_steps):
            if 0 <= cx < w and 0 <= cy < h:
                v = log_odds[cy, cx] - miss
                v = v if v > -clamp else -clamp
                log_odds[cy, cx] = v
                data[cy, cx] = _cell(v, occ_threshold, free_threshold)
            if t_mx < t_my:
                t_mx += t_dx
                cx += step_x
            else:
                t_my += t_dy
                cy += step_y
        if 0 <= ex < w and 0 <= ey < h:
            if hit_mask[k]:
                v = log_odds[ey, ex] + hit
                v = v if v < clamp else clamp
            else:
                v = log_odds[ey, ex] - miss
                v = v if v > -clamp else -clamp
            log_odds[ey, ex] = v
            data[ey, ex] = _cell(v, occ_threshold, free_threshold)
    return used
