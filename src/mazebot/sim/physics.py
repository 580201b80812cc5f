"""One control tick of the base, compiled: accelerations, wheel bias, contacts, odometry, rules.

`advance` runs the physics sub-steps of one tick in numba. Guarantees: the footprint disc never
ends deeper in an obstacle than where it started (a move into one advances to the surface,
then slides the remainder tangentially, else stops); velocities change at most by the
acceleration limits; the contest speed rule is checked on the true geometry every sub-step.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from mazebot.sim.geometry import _point_distance, _point_nearest
from mazebot.sim.odometry import odometry_increment


@numba.njit(cache=True)
def _clip(v: float, lim: float) -> float:  # pragma: no cover - compiled
    return -lim if v < -lim else (lim if v > lim else v)


@numba.njit(cache=True)
def move_disc(x, y, yaw, ds, dyaw, r, w, h, boxes, cyls):  # pragma: no cover - compiled
    """Advance by the arc (ds, dyaw), never deeper into an obstacle: slide, else stop."""
    mid = yaw + 0.5 * dyaw
    dx, dy = ds * math.cos(mid), ds * math.sin(mid)
    nyaw = (yaw + dyaw + math.pi) % (2.0 * math.pi) - math.pi
    floor = min(r, _point_distance(x, y, w, h, boxes, cyls))
    if _point_distance(x + dx, y + dy, w, h, boxes, cyls) >= floor:
        return x + dx, y + dy, nyaw
    lo, hi = 0.0, 1.0
    for _ in range(14):
        f = 0.5 * (lo + hi)
        if _point_distance(x + f * dx, y + f * dy, w, h, boxes, cyls) >= floor:
            lo = f
        else:
            hi = f
    px, py = x + lo * dx, y + lo * dy
    rx, ry = (1.0 - lo) * dx, (1.0 - lo) * dy
    _, b = _point_nearest(px, py, w, h, boxes, cyls)
    ux, uy = math.cos(b), math.sin(b)
    into = rx * ux + ry * uy
    if into > 0:
        sx, sy = rx - into * ux, ry - into * uy
        if _point_distance(px + sx, py + sy, w, h, boxes, cyls) >= floor:
            return px + sx, py + sy, nyaw
    return px, py, nyaw


@numba.njit(cache=True)
def advance(
    state: np.ndarray,  # [x, y, yaw, v, w, odom_x, odom_y, odom_yaw], updated in place
    target_v: float,
    target_w: float,
    n: int,
    h: float,
    acc_lin: float,
    acc_ang: float,
    wheel_sep: float,
    right_scale: float,
    radius: float,
    near_m: float,
    near_v: float,
    max_v: float,
    noise_frac: float,
    drift: float,
    gyro_noise: float,
    z: np.ndarray,  # z: 3n std normals
    aw: float,
    ah: float,
    boxes: np.ndarray,
    cyls: np.ndarray,
    contact_tol: float,
) -> tuple[float, float, float, float, bool, float]:  # pragma: no cover - compiled
    """Returns (min edge, max speed, max depth, contact bearing, contact, violation flag)."""  # fmt: skip
    min_edge, max_speed, depth = 1e18, 0.0, 0.0
    contact, violation, bearing = False, False, 0.0
    half_b = 0.5 * wheel_sep
    for k in range(n):
        state[3] += _clip(target_v - state[3], acc_lin * h)
        state[4] += _clip(target_w - state[4], acc_ang * h)
        left = (state[3] - state[4] * half_b) * h
        right = (state[3] + state[4] * half_b) * h
        true_right = right * right_scale
        ds = 0.5 * (left + true_right)
        dyaw = (true_right - left) / wheel_sep
        x0, y0, yaw0 = state[0], state[1], state[2]
        x1, y1, yaw1 = move_disc(x0, y0, yaw0, ds, dyaw, radius, aw, ah, boxes, cyls)
        state[0], state[1], state[2] = x1, y1, yaw1
        dyaw_true = (yaw1 - yaw0 + math.pi) % (2.0 * math.pi) - math.pi
        state[5], state[6], state[7] = odometry_increment(
            state[5], state[6], state[7], left, right, dyaw_true, h, noise_frac, drift,
            gyro_noise, z[3 * k], z[3 * k + 1], z[3 * k + 2],
        )  # fmt: skip
        d, bearing = _point_nearest(x1, y1, aw, ah, boxes, cyls)
        edge = d - radius
        depth = max(depth, -edge)
        contact = edge <= contact_tol
        speed = math.hypot(x1 - x0, y1 - y0) / h
        min_edge = min(min_edge, edge)
        max_speed = max(max_speed, speed)
        limit = near_v if edge < near_m else max_v
        if speed > limit + 1e-6:
            violation = True
    return min_edge, max_speed, depth, bearing, contact, violation
