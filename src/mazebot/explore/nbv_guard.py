"""The strategy's own look beside the 60° view: never steer into what the last scans showed.

The map lags the scans (a wall's flank seen a second ago may not be an occupied cell yet, and a
drifted map holds it a few centimetres off), and the Kinect sees 60° ahead only: what is beside
the robot is remembered, not seen. `ArcGuard` queries the scan returns of the last `horizon_s`
seconds in the odometry frame from the run's one obstacle memory (`mazebot.obstacle_memory`,
which the Brain hands over through `use_memory` and its governor fills; stepped outside a Brain,
the guard fills one of its own, every `stride`-th beam) and, for a wanted (v, w), checks the
current scan and the next `lookahead_s` of the arc against them: when the centre would come nearer than `min_m` to a
return (and nearer than it is now), it tries the yaw rates nearest the wanted one, and turns on
the spot (a round robot's turn touches nothing it does not touch already) when none is clear.
Pure: time arrives with each call.
"""

from __future__ import annotations

import math

import numpy as np

from mazebot.mapping.grid import UNKNOWN, OccupancyGrid
from mazebot.msgs import Observation, Pose2D, Twist, wrap_angle
from mazebot.obstacle_memory import (
    GridQuery,
    Motion,
    ObstacleMemory,
    ScanGeometry,
    SeenView,
    grid_nearest_along,
    points_nearest_along,
    scan_points,
)
from mazebot.sections import LaserConfig

_DW_RADPS = (0.0, 0.3, -0.3, 0.6, -0.6, 1.0, -1.0)  # tried in this order, nearest first
ROUTE_SLACK_M = 0.035 + 0.01  # a map cell's half-diagonal, and 1 cm
# the least edge gap a squeeze may leave to a remembered return: the nearest return of a flank
# beside the 60° view reads 1-3 cm more room than the truth (dense 29: two side presses at
# 0.5 cm; 1.5 cm: 1 press, the 116-run sweep 109 runs identical and no worse)
RETURN_FLOOR_M = 0.015
_REACH_M = 0.6  # memory chunks farther than this from the arc are skipped
_NO_SEEN = SeenView(np.zeros((1, 1)), 0.0, 1.0, math.inf, 1.0, 0.0, 0.0, 0.0)  # occupied only


