"""`wall`: a right-hand wall follower (the alternative of the report's §2.1 and §4.1), done well.

Obstacles come from the occupancy map around the pose (memory: the 60° Kinect does not see
beside the robot) and from the current scan (NaN beams ahead mean "closer than 0.45 m").
Modes:

- ``seek``: no wall yet: drive straight until something is ahead or on the right.
- ``follow``: a feedback law on the nearest obstacle surface on the right (sector −120°…−20°:
  points behind do not pull): ω = −k_dist·(d − target) + k_bearing·(β + 90°), plus a push
  away from anything closer than ``0.8·target`` on the left; right turns limited to
  ``max_right_radps`` (no tight spins). Following the nearest *surface* rather than a fitted
  line makes cylinders and convex corners smooth arcs (the bearing term damps the distance term).
- every mode keeps to headings whose corridor (``front_stop_m`` long, robot width +
  ``side_margin_m`` each side) is clear; a wanted heading that is not is replaced by the free one
  nearest to it on the way from straight ahead.
- ``turn``: the corridor ahead is blocked: turn left in place until a longer one is clear.
- ``find``: the right wall was lost (a convex corner or the end of an obstacle): arc right
  with radius ``search_radius_m`` until a wall is back; after a full circle, ``seek``.
- ``escape``/``leave``: no progress (moved < ``progress_m`` within ``progress_window_s``) or
  back on its own path after ``loop_s`` (circling an island or the whole arena again): pick
  the heading with the longest clear corridor (preferring away from the recent path) and head
  for a goal ``leave_m`` along it, then ``seek`` a new wall.
- ``bumper``: back off, turn left; the contact point is remembered as an obstacle for
  ``bump_memory_s`` (what the robot hit may be in neither the map nor the scan).

Never "done"; always JSON-serialisable telemetry (side distance, target, mode).
"""

from __future__ import annotations

import math
from collections import deque
from typing import ClassVar

import numpy as np

from mazebot.explore.base import Observation, Status, StrategyOutput
from mazebot.explore.bumps import BumpView
from mazebot.explore.config import WallConfig
from mazebot.mapping.grid import OCCUPIED, OccupancyGrid
from mazebot.msgs import Pose2D, Twist
from mazebot.obstacle_memory import ObstacleMemory
from mazebot.sections import LaserConfig, RobotConfig

REACH_M = 1.6  # map window around the robot that the follower looks at
CANDIDATES = np.radians(np.arange(-90.0, 181.0, 10.0))  # headings tried, robot frame
ZERO = int(np.argmin(np.abs(CANDIDATES)))


