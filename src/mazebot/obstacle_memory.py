"""One obstacle memory: where the walls are, as the safety governor and every strategy know it.

A small layered costmap (as Nav2's layers), queried through one small interface:

- **map**: the mapper's occupancy grid (occupied cells; unknown cells where the caller says
  they may hide an obstacle), in the map frame;
- **scans**: the scan returns of the last `scan_horizon_s` seconds, kept in the odometry frame
  (walls beside the robot that it saw coming, with only seconds of odometry drift: the map may
  hold them far off after a long drift) — `mazebot.scan_memory`; beams too close to measure
  (NaN, or under range_min) are kept apart as points at range_min when the geometry says
  `nan_is_near` (the governor counts them, a strategy's `returns_nearest_along` does not);
  with `clear_margin_m` set, each new scan first forgets the measured returns its beams passed
  through (`ScanMemory.clear_seen_through`: a ghost, a leg that walked off), so a spurious
  return closes no passage for the horizon's 30 s once the robot looks at it again;
- **contacts**: where a bumper closed (what the robot hit may be in neither map nor scan), with
  the bumper geometry in one place (`BUMPER_SPANS_RAD`, `contact_points`) — `mazebot.contacts`:
  each point in the odometry frame (the governor's) and in the map frame of its tick (the
  strategies' planning), tagged with whom it is for (`PRESSED`, `SHOWN`).

`ContactLayer` is the contact memory alone (the strategies query its map-frame points through
`mazebot.explore.bumps.BumpView`, each with its own max age and max points, and plan round
them); `ObstacleMemory` holds all three layers and answers
`clearance_m(x, y)` (the centre's distance to the nearest remembered obstacle),
`nearest_obstacle_along(...)` (the least such distance over a stretch of motion, per layer;
the compiled kernels behind it are `mazebot.obstacle_kernels`)
and `returns_nearest_along(...)` (the scan returns alone, within a max age). There is one per
run: the Brain's governor observes into it once a tick and the Brain hands the same object to
every strategy that asks for it (`mazebot.explore.base.UsesMemory`), so the strategies query
it instead of keeping their own.
Pure: no I/O, no clock (time arrives with each call).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from mazebot.contacts import (
    BUMPER_SPANS_RAD,
    CONTACT_OUT_M,
    PRESSED,
    SHOWN,
    Bumpers,
    ContactLayer,
    contact_points,
)
from mazebot.mapping.grid import OccupancyGrid
from mazebot.msgs import LaserScan, Pose2D
from mazebot.obstacle_kernels import (
    GridQuery,
    Motion,
    ScanGeometry,
    SeenView,
    grid_nearest_along,
    memory_nearest_along,
    points_nearest_along,
    scan_points,
)
from mazebot.scan_memory import ScanMemory
from mazebot.seen_memory import SeenMemory

__all__ = [  # the kernels, their bundles and the contact layer come with the memory
    "BUMPER_SPANS_RAD",
    "CONTACT_OUT_M",
    "PRESSED",
    "SHOWN",
    "ContactLayer",
    "GridQuery",
    "LayerDistances",
    "Motion",
    "ObstacleMemory",
    "ScanGeometry",
    "SeenView",
    "contact_points",
    "grid_nearest_along",
    "map_pass_margin_m",
    "memory_nearest_along",
    "points_nearest_along",
    "scan_points",
]


def map_pass_margin_m(map_occupied_m: float, grid: OccupancyGrid, map_pass_m: float) -> float:
    """The one passability of the map that the governor refuses by and the planners route by:
    the room left between the centre's distance to the nearest occupied cell's centre and
    `map_pass_m` (safety config; negative: too near). `map_occupied_m` is a
    `LayerDistances.map_occupied_m` (the centre distance less half a cell's diagonal). With
    0.20 m a 0.42 m gap stays passable, as the issue asks; the true surface is guarded by the
    scan returns and the contacts, not by the coarse cells."""
    return map_occupied_m + grid.resolution_m * math.sqrt(0.5) - map_pass_m


@dataclass(frozen=True, slots=True)
class LayerDistances:
    """Least centre-to-obstacle distance per layer over a stretch of motion (inf: none)."""

    map_occupied_m: float
    map_unknown_m: float
    scan_m: float  # the current scan
    memory_m: float  # the scans of the last seconds
    contacts_m: float

    @property
    def nearest_m(self) -> float:
        return min(
            self.map_occupied_m, self.map_unknown_m, self.scan_m, self.memory_m, self.contacts_m
        )


class ObstacleMemory:
    """The three layers: the map (map frame, handed in with each query), the scan returns of
    the last `scan_horizon_s` (odometry frame; the too-close beams apart, `near`), the contacts
    (odometry frame)."""

    def __init__(
        self,
        radius_m: float,
        geometry: ScanGeometry,
        scan_horizon_s: float,
        scan_stride: int,
        seen: SeenMemory | None = None,
        contact_horizon_s: float = math.inf,
        clear_margin_m: float | None = None,
        clear_width_m: float = 0.03,
    ) -> None:
        """`clear_margin_m`: forget a remembered return when every beam of a new scan within
        `clear_width_m` of it measured a return more than this beyond it (None: never)."""
        self.radius_m = radius_m
        self.clear_margin_m, self.clear_width_m = clear_margin_m, clear_width_m
        self.cleared = 0  # remembered returns forgotten as seen through, over the run
        self.geometry = geometry
        self.scan_stride = scan_stride
        self.scans = ScanMemory(scan_horizon_s)  # measured returns
        self.near = ScanMemory(scan_horizon_s)  # too-close beams at range_min (`nan_is_near`)
        self.seen = seen if seen is not None else SeenMemory(0.0, 0.0, 1.0, 0.0, 1)
        self.contacts = ContactLayer(radius_m, contact_horizon_s)
        self._now = np.zeros((0, 2))
        self._now_t = np.zeros(0)

    def reset(self) -> None:
        self.scans.clear()
        self.near.clear()
        self.seen.clear()
        self.contacts.reset()
        self.cleared = 0
        self._now, self._now_t = np.zeros((0, 2)), np.zeros(0)

    def observe(
        self,
        odom_pose: Pose2D,
        scan: LaserScan | None,
        scan_is_new: bool,
        bumpers: Bumpers,
        t_s: float,
        map_pose: Pose2D | None = None,
        scan_pose: Pose2D | None = None,
    ) -> None:
        """Fold in one tick (odometry frame): the current scan's returns (remembered when new,
        every `scan_stride`-th beam), placed at `scan_pose` (the odometry pose the scan was taken
        at; default `odom_pose`), and a contact where a bumper is pressed (its map-frame copy at
        `map_pose`, default the odometry pose; `ContactLayer`)."""
        p = odom_pose if scan_pose is None else scan_pose
        if scan is not None and len(scan.ranges):
            ranges = scan.kernel_ranges
            self._now = scan_points(ranges, self.geometry, p.x_m, p.y_m, p.yaw_rad)
            self._now_t = np.zeros(len(self._now))
            laser = p.ahead(self.geometry.mount_x_m)
            if scan_is_new and self.scans.horizon_s > 0 and self.clear_margin_m is not None:
                beams = (scan.angle_min, scan.angle_increment, scan.range_min, scan.range_max)
                self.cleared += self.scans.clear_seen_through(
                    t_s, (laser.x_m, laser.y_m, laser.yaw_rad), ranges, beams,
                    self.clear_margin_m, self.clear_width_m,
                )  # fmt: skip
            if scan_is_new and self.scans.horizon_s > 0:
                kept = self._now[:: self.scan_stride]
                found = np.isfinite(kept[:, 0])
                if self.geometry.nan_is_near:  # which kept beams measured a return
                    r = ranges[:: self.scan_stride]
                    measured = (r >= self.geometry.range_min_m) & (r <= self.geometry.range_max_m)
                    self.near.add(t_s, kept[found & ~measured])
                    found &= measured
                self.scans.add(t_s, kept[found])
            if scan_is_new and self.seen.horizon_s > 0:
                self.seen.mark(t_s, laser, scan)
        else:
            self._now, self._now_t = np.zeros((0, 2)), np.zeros(0)
        p = odom_pose  # the robot's disc and its bumpers are where it is now
        if self.seen.horizon_s > 0:
            self.seen.mark_footprint(t_s, p.x_m, p.y_m, self.radius_m)
        mp = p if map_pose is None else map_pose
        self.contacts.observe(p, mp, bumpers, bumpers, scan, scan_is_new, t_s)

    def new_map(self) -> None:
        """The mapper started a new map: the map-frame copies of the contacts are forgotten
        (`ContactLayer.new_map`); the odometry-frame layers stay."""
        self.contacts.new_map()

    def nearest_obstacle_along(
        self,
        map_motion: Motion,
        odom_motion: Motion,
        grid: OccupancyGrid,
        query: GridQuery,
        t_s: float,
        memory_s: float | None = None,
    ) -> LayerDistances:
        """The least centre distance to each layer over one stretch of motion, given in the map
        frame (for the map layer) and in the odometry frame (for the others); the map's and the
        memory's only within `query.reach_m` (inf beyond); the memory's returns of the last
        `memory_s` (default: its whole horizon), and so the contacts."""
        # map -> odometry: the rotation and shift that take the map pose onto the odometry pose
        rot = odom_motion.yaw_rad - map_motion.yaw_rad
        c, sn = math.cos(rot), math.sin(rot)
        tx = odom_motion.x_m - (c * map_motion.x_m - sn * map_motion.y_m)
        ty = odom_motion.y_m - (sn * map_motion.x_m + c * map_motion.y_m)
        sv = self.seen
        t_min = t_s - sv.horizon_s if sv.horizon_s > 0 else math.inf
        view = SeenView(sv.seen_t, sv.origin_m, sv.resolution_m, t_min, c, sn, tx, ty)
        occ, unk = grid_nearest_along(
            grid.data, grid.origin_x_m, grid.origin_y_m, grid.resolution_m, map_motion, query,
            view,
        )  # fmt: skip
        now = points_nearest_along(self._now, self._now_t, 0.0, odom_motion)
        span = self.scans.horizon_s if memory_s is None else memory_s
        mem = min(
            self.returns_nearest_along(odom_motion, t_s, span, query.reach_m),
            _buffer_nearest_along(self.near, odom_motion, t_s, span, query.reach_m),
        )
        cts = self.contacts
        recent = -math.inf if memory_s is None else t_s - memory_s
        hit = points_nearest_along(cts.array(), cts.times(), recent, odom_motion)
        return LayerDistances(occ, unk, now, mem, hit)

    def returns_nearest_along(
        self, odom_motion: Motion, t_s: float, max_age_s: float, reach_m: float
    ) -> float:
        """The least centre distance over a stretch of motion (odometry frame) to a remembered
        scan return — a measured one, not a too-close beam — seen in the last `max_age_s` (at
        most the memory's horizon), within `reach_m` (inf beyond). The current tick's scan is
        in it once the governor has observed the tick (the Brain steps strategies first)."""
        return _buffer_nearest_along(self.scans, odom_motion, t_s, max_age_s, reach_m)

    def contacts_nearest_along(self, odom_motion: Motion, t_s: float, max_age_s: float) -> float:
        """The least centre distance over a stretch of motion (odometry frame) to a contact
        remembered in the last `max_age_s` (inf when none)."""
        cts = self.contacts
        return float(points_nearest_along(cts.array(), cts.times(), t_s - max_age_s, odom_motion))

    def clearance_m(
        self,
        map_pose: Pose2D,
        odom_pose: Pose2D,
        grid: OccupancyGrid,
        query: GridQuery,
        t_s: float,
    ) -> float:
        """The centre distance from where the robot stands (in both frames) to the nearest
        remembered obstacle of any layer."""
        return self.nearest_obstacle_along(
            Motion(map_pose.x_m, map_pose.y_m, 0.0, 0.0, 0.0, 1),
            Motion(odom_pose.x_m, odom_pose.y_m, 0.0, 0.0, 0.0, 1),
            grid,
            query,
            t_s,
        ).nearest_m


def _buffer_nearest_along(
    sm: ScanMemory, m: Motion, t_s: float, max_age_s: float, reach_m: float
) -> float:
    span = min(max_age_s, sm.horizon_s)
    return float(memory_nearest_along(sm.pts, sm.t, sm.boxes, t_s - span, m, reach_m))
