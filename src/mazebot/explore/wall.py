"""`wall`: a right-hand wall follower (the alternative of the report's §2.1 and §4.1), done well.

Obstacles come from the occupancy map around the pose (memory: the 60° Kinect does not see
beside the robot) and from the current scan (NaN beams ahead mean "closer than 0.45 m").
Modes:

- ``seek``: no wall yet: drive straight until something is ahead or on the right.
- ``follow``: a feedback law on the nearest obstacle point on the right (sector −150°…−30°):
  ω = −k_dist·(d − target) + k_bearing·(β + 90°), plus a push away from anything closer than
  ``0.8·target`` on the left. Following the nearest *point* rather than a fitted line makes
  cylinders and convex corners smooth arcs (no oscillation: the bearing term damps the
  distance term).
- ``turn``: something ahead within ``front_stop_m``: turn left in place until clear.
- ``find``: the right wall was lost (a convex corner or the end of an obstacle): arc right
  with radius ``search_radius_m`` until a wall is back; after a full circle, ``seek``.
- ``escape``: no progress (moved < ``progress_m`` within ``progress_window_s``) or back on
  its own path after ``loop_s`` (circling an island or the whole arena again): turn left, then
  ``seek`` a new wall. After a bump: back off, then turn left.

Never "done"; always JSON-serialisable telemetry (side distance, target, mode).
"""

from __future__ import annotations

import math
from collections import deque
from typing import Any, ClassVar

import numpy as np

from mazebot.explore.base import Observation, Status, StrategyOutput, register_strategy
from mazebot.explore.config import WallConfig
from mazebot.mapping.grid import OCCUPIED, OccupancyGrid
from mazebot.msgs import Pose2D, Twist

REACH_M = 1.6  # map window around the robot that the follower looks at