def obstacle_points(obs: Observation, grid: OccupancyGrid, reach_m: float) -> np.ndarray:
    """Occupied map cells within reach, in the robot frame (x ahead, y left), shape (n, 2)."""
    p = obs.pose
    win = grid.window(p.x_m, p.y_m, reach_m)
    if win is None:
        return np.zeros((0, 2))
    r0, c0 = win[0].start, win[1].start
    rows, cols = np.nonzero(grid.data[win] >= OCCUPIED // 2)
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


class WallFollower:
    name: ClassVar[str] = "wall"

    def __init__(
        self,
        config: WallConfig,
        robot: RobotConfig,
        laser: LaserConfig,
        rng: np.random.Generator,
    ) -> None:
        self.cfg = config
        self.radius_m = float(robot.radius_m)
        self.mount_x_m = float(laser.mount_x_m)
        # bumps remembered as obstacles (the one memory's bump layer): the newest 50, for
        # bump_memory_s
        self.contacts = BumpView(self.radius_m, self.cfg.bump_memory_s, max_points=50)
        self.reset(rng)

    def use_memory(self, memory: ObstacleMemory) -> None:
        """The Brain's obstacle memory for the bumps (`mazebot.explore.base.UsesMemory`)."""
        self.contacts.use_memory(memory)

    def reset(self, rng: np.random.Generator) -> None:
        self.mode = "seek"
        self.mode_since_s = 0.0
        self.find_turned_rad = 0.0
        self.prev_yaw: float | None = None
        self.bump_until_s = -1.0
        self.history: deque[tuple[float, float, float]] = deque()
        self.last_hist_s = -math.inf
        self.escape_yaw = 0.0
        self.contacts.reset()
        self.leave_goal = (0.0, 0.0)
        self.last_escape_s = -math.inf
        self.side_m: float | None = None
        self.bearing_rad: float | None = None
        self.front_free = True
        self.event = ""

    # -- perception --------------------------------------------------------------------
    def _points(self, obs: Observation, grid: OccupancyGrid) -> tuple[np.ndarray, bool]:
        pts = obstacle_points(obs, grid, REACH_M)
        if len(self.contacts):
            p = obs.pose
            c, s = math.cos(p.yaw_rad), math.sin(p.yaw_rad)
            b = self.contacts.array()
            bx, by = b[:, 0] - p.x_m, b[:, 1] - p.y_m
            bp = np.column_stack((c * bx + s * by, -s * bx + c * by))
            pts = np.vstack((pts, bp)) if len(pts) else bp
        sp, blind = scan_points(obs, self.mount_x_m)
        if len(sp):
            pts = np.vstack((pts, sp)) if len(pts) else sp
        return pts, blind

    def _free_headings(
        self, pts: np.ndarray, blind: bool, length_m: float | None = None
    ) -> np.ndarray:
        """Which of the candidate headings (robot frame) have a clear corridor ahead."""
        c = self.cfg
        length = c.front_stop_m if length_m is None else length_m
        half = self.radius_m + c.side_margin_m
        free = np.ones(len(CANDIDATES), dtype=bool)
        if len(pts):
            for k, th in enumerate(CANDIDATES):
                ct, st = math.cos(th), math.sin(th)
                x = ct * pts[:, 0] + st * pts[:, 1]
                y = -st * pts[:, 0] + ct * pts[:, 1]
                free[k] = not np.any((x > 0.0) & (x < length) & (np.abs(y) < half))
        if blind:  # the middle of the view is NaN: closer than the Kinect's minimum
            free[np.abs(CANDIDATES) < math.radians(20)] = False
        return free

    @staticmethod
    def _sides(pts: np.ndarray) -> tuple[float, float, float]:
        """(right distance, right bearing, left distance), centre-based."""
        d_r, b_r, d_l = math.inf, -math.pi / 2, math.inf
        if len(pts):
            d = np.hypot(pts[:, 0], pts[:, 1])
            ang = np.arctan2(pts[:, 1], pts[:, 0])
            right = (ang <= -math.radians(20)) & (ang >= -math.radians(120))
            if np.any(right):
                d_r = float(np.min(d[right]))
                # the bearing of the nearest stretch of surface (not one cell: no jitter)
                near = right & (d <= d_r + 0.04)
                b_r = float(np.arctan2(np.mean(np.sin(ang[near])), np.mean(np.cos(ang[near]))))
            left = (ang >= math.radians(20)) & (ang <= math.radians(160))
            if np.any(left):
                d_l = float(np.min(d[left]))
        return d_r, b_r, d_l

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
        self.contacts.observe(obs, t_s)
        pts, blind = self._points(obs, grid)
        d_r, b_r, d_l = self._sides(pts)
        free = self._free_headings(pts, blind)
        self.side_m = _j(d_r)
        self.bearing_rad = b_r if math.isfinite(d_r) else None
        self.front_free = bool(free[ZERO])
        stalled, looped = self._progress(obs.pose, t_s)

        if any(obs.bumpers):
            self.bump_until_s = t_s + c.bump_back_s
            self._set("bumper", t_s, "bump: back off, then turn left")
        if t_s < self.bump_until_s:
            return self._out(Twist(-0.1, 0.0), "bumper")
        if t_s < self.bump_until_s + c.bump_turn_s:
            return self._out(Twist(0.0, c.turn_radps), "bumper")
        if self.mode == "bumper":
            self._set("turn", t_s)

        cooldown = t_s - self.last_escape_s > c.progress_window_s
        if (
            self.mode not in ("escape", "leave")
            and cooldown
            and (stalled or (looped and self.mode == "follow"))
        ):
            self.last_escape_s = t_s
            self.escape_yaw = yaw + self._longest_heading(pts, self._away(obs.pose))
            self.history.clear()
            self._set(
                "escape", t_s, "no progress: escape" if stalled else "loop closed: leave wall"
            )
        if self.mode == "escape":  # one tick: pick the goal, then leave for it
            self.leave_goal = (
                obs.pose.x_m + c.leave_m * math.cos(self.escape_yaw),
                obs.pose.y_m + c.leave_m * math.sin(self.escape_yaw),
            )
            self._set("leave", t_s, "leaving for the open side")
        if self.mode == "leave":
            gx, gy = self.leave_goal[0] - obs.pose.x_m, self.leave_goal[1] - obs.pose.y_m
            if math.hypot(gx, gy) > 0.25 and t_s - self.mode_since_s < 2 * c.escape_s:
                want = math.remainder(math.atan2(gy, gx) - yaw, 2 * math.pi)
                if not np.any(free):  # boxed in (tight spot, or a drifted map): shorter reach
                    free = self._free_headings(pts, blind, 0.5 * c.front_stop_m)
                return self._out(self._towards(want, free), "searching")
            self._set("seek", t_s)

        # the wanted yaw rate of the mode
        if d_r < c.lost_m and self.mode not in ("turn", "leave"):
            self._set("follow", t_s, "wall on the right: follow")
        elif self.mode == "follow":
            self._set("find", t_s, "lost the wall: arc right")
        v, w = c.speed_mps, 0.0
        if self.mode == "follow":
            w = -c.k_dist * (d_r - c.target_m) + c.k_bearing * (b_r + math.pi / 2)
            if d_l < 0.8 * c.target_m:
                w -= c.k_dist * (0.8 * c.target_m - d_l)
            w = max(-c.max_right_radps, min(c.max_radps, w))
            v = c.speed_mps * max(0.5, 1.0 - 0.5 * abs(w) / c.max_radps)
        elif self.mode == "find":
            self.find_turned_rad += abs(dyaw)
            if self.find_turned_rad > 2 * math.pi:
                self._set("seek", t_s, "no wall around: seek")
            else:
                v = 0.5 * c.speed_mps
                w = -v / c.search_radius_m
        # keep to headings with a clear corridor; a blocked front turns left in place until
        # a longer corridor is clear (hysteresis), as the right-hand rule says
        if self.mode == "turn" and not self._corridor_free(pts, blind, c.front_stop_m + 0.15):
            return self._out(Twist(0.0, c.turn_radps), "searching")
        if not free[ZERO]:
            self._set("turn", t_s, "blocked ahead: turn left")
            return self._out(Twist(0.0, c.turn_radps), "searching")
        if self.mode == "turn":
            self._set("follow" if d_r < c.lost_m else "find", t_s)
        want = max(-math.pi / 2, min(math.pi / 2, w * c.lookahead_s))
        k_want = int(np.argmin(np.abs(CANDIDATES - want)))
        status: Status = "exploring" if self.mode != "find" else "searching"
        if free[k_want]:
            return self._out(Twist(v, w), status)
        # the wanted heading is blocked: steer to the free heading nearest to it on the way
        lo, hi = sorted((ZERO, k_want))
        ok = [k for k in range(lo, hi + 1) if free[k]]
        k = min(ok, key=lambda k: abs(CANDIDATES[k] - want))
        th = float(CANDIDATES[k])
        return self._out(Twist(0.5 * v, th / c.lookahead_s), status)

    def _away(self, p: Pose2D) -> float | None:
        """Relative bearing pointing away from the mean of the recent path, if any."""
        if len(self.history) < 3:
            return None
        mx = float(np.mean([h[1] for h in self.history]))
        my = float(np.mean([h[2] for h in self.history]))
        if math.hypot(p.x_m - mx, p.y_m - my) < 0.05:
            return None
        return math.remainder(math.atan2(p.y_m - my, p.x_m - mx) - p.yaw_rad, 2 * math.pi)

    def _towards(self, want: float, free: np.ndarray) -> Twist:
        """Head for a relative bearing over free headings: turn in place when far off."""
        c = self.cfg
        ok = np.nonzero(free)[0]
        if len(ok) == 0:
            return Twist(0.0, c.turn_radps)
        k = int(
            ok[
                np.argmin(
                    np.abs(
                        np.array([math.remainder(a - want, 2 * math.pi) for a in CANDIDATES[ok]])
                    )
                )
            ]
        )
        th = float(CANDIDATES[k])
        if abs(th) > math.radians(25) or not free[ZERO]:
            return Twist(0.0, math.copysign(c.turn_radps, th if th != 0 else 1.0))
        return Twist(c.speed_mps, th / c.lookahead_s)

    def _longest_heading(self, pts: np.ndarray, away: float | None = None) -> float:
        """The heading (robot frame, full circle) with the longest clear corridor, with a bonus
        for pointing along `away` (robot frame; away from where the robot has been lately)."""
        if len(pts) == 0:
            return 0.0 if away is None else away
        half = self.radius_m + self.cfg.side_margin_m
        best, best_len = 0.0, -1.0
        for th in np.radians(np.arange(-180.0, 180.0, 10.0)):
            ct, st = math.cos(th), math.sin(th)
            x = ct * pts[:, 0] + st * pts[:, 1]
            y = -st * pts[:, 0] + ct * pts[:, 1]
            inside = (x > 0.0) & (np.abs(y) < half)
            length = float(np.min(x[inside])) if np.any(inside) else REACH_M
            length += 0.3 * float(np.cos(th - away)) if away is not None else 0.0
            if length > best_len + 1e-6:
                best, best_len = float(th), length
        return best

    def _corridor_free(self, pts: np.ndarray, blind: bool, length_m: float) -> bool:
        if blind:
            return False
        if len(pts) == 0:
            return True
        half = self.radius_m + self.cfg.side_margin_m
        ahead = (pts[:, 0] > 0.0) & (pts[:, 0] < length_m) & (np.abs(pts[:, 1]) < half)
        return not bool(np.any(ahead))

    def _out(self, twist: Twist, status: Status) -> StrategyOutput:
        tele = {
            "mode": self.mode,
            "side_distance_m": self.side_m,
            "side_bearing_rad": self.bearing_rad,
            "target_m": self.cfg.target_m,
            "front_free": self.front_free,
            "event": self.event,
        }
        return StrategyOutput(twist, status, tele)


def _j(x: float) -> float | None:
    return float(x) if math.isfinite(x) else None
