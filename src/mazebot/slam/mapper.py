"""The live `slam` mapper: mazebot's particle filter behind the Mapper protocol.

Registered as "slam" (`mazebot run --mapper slam`). Every tick's odometry and, when present,
scan go to a `ParticleFilter` (which processes a scan only after its motion thresholds). The map
frame is the robot's start pose, as for the `odom` mapper: the filter starts at the odometry
pose of the first scan. Between processed scans the pose is the best particle's last corrected
pose composed with the odometry since.
"""

from __future__ import annotations

from typing import ClassVar

import numpy as np

from mazebot.mapping.base import register_mapper
from mazebot.mapping.grid import OccupancyGrid
from mazebot.msgs import LaserScan, Odometry, Pose2D
from mazebot.slam.config import SlamConfig
from mazebot.slam.filter import ParticleFilter


def live_config(c: SlamConfig) -> SlamConfig:
    """The filter settings of the live mapper: the `live_*` fields override their offline twins."""
    k = c.live_noise_scale
    kr = c.live_rotation_noise_scale
    return c.model_copy(
        update={
            "particles": c.live_particles,
            "threads": c.live_threads,
            "point_to_line": c.live_point_to_line,
            "linear_update_m": c.live_linear_update_m,
            "angular_update_rad": c.live_angular_update_rad,
            "proposal": c.live_proposal,
            "match_from": c.live_match_from,
            "odometry_weight": c.live_odometry_weight,
            "srr": k * c.srr,
            "srt": kr * c.srt,
            "str_": k * c.str_,
            "stt": kr * c.stt,
            "min_sigma_m": k * c.min_sigma_m,
            "min_sigma_rad": k * c.min_sigma_rad,
        }
    )


@register_mapper("slam")
class SlamMapper:
    name: ClassVar[str] = "slam"
    needs_truth: ClassVar[bool] = False

    def __init__(self, config, rng: np.random.Generator) -> None:
        self.config = config
        self.slam_config = live_config(config.slam)
        self.rng = rng
        self.mount = Pose2D(config.laser.mount_x_m, 0.0, 0.0)
        self.filter: ParticleFilter | None = None
        self._empty = OccupancyGrid(
            config.slam.resolution_m, 0.0, 0.0, np.full((1, 1), -1, np.int8)
        )

    def update(self, odom: Odometry, scan: LaserScan | None, truth: Pose2D | None = None) -> Pose2D:
        if scan is not None:
            if self.filter is None:
                self.filter = ParticleFilter(self.slam_config, self.rng, self.mount, odom.pose)
            self.filter.step(odom.pose, scan)
        pf = self.filter
        if pf is None or pf.last_odom is None:
            return odom.pose
        return pf.best_pose().compose(odom.pose.relative_to(pf.last_odom))

    def grid(self) -> OccupancyGrid:
        return self._empty if self.filter is None else self.filter.grid()

    @property
    def map_version(self) -> int:
        return 0 if self.filter is None else self.filter.map_version
