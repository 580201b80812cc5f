"""The live `slam` mapper: mazebot's particle filter behind the Mapper protocol.

Listed as "slam" in `mazebot.plugins` (`mazebot run --mapper slam`), built with the
`slam.live` filter config. Every tick's odometry and, when present,
scan go to a `ParticleFilter` (which processes a scan only after its motion thresholds). The map
frame is the robot's start pose, as for the `odom` mapper: the filter starts at the odometry
pose of the first scan. Between processed scans the pose is the best particle's last corrected
pose composed with the odometry since. With `heading_bias_window_s` > 0 (the live default) the
odometry first passes `HeadingBias`, which learns the gyro's slow heading bias from the filter's
headings and takes it out of every increment; the filter, the pose between scans and
`relocalise` all see that corrected odometry. With `compass_sigma_rad` > 0 (the live default)
each processed scan also gives the filter a heading reading from the straight walls in view
(`WallCompass`), folded into the particles' heading prior.
"""

from __future__ import annotations

from typing import ClassVar

import numpy as np

from mazebot.mapping.grid import OccupancyGrid
from mazebot.msgs import LaserScan, Odometry, Pose2D
from mazebot.sections import LaserConfig
from mazebot.slam.config import FilterConfig
from mazebot.slam.filter import ParticleFilter
from mazebot.slam.heading_bias import HeadingBias
from mazebot.slam.wall_compass import WallCompass


class SlamMapper:
    name: ClassVar[str] = "slam"
    needs_truth: ClassVar[bool] = False

    def __init__(self, config: FilterConfig, laser: LaserConfig, rng: np.random.Generator) -> None:
        self.slam_config = config
        self.rng = rng
        self.mount = Pose2D(laser.mount_x_m, 0.0, 0.0)
        self.filter: ParticleFilter | None = None
        self._empty = OccupancyGrid(config.resolution_m, 0.0, 0.0, np.full((1, 1), -1, np.int8))
        self.bias = HeadingBias(
            config.heading_bias_window_s, config.heading_bias_min_span_s,
            config.heading_bias_max_radps,
        )  # fmt: skip
        self.compass = WallCompass(
            config.compass_sigma_rad, config.compass_window_rad, config.compass_kernel_rad,
            config.compass_min_support_m, config.compass_min_agree,
        )  # fmt: skip

    def update(self, odom: Odometry, scan: LaserScan | None, truth: Pose2D | None = None) -> Pose2D:
        pose = self.bias.correct(odom.pose, odom.stamp_s)
        if scan is not None:
            if self.filter is None:
                self.filter = ParticleFilter(self.slam_config, self.rng, self.mount, pose)
            pf = self.filter
            heading = None
            if pf.last_odom is not None and pf.due(pose):
                heading = self.compass.heading(scan, self._between_scans(pf, pose).yaw_rad)
            if pf.step(pose, scan, heading, self.compass.sigma_rad):
                yaw = pf.best_pose().yaw_rad
                self.bias.observe(odom.pose.yaw_rad, yaw, odom.stamp_s)
                self.compass.learn(scan, yaw)
        pf = self.filter
        if pf is None or pf.last_odom is None:
            return pose
        return self._between_scans(pf, pose)

    @staticmethod
    def _between_scans(pf: ParticleFilter, pose: Pose2D) -> Pose2D:
        """The best particle's last corrected pose composed with the odometry since."""
        assert pf.last_odom is not None
        return pf.best_pose().compose(pose.relative_to(pf.last_odom))

    def relocalise(self, pose: Pose2D, odom: Odometry) -> None:
        """From now on the pose at odometry `odom` is `pose` (`mazebot.relocalise`): every
        particle takes the best one's map and this pose."""
        if self.filter is not None:
            self.filter.relocalise(pose, self.bias.correct(odom.pose, odom.stamp_s))
            self.bias.restart_fit()

    def grid(self) -> OccupancyGrid:
        return self._empty if self.filter is None else self.filter.grid()

    @property
    def map_version(self) -> int:
        return 0 if self.filter is None else self.filter.map_version
