"""A tiny synthetic world for SLAM tests: wall segments, exact ray casting, drifting odometry."""

from __future__ import annotations

import itertools
import math

import numpy as np

from mazebot.msgs import LaserScan, Pose2D
from mazebot.slam.log import RecordedLog

# an 8 x 6 m room with an inner wall and a pillar, corners at (-1, -1)
WALLS = np.array(
    [
        [-1, -1, 7, -1], [7, -1, 7, 5], [7, 5, -1, 5], [-1, 5, -1, -1],
        [2, 1.5, 2, 5], [4.5, -1, 4.5, 2.0], [5.5, 3.5, 6.0, 3.5], [6.0, 3.5, 6.0, 4.0],
    ],
    dtype=float,
)  # fmt: skip


def cast(
    pose: Pose2D, angles: np.ndarray, max_range: float, walls: np.ndarray = WALLS
) -> np.ndarray:
    """Exact ranges from a laser at `pose` to `walls` (rows x0 y0 x1 y1; inf when nothing within
    max_range)."""
    dx, dy = np.cos(pose.yaw_rad + angles), np.sin(pose.yaw_rad + angles)
    ax, ay, bx, by = walls.T
    ex, ey = bx - ax, by - ay
    den = dx[:, None] * ey[None, :] - dy[:, None] * ex[None, :]
    wx, wy = ax[None, :] - pose.x_m, ay[None, :] - pose.y_m
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (wx * ey[None, :] - wy * ex[None, :]) / den
        u = (wx * dy[:, None] - wy * dx[:, None]) / den
    t = np.where((np.abs(den) > 1e-12) & (t > 0) & (u >= 0) & (u <= 1), t, np.inf)
    r = t.min(axis=1)
    return np.where(r <= max_range, r, np.inf)


def scan_at(pose: Pose2D, stamp: float, beams: int = 181, fov: float = math.pi, noise: float = 0.0,
            rng: np.random.Generator | None = None, max_range: float = 20.0,
            walls: np.ndarray = WALLS) -> LaserScan:  # fmt: skip
    a0 = -fov / 2
    inc = fov / (beams - 1)
    ang = a0 + inc * np.arange(beams)
    r = cast(pose, ang, max_range, walls)
    if noise and rng is not None:
        r = r + rng.normal(0, noise, beams)
    return LaserScan(stamp, a0, a0 + inc * (beams - 1), inc, 0.1, max_range, r.astype(np.float32))


def path(n: int) -> list[Pose2D]:
    """A loop through the room (n poses, ~0.13 m apart); it turns on the spot at the corners."""
    way = [
        (0.0, 0.0),
        (3.3, 0.0),
        (3.3, 3.0),
        (5.8, 3.0),
        (5.8, 0.5),
        (3.3, 0.3),
        (0.5, 0.3),
        (0.5, 3.5),
        (1.2, 4.0),
    ]
    poses: list[tuple[float, float, float]] = [(0.0, 0.0, 0.0)]
    yaw = 0.0
    for (x0, y0), (x1, y1) in itertools.pairwise(way):
        head = math.atan2(y1 - y0, x1 - x0)
        turn = (head - yaw + math.pi) % (2 * math.pi) - math.pi
        k = math.ceil(abs(turn) / 0.15)
        poses += [(x0, y0, yaw + turn * (j + 1) / k) for j in range(k)]
        yaw = head
        m = max(1, round(math.dist((x0, y0), (x1, y1)) / 0.13))
        poses += [(x0 + (x1 - x0) * j / m, y0 + (y1 - y0) * j / m, yaw) for j in range(1, m + 1)]
    idx = np.linspace(0, len(poses) - 1, n).round().astype(int)
    return [Pose2D(*poses[i]) for i in idx]


def drifting_odometry(truth: list[Pose2D], yaw_bias: float, scale: float) -> list[Pose2D]:
    """Odometry that integrates the true increments with a heading bias per metre and a scale."""
    out = [truth[0]]
    for a, b in itertools.pairwise(truth):
        d = b.relative_to(a)
        dist = math.hypot(d.x_m, d.y_m)
        out.append(
            out[-1].compose(Pose2D(d.x_m * scale, d.y_m * scale, d.yaw_rad + yaw_bias * dist))
        )
    return out


def make_log(n: int = 160, yaw_bias: float = 0.06, scale: float = 1.02, seed: int = 0,
             beams: int = 181, fov: float = math.pi) -> tuple[RecordedLog, list[Pose2D]]:  # fmt: skip
    rng = np.random.default_rng(seed)
    truth = path(n)
    odom = drifting_odometry(truth, yaw_bias, scale)
    scans = tuple(scan_at(p, 0.2 * i, beams, fov, 0.01, rng) for i, p in enumerate(truth))
    stamps = np.array([0.2 * i for i in range(n)])
    xy = np.array([[p.x_m, p.y_m, p.yaw_rad] for p in odom])
    return RecordedLog("synthetic", scans, stamps, xy, Pose2D()), truth
