"""Occupancy-grid mapping on a given pose: `odom` (dead reckoning) and `truth` (the true pose).

Both fold every valid beam into a log-odds grid (`mazebot.mapping.raytrace`) at the pose they
trust. `odom` trusts wheel odometry — this is *not* SLAM, it is the baseline SLAM must beat.
`truth` trusts the simulator's true pose (map frame), to measure exploration apart from mapping
error. The map frame is the start pose; the grid is square, `mapper.size_m` on a side,
centred on the start.
"""

from __future__ import annotations

import math
from typing import ClassVar

import numpy as np

from mazebot.mapping.grid import OccupancyGrid
from mazebot.mapping.raytrace import integrate_scan
from mazebot.msgs import LaserScan, Odometry, Pose2D
from mazebot.sections import LaserConfig, MapperConfig


class LogOddsMap:
    """A square log-odds grid centred on the map origin, with a cached OccupancyGrid view."""

    def __init__(self, m: MapperConfig, laser: LaserConfig) -> None:
        self.resolution_m = m.resolution_m
        n = int(math.ceil(m.size_m / m.resolution_m))
        self.origin_m = -0.5 * n * m.resolution_m
        self.log_odds = np.zeros((n, n), dtype=np.float32)
        self.data = np.full((n, n), -1, dtype=np.int8)
        self.occ_threshold, self.free_threshold = 0.85, -0.85
        self.hit, self.miss, self.clamp = m.hit_log_odds, m.miss_log_odds, m.clamp_log_odds
        self.mount_x_m = laser.mount_x_m
        self.version = 0
        self._cache: OccupancyGrid | None = None

    def integrate(self, pose: Pose2D, scan: LaserScan) -> None:
        laser = pose.ahead(self.mount_x_m)
        lx, ly = laser.x_m, laser.y_m
        ranges = np.asarray(scan.ranges, dtype=np.float64)
        used = integrate_scan(
            self.log_odds, self.origin_m, self.origin_m, self.resolution_m, lx, ly, pose.yaw_rad,
            scan.angles_rad, ranges, np.ones(len(ranges), dtype=np.bool_),
            self.hit, self.miss, self.clamp, self.data, self.occ_threshold, self.free_threshold,
        )  # fmt: skip
        if used:
            self.version += 1
            self._cache = None

    def grid(self) -> OccupancyGrid:
        if self._cache is None:
            snapshot = self.data.copy()
            snapshot.setflags(write=False)
            self._cache = OccupancyGrid(self.resolution_m, self.origin_m, self.origin_m, snapshot)
        return self._cache


class _PoseMapper:
    needs_truth: ClassVar[bool] = False

    def __init__(self, config: MapperConfig, laser: LaserConfig, rng: np.random.Generator) -> None:
        self.map = LogOddsMap(config, laser)
        self.pose = Pose2D()

    def _integrate(self, pose: Pose2D, scan: LaserScan | None) -> Pose2D:
        self.pose = pose
        if scan is not None:
            self.map.integrate(pose, scan)
        return pose

    def grid(self) -> OccupancyGrid:
        return self.map.grid()

    @property
    def map_version(self) -> int:
        return self.map.version


class OdomMapper(_PoseMapper):
    """Maps at the odometry pose (the odom frame starts at the start pose = the map frame)."""

    name: ClassVar[str] = "odom"

    def __init__(self, config: MapperConfig, laser: LaserConfig, rng: np.random.Generator) -> None:
        super().__init__(config, laser, rng)
        self._fix = Pose2D()  # map ← odometry, moved by `relocalise`

    def update(self, odom: Odometry, scan: LaserScan | None, truth: Pose2D | None = None) -> Pose2D:
        return self._integrate(self._fix.compose(odom.pose), scan)

    def relocalise(self, pose: Pose2D, odom: Odometry) -> None:
        """From now on the pose at odometry `odom` is `pose` (`mazebot.relocalise`)."""
        self._fix = pose.compose(odom.pose.inverse())


class TruthMapper(_PoseMapper):
    """Maps at the true pose in the map frame (simulation only; for measuring exploration)."""

    name: ClassVar[str] = "truth"
    needs_truth: ClassVar[bool] = True

    def update(self, odom: Odometry, scan: LaserScan | None, truth: Pose2D | None = None) -> Pose2D:
        if truth is None:
            raise ValueError("the truth mapper needs the true pose (simulation only)")
        return self._integrate(truth, scan)