def obstacle_points(obs: Observation, grid: OccupancyGrid, reach_m: float) -> np.ndarray:
    """Occupied map cells within reach, in the robot frame (x ahead, y left), shape (n, 2)."""
    p = obs.pose
    r0, c0 = grid.world_to_cell(np.array(p.x_m - reach_m), np.array(p.y_m - reach_m))
    r1, c1 = grid.world_to_cell(np.array(p.x_m + reach_m), np.array(p.y_m + reach_m))
    r0, c0 = max(int(r0), 0), max(int(c0), 0)
    r1, c1 = min(int(r1), grid.height - 1), min(int(c1), grid.width - 1)
    if r0 > r1 or c0 > c1:
        return np.zeros((0, 2))
    rows, cols = np.nonzero(grid.data[r0 : r1 + 1, c0 : c1 + 1] >= OCCUPIED // 2)
    xs = grid.origin_x_m + (cols + c0 + 0.5) * grid.resolution_m - p.x_m
    ys = grid.origin_y_m + (rows + r0 + 0.5) * grid.resolution_m - p.y_m
    c, s = math.cos(p.yaw_rad), math.sin(p.yaw_rad)
    return np.column_stack((c * xs + s * ys, -s * xs + c * ys))


def scan_points(obs: Observation, mount_x_m: float) -> tuple[np.ndarray, bool]:
    """Scan returns in the robot frame, and whether the middle of the view is mostly NaN."""
    if obs.scan is None or len(obs.scan.ranges) == 0:
        return np.zeros((0, 2)), True
    r = np.asarray(obs.scan.ranges, dtype=np.float64)
    a = obs.scan.angles_rad
    ok = np.isfinite(r)
    n = len(r)
    mid = ok[n // 3 : 2 * n // 3]
    blind = mid.size == 0 or float(np.mean(mid)) < 0.5
    pts = np.column_stack((mount_x_m + r[ok] * np.cos(a[ok]), r[ok] * np.sin(a[ok])))
    return pts, blind


@register_strategy("wall")
class WallFollower:
    name: ClassVar[str] = "wall"

    def __init__(self) -> None:
        from mazebot.config import MazebotConfig

        self.reset(MazebotConfig(), np.random.default_rng(0))

    def reset(self, config: Any, rng: np.random.Generator) -> None:
        self.cfg: WallConfig = config.strategies.wall
        self.radius_m = float(config.robot.radius_m)
        self.mount_x_m = float(config.laser.mount_x_m)
        self.mode = "seek"
        self.mode_since_s = 0.0
        self.find_turned_rad = 0.0
        self.prev_yaw: float | None = None
        self.bump_until_s = -1.0
        self.history: deque[tuple[float, float, float]] = deque()
        self.last_hist_s = -math.inf
        self.escape_until_s = -1.0
        self.last_escape_s = -math.inf
        self.side_m: float | None = None
        self.bearing_rad: float | None = None
        self.front_m: float | None = None
        self.event = ""

    # -- perception --------------------------------------------------------------------
    def _sense(self, obs: Observation, grid: OccupancyGrid) -> tuple[float, float, float, float]:
        """(front distance, right distance, right bearing, left distance), centre-based."""
        pts = obstacle_points(obs, grid, REACH_M)
        sp, blind = scan_points(obs, self.mount_x_m)
        if len(sp):
            pts = np.vstack((pts, sp)) if len(pts) else sp
        half = self.radius_m + 0.08
        front = math.inf
        if len(pts):
            ahead = (pts[:, 0] > 0) & (np.abs(pts[:, 1]) < half)
            if np.any(ahead):
                front = float(np.min(pts[ahead, 0]))
        if blind:
            front = 0.0
        d_r, b_r, d_l = math.inf, -math.pi / 2, math.inf
        if len(pts):
            d = np.hypot(pts[:, 0], pts[:, 1])
            ang = np.arctan2(pts[:, 1], pts[:, 0])
            right = (ang <= -math.radians(30)) & (ang >= -math.radians(150))
            if np.any(right):
                i = int(np.argmin(np.where(right, d, np.inf)))
                d_r, b_r = float(d[i]), float(ang[i])
            left = (ang >= math.radians(20)) & (ang <= math.radians(160))
            if np.any(left):
                d_l = float(np.min(d[left]))
        return front, d_r, b_r, d_l

    # -- bookkeeping -------------------------------------------------------------------
    def _set(self, mode: str, t_s: float, why: str = "") -> None:
        if mode != self.mode:
            self.mode, self.mode_since_s = mode, t_s
            self.find_turned_rad = 0.0
            if why:
                self.event = why

    def _progress(self, p: Pose2D, t_s: float) -> tuple[bool, bool]:
        """(no progress lately, back on an old part of the path)."""
        c = self.cfg
        if t_s - self.last_hist_s >= 1.0:
            self.history.append((t_s, p.x_m, p.y_m))
            self.last_hist_s = t_s
        while self.history and t_s - self.history[0][0] > c.loop_s + 60.0:
            self.history.popleft()
        stalled = False
        recent = [h for h in self.history if t_s - h[0] <= c.progress_window_s]
        if self.history and t_s - self.history[0][0] >= c.progress_window_s and recent:
            stalled = max(math.hypot(x - p.x_m, y - p.y_m) for _, x, y in recent) < c.progress_m
        looped = any(
            t_s - h[0] >= c.loop_s and math.hypot(h[1] - p.x_m, h[2] - p.y_m) < 0.25
            for h in self.history
        )
        return stalled, looped

    # -- the tick ----------------------------------------------------------------------
    def step(self, obs: Observation, grid: OccupancyGrid, t_s: float) -> StrategyOutput:
        c = self.cfg
        yaw = obs.pose.yaw_rad
        dyaw = 0.0 if self.prev_yaw is None else math.remainder(yaw - self.prev_yaw, 2 * math.pi)
        self.prev_yaw = yaw
        front, d_r, b_r, d_l = self._sense(obs, grid)
        self.front_m, self.side_m = _j(front), _j(d_r)
        self.bearing_rad = b_r if math.isfinite(d_r) else None
        stalled, looped = self._progress(obs.pose, t_s)

        if any(obs.bumpers):
            self.bump_until_s = t_s + 1.0
            self._set("bumper", t_s, "bump: back off, then turn left")
        if t_s < self.bump_until_s:
            return self._out(Twist(-0.1, 0.0), "bumper")
        if self.mode == "bumper":
            self._set("turn", t_s)

        cooldown = t_s - self.last_escape_s > c.progress_window_s
        if self.mode != "escape" and cooldown and (stalled or (looped and self.mode == "follow")):
            self.escape_until_s = t_s + c.escape_s
            self.last_escape_s = t_s
            self.history.clear()
            self._set("escape", t_s, "no progress: escape" if stalled else "loop closed: leave wall")
        if self.mode == "escape":
            if t_s < self.escape_until_s:
                return self._out(Twist(0.0, c.turn_radps), "searching")
            self._set("seek", t_s)

        clear_to_go = c.front_stop_m + (0.15 if self.mode == "turn" else 0.0)
        if front < clear_to_go:
            self._set("turn", t_s, "blocked ahead: turn left")
            return self._out(Twist(0.0, c.turn_radps), "searching")

        if d_r < c.lost_m:
            self._set("follow", t_s)
        elif self.mode == "follow":
            self._set("find", t_s, "lost the wall: arc right")
        elif self.mode == "turn":
            self._set("seek", t_s)

        if self.mode == "follow":
            w = -c.k_dist * (d_r - c.target_m) + c.k_bearing * (b_r + math.pi / 2)
            if d_l < 0.8 * c.target_m:
                w -= c.k_dist * (0.8 * c.target_m - d_l)
            w = max(-c.max_radps, min(c.max_radps, w))
            v = c.speed_mps * max(0.3, 1.0 - 0.7 * abs(w) / c.max_radps)
            return self._out(Twist(v, w), "exploring")
        if self.mode == "find":
            self.find_turned_rad += abs(dyaw)
            if self.find_turned_rad > 2 * math.pi:
                self._set("seek", t_s, "no wall around: seek")
            else:
                v = 0.5 * c.speed_mps
                return self._out(Twist(v, -v / c.search_radius_m), "searching")
        return self._out(Twist(c.speed_mps, 0.0), "exploring")

    def _out(self, twist: Twist, status: Status) -> StrategyOutput:
        tele = {
            "mode": self.mode,
            "side_distance_m": self.side_m,
            "side_bearing_rad": self.bearing_rad,
            "target_m": self.cfg.target_m,
            "front_m": self.front_m,
            "event": self.event,
        }
        return StrategyOutput(twist, status, tele)


def _j(x: float) -> float | None:
    return float(x) if math.isfinite(x) else None
