"""Did the robot move in a way its odometry did not see? Each scan against the one before.

A kidnap moves the robot and leaves the odometry still, so the map check (`mapping.trust`)
sees it only once the map contradicts the scans by more than its tolerance — a robot put
down 0.17 m away (random maze 3, seed 23 of the soak) never did, and drove on at full
speed toward a wall its map placed 0.16 m too far. Two consecutive scans need no map: the
points of the new one, moved into the frame of the last one by the odometry between them,
must lie on the last one's points (the same walls, 0.1 s apart). `ScanContinuity.update`
returns the median distance of the new scan's points to the nearest of the last scan's, over
the points that fall inside the last scan's field of view and range, within 1° of a direction
it had a return in (what it could have seen: not across a NaN/inf burst it had — dropout,
random maze 7, seed 1: a turn through a +inf burst over 31 % of the beams read as a 1.2 m move);
the brain treats a median over `recovery.jump_residual_m` as a pose it has lost.

What it cannot see: a shift along the only walls in view (a corridor seen end-on-less). What it
ignores: a few returns that changed (a ghost, a leg: the median), beams that are not finite
(NaN/inf bursts), a gap between scans (the odometry spans it), odometry that jumped and was
re-anchored (`mazebot.odometry_repair`: the re-anchored pose is what it is given).

Pure: no clock, no I/O.
"""

from __future__ import annotations

import math

import numpy as np

from mazebot.msgs import LaserScan, Pose2D

FOV_MARGIN_RAD = math.radians(2.0)  # points this near the last scan's edge are not judged
RETURN_GAP_RAD = math.radians(1.0)  # ... nor those this far from every return it had


def scan_points(scan: LaserScan, stride: int, mount_x_m: float) -> tuple[np.ndarray, float, float]:
    """(the finite in-range returns of every `stride`-th beam as (n, 2) points in the base
    frame, the scan's first and last beam angle)."""
    r = np.asarray(scan.ranges, dtype=np.float64)
    a = scan.angle_min + scan.angle_increment * np.arange(r.shape[0])
    r, a = r[::stride], a[::stride]
    ok = np.isfinite(r) & (r >= scan.range_min) & (r <= scan.range_max)
    pts = np.column_stack((mount_x_m + r[ok] * np.cos(a[ok]), r[ok] * np.sin(a[ok])))
    last = scan.angle_min + scan.angle_increment * max(len(scan.ranges) - 1, 0)
    return pts, float(scan.angle_min), float(last)


def residual_m(
    prev: np.ndarray,
    cur: np.ndarray,
    moved: Pose2D,
    fov: tuple[float, float],
    range_max_m: float,
    mount_x_m: float,
    min_points: int,
) -> float | None:
    """Median distance from the points `cur` (base frame now), moved by `moved` (now in the
    frame of the last scan), to the nearest of `prev`; over those inside the last scan's field
    of view `fov` and range, near a direction it had a return in. None with fewer than
    `min_points` of them, or of `prev` (a scan mostly NaN says too little to compare with)."""
    if len(prev) < min_points or len(cur) < min_points:
        return None
    c, s = math.cos(moved.yaw_rad), math.sin(moved.yaw_rad)
    x = moved.x_m + c * cur[:, 0] - s * cur[:, 1]
    y = moved.y_m + s * cur[:, 0] + c * cur[:, 1]
    bearing = np.arctan2(y, x - mount_x_m)
    dist = np.hypot(x - mount_x_m, y)
    inside = (
        (bearing > fov[0] + FOV_MARGIN_RAD)
        & (bearing < fov[1] - FOV_MARGIN_RAD)
        & (dist < range_max_m)
    )
    # and where the last scan had a return (not across a NaN/inf burst it had)
    seen = np.sort(np.arctan2(prev[:, 1], prev[:, 0] - mount_x_m))
    j = np.clip(np.searchsorted(seen, bearing), 1, len(seen) - 1)
    inside &= np.minimum(np.abs(seen[j] - bearing), np.abs(bearing - seen[j - 1])) <= RETURN_GAP_RAD
    if int(inside.sum()) < min_points:
        return None
    px, py = prev[:, 0], prev[:, 1]
    d2 = (x[inside, None] - px[None, :]) ** 2 + (y[inside, None] - py[None, :]) ** 2
    return float(np.sqrt(np.median(d2.min(axis=1))))


class ScanContinuity:
    """The last scan's points and the odometry pose they were taken at."""

    def __init__(self, stride: int, mount_x_m: float, min_points: int) -> None:
        self.stride, self.mount_x_m, self.min_points = stride, mount_x_m, min_points
        self.reset()

    def reset(self) -> None:
        self._prev: tuple[np.ndarray, tuple[float, float], float, Pose2D] | None = None

    def update(self, scan: LaserScan, odom_pose: Pose2D) -> float | None:
        """The new scan's residual against the last one (None: nothing to judge), then it
        becomes the last one."""
        pts, lo, hi = scan_points(scan, self.stride, self.mount_x_m)
        res = None
        if self._prev is not None:
            prev, fov, rmax, at = self._prev
            moved = odom_pose.relative_to(at)
            res = residual_m(prev, pts, moved, fov, rmax, self.mount_x_m, self.min_points)
        if len(pts):
            self._prev = (pts, (lo, hi), float(scan.range_max), odom_pose)
        return res