class ArcGuard:
    def __init__(
        self,
        laser: LaserConfig,
        horizon_s: float,
        stride: int,
        min_m: float,
        radius_m: float,
        map_min_m: float,
        unseen_edge_m: float | None = None,
    ) -> None:
        """`unseen_edge_m`: the least distance from the robot's edge to an unseen unknown
        cell's surface (its centre less half a diagonal) an arc may come to (None: the unseen
        test is off)."""
        self.geometry = ScanGeometry(
            laser.angle_min_rad, laser.angle_increment_rad, laser.range_min_m,
            laser.range_max_m, laser.mount_x_m, False,
        )  # fmt: skip
        self.horizon_s, self.stride, self.min_m = horizon_s, stride, min_m
        self.query = GridQuery(_REACH_M, radius_m, False)
        self.map_min_m, self.radius_m = map_min_m, radius_m
        self.unseen_edge_m = unseen_edge_m
        self.fov_half_rad = abs(laser.angle_min_rad)
        self.mount_x_m = laser.mount_x_m
        self.memory = ObstacleMemory(radius_m, self.geometry, horizon_s, stride)
        self.owns_memory = True  # until `use_memory`: then the Brain's governor fills it
        self.reset()

    def use_memory(self, memory: ObstacleMemory) -> None:
        """Query the Brain's obstacle memory (its governor observes into it) instead."""
        self.memory, self.owns_memory = memory, False

    def reset(self) -> None:
        """Forget the current scan (and the memory, when it is the guard's own)."""
        if self.owns_memory:
            self.memory.reset()
        self.now = np.zeros((0, 2))
        self.t_s = 0.0
        self.views: list[tuple[float, float, float, float]] = []  # t, laser x, y, yaw
        self.look_rad: float | None = None  # the turn the last `steer` asks for, if any

    def observe(self, obs: Observation, t_s: float) -> None:
        """Take this tick's scan (and remember it, when the memory is the guard's own)."""
        self.t_s = t_s
        if self.owns_memory:
            self.memory.observe(
                obs.odom.pose, obs.scan, obs.scan_is_new, (False,) * 3, t_s, None, obs.scan_pose
            )
        scan, p = obs.scan, obs.scan_pose
        if scan is None or not len(scan.ranges):
            self.now = np.zeros((0, 2))
            return
        if obs.scan_is_new and self.unseen_edge_m is not None:
            self._note_view(p, t_s)
        pts = scan_points(scan.kernel_ranges, self.geometry, p.x_m, p.y_m, p.yaw_rad)
        self.now = pts[np.isfinite(pts[:, 0])]

    def _note_view(self, p: Pose2D, t_s: float) -> None:
        """Remember where the laser looked from (odometry frame), for the seen horizon."""
        horizon = self.memory.seen.horizon_s
        if horizon <= 0:
            return
        laser = p.ahead(self.mount_x_m)
        self.views.append((t_s, laser.x_m, laser.y_m, laser.yaw_rad))
        while self.views and self.views[0][0] < t_s - horizon:
            self.views.pop(0)

    def _looked(self, ox: np.ndarray, oy: np.ndarray) -> np.ndarray:
        """Which odometry-frame points a remembered view held within the Kinect's minimum
        range and a cell beyond (within the 60° cone): looked at lately, near or not — not
        evidence of free space (a NaN beam is a surface nearer than the minimum range), only
        that a look there was had."""
        out = np.zeros(len(ox), dtype=bool)
        if not self.views or not len(ox):
            return out
        v = np.asarray(self.views)
        dx, dy = ox[:, None] - v[None, :, 1], oy[:, None] - v[None, :, 2]
        bearing = np.abs(wrap_angle(np.arctan2(dy, dx) - v[None, :, 3]))
        near = np.hypot(dx, dy) <= self.geometry.range_min_m + self.memory.seen.resolution_m
        return np.any(near & (bearing <= self.fov_half_rad), axis=1)

    def returns_near(self, pose: Pose2D, reach_m: float) -> np.ndarray:
        """Remembered and current returns within `reach_m` of the pose, as offsets from it
        (odometry frame), shape (n, 2)."""
        sm = self.memory.scans
        live = np.isfinite(sm.pts[:, 0]) & (sm.t >= self.t_s - self.horizon_s)
        pts = np.concatenate([sm.pts[live], self.now]) - (pose.x_m, pose.y_m)
        return pts[np.hypot(pts[:, 0], pts[:, 1]) < reach_m]

    def unseen_near(
        self, grid: OccupancyGrid, map_pose: Pose2D, odom_pose: Pose2D, reach_m: float,
        looked: bool = False,
    ) -> np.ndarray:  # fmt: skip
        """World centres (map frame, shape (n, 2)) of the map's unknown cells within `reach_m`
        of the robot that no beam crossed, and the disc did not cover, within the obstacle
        memory's seen horizon (`mazebot.seen_memory`): what may hide a wall's face beside the
        60° view or inside the Kinect's minimum range. None counted without a seen layer.
        `looked`: nor those a view of the seen horizon held (`_looked`)."""
        sv = self.memory.seen
        if sv.horizon_s <= 0 or reach_m <= 0:
            return np.zeros((0, 2))
        res = grid.resolution_m
        r0 = max(int((map_pose.y_m - reach_m - grid.origin_y_m) // res), 0)
        r1 = min(int((map_pose.y_m + reach_m - grid.origin_y_m) // res) + 1, grid.height)
        c0 = max(int((map_pose.x_m - reach_m - grid.origin_x_m) // res), 0)
        c1 = min(int((map_pose.x_m + reach_m - grid.origin_x_m) // res) + 1, grid.width)
        if r0 >= r1 or c0 >= c1:
            return np.zeros((0, 2))
        rr, cc = np.nonzero(grid.data[r0:r1, c0:c1] == UNKNOWN)
        x = grid.origin_x_m + (cc + c0 + 0.5) * res
        y = grid.origin_y_m + (rr + r0 + 0.5) * res
        near = np.hypot(x - map_pose.x_m, y - map_pose.y_m) < reach_m
        x, y = x[near], y[near]
        # map -> odometry frame, as `ObstacleMemory.nearest_obstacle_along`
        rot = odom_pose.yaw_rad - map_pose.yaw_rad
        c, sn = math.cos(rot), math.sin(rot)
        ox = c * (x - map_pose.x_m) - sn * (y - map_pose.y_m) + odom_pose.x_m
        oy = sn * (x - map_pose.x_m) + c * (y - map_pose.y_m) + odom_pose.y_m
        n = sv.seen_t.shape[0]
        col = np.floor((ox - sv.origin_m) / sv.resolution_m).astype(np.int64)
        row = np.floor((oy - sv.origin_m) / sv.resolution_m).astype(np.int64)
        on = (row >= 0) & (row < n) & (col >= 0) & (col < n)
        seen = np.zeros(len(x), dtype=bool)
        seen[on] = sv.seen_t[row[on], col[on]] >= self.t_s - sv.horizon_s
        if looked:
            seen |= self._looked(ox, oy)
        return np.column_stack([x[~seen], y[~seen]])

    def nearest_m(self, pose: Pose2D, length_m: float, curvature_per_m: float) -> float:
        """The least centre distance to a remembered or current return along an arc (odometry
        frame; inf when none)."""
        m = Motion(pose.x_m, pose.y_m, pose.yaw_rad, length_m, curvature_per_m, 4)
        mem = self.memory.returns_nearest_along(m, self.t_s, self.horizon_s, _REACH_M)
        now = points_nearest_along(self.now, np.zeros(len(self.now)), 0.0, m)
        return float(min(mem, now))

    def _unseen_outside_disc(
        self, grid: OccupancyGrid, pm: Pose2D, po: Pose2D, reach_m: float, looked: bool
    ) -> np.ndarray:
        """`unseen_near` less the cells under the disc (where the robot stands, as the
        governor's unknown layer)."""
        pts = self.unseen_near(grid, pm, po, reach_m, looked)
        return pts[np.hypot(pts[:, 0] - pm.x_m, pts[:, 1] - pm.y_m) >= self.radius_m]

    def unseen_keep_m(self, resolution_m: float) -> float:
        """The least centre-to-centre distance an arc keeps to an unseen unknown cell: the edge
        `unseen_edge_m` off the cell's surface (its centre less half a diagonal); the planner
        routes by the same number (`plan_views`' `unseen_m`), so a route it plans the guard
        lets the robot drive (0: the unseen rule is off)."""
        if self.unseen_edge_m is None:
            return 0.0
        return self.radius_m + resolution_m * math.sqrt(0.5) + self.unseen_edge_m

    def unseen_nearest_m(self, unseen: np.ndarray, pose: Pose2D, length_m: float,
                         curvature_per_m: float) -> float:  # fmt: skip
        """The least centre distance along an arc (map frame) to the centres `unseen` (from
        `unseen_near`; inf when none)."""
        m = Motion(pose.x_m, pose.y_m, pose.yaw_rad, length_m, curvature_per_m, 4)
        return float(points_nearest_along(unseen, np.zeros(len(unseen)), 0.0, m))

    def map_nearest_m(
        self, grid: OccupancyGrid, contacts: np.ndarray, pose: Pose2D, length_m: float,
        curvature_per_m: float,
    ) -> float:  # fmt: skip
        """The least centre distance to an occupied map cell's surface (its centre less half a
        cell's diagonal) or a remembered contact along an arc (map frame)."""
        m = Motion(pose.x_m, pose.y_m, pose.yaw_rad, length_m, curvature_per_m, 4)
        occ, _ = grid_nearest_along(
            grid.data, grid.origin_x_m, grid.origin_y_m, grid.resolution_m, m, self.query, _NO_SEEN
        )
        hit = points_nearest_along(contacts, np.zeros(len(contacts)), 0.0, m)
        return float(min(occ, hit))

    def steer(
        self, obs: Observation, grid: OccupancyGrid, contacts: np.ndarray, twist: Twist,
        lookahead_s: float, max_radps: float, err_rad: float, route_m: float = math.inf,
    ) -> Twist:  # fmt: skip
        """`twist` if its arc keeps clear of the scans' returns (odometry frame) and of the
        map and contacts (map frame), else the nearest clear yaw rate at the same speed, else a
        turn on the spot towards `err_rad` (the target's bearing). Where the robot is nearer
        than a layer's minimum already, an arc may not bring it nearer still. `route_m` is the
        planner's least centre clearance (to occupied cell centres) along the route ahead: a
        squeeze the planner chose (a gap 0.42 m wide) is allowed that near, less a cell's
        half-diagonal and 1 cm, never nearer than `RETURN_FLOOR_M` from the robot's edge to a
        return. Unseen unknown cells (`unseen_edge_m`) take no such allowance; when only they
        refuse every arc, `look_rad` is set and the turn is toward the nearest not looked at
        lately, while it lies outside the view."""
        v, w = twist.linear_x, twist.angular_z
        if v <= 0.0:
            return twist
        po, pm = obs.odom.pose, obs.pose
        here = self.nearest_m(po, 0.0, 0.0)
        here_map = self.map_nearest_m(grid, contacts, pm, 0.0, 0.0)
        self.look_rad = None
        unseen = np.zeros((0, 2))
        unseen_m = math.inf
        if self.unseen_edge_m is not None:
            unseen_m = self.unseen_keep_m(grid.resolution_m)
            unseen = self._unseen_outside_disc(grid, pm, po, unseen_m + v * lookahead_s, False)
        unseen_on = len(unseen) > 0
        here_unseen = self.unseen_nearest_m(unseen, pm, 0.0, 0.0) if unseen_on else math.inf
        need_unseen = unseen_m if here_unseen >= unseen_m else here_unseen - 0.001
        floor = route_m - ROUTE_SLACK_M
        min_m = min(self.min_m, max(floor, self.radius_m + RETURN_FLOOR_M))
        map_min_m = min(self.map_min_m, max(floor, self.radius_m - 0.01))
        need = min_m if here >= min_m else here - 0.001
        need_map = map_min_m if here_map >= map_min_m else here_map - 0.001
        length = v * lookahead_s
        unseen_refused = False
        for dw in _DW_RADPS:
            w2 = float(np.clip(w + dw, -max_radps, max_radps))
            if dw != 0.0 and w2 == w:
                continue
            if (
                self.nearest_m(po, length, w2 / v) >= need
                and self.map_nearest_m(grid, contacts, pm, length, w2 / v) >= need_map
            ):
                if not unseen_on or (
                    self.unseen_nearest_m(unseen, pm, length, w2 / v) >= need_unseen
                ):
                    return Twist(v, w2)
                unseen_refused = True
        if unseen_refused:
            # what refused the arcs left clear of the rest: look at it before driving there,
            # once (still unseen after a look: a surface nearer than the minimum range)
            fresh = self._unseen_outside_disc(grid, pm, po, unseen_m + length, True)
            if len(fresh):
                d = np.hypot(fresh[:, 0] - pm.x_m, fresh[:, 1] - pm.y_m)
                k = int(np.argmin(d))
                bearing = wrap_angle(
                    math.atan2(fresh[k, 1] - pm.y_m, fresh[k, 0] - pm.x_m) - pm.yaw_rad
                )
                if abs(bearing) > 0.5 * self.fov_half_rad:
                    self.look_rad = bearing - math.copysign(0.5 * self.fov_half_rad, bearing)
                    return Twist(0.0, math.copysign(max_radps, self.look_rad))
        return Twist(0.0, math.copysign(max_radps, err_rad))
