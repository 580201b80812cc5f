"""A Kinect-like laser (depthimage_to_laserscan): exact ray casts, Gaussian noise, NaN gaps.

Beam i points at angle_min + i·angle_increment in the laser frame, which sits `mount_x_m`
ahead of the base centre (negative: behind) with the base's heading. Ranges outside
[range_min, range_max] are NaN, as the real driver publishes them.
"""

from __future__ import annotations

import numpy as np

from mazebot.msgs import LaserScan, Pose2D
from mazebot.sections import LaserConfig
from mazebot.sim.geometry import WorldGeometry


def scan_from_config(c: LaserConfig, stamp_s: float, ranges: np.ndarray) -> LaserScan:
    """A LaserScan with the geometry of the configured laser and the given ranges."""
    return LaserScan(
        stamp_s=stamp_s,
        angle_min=c.angle_min_rad,
        angle_max=c.angle_min_rad + c.angle_increment_rad * (c.beams - 1),
        angle_increment=c.angle_increment_rad,
        range_min=c.range_min_m,
        range_max=c.range_max_m,
        ranges=ranges,
    )


class Laser:
    def __init__(self, config: LaserConfig, geometry: WorldGeometry) -> None:
        self.config = config
        self.geometry = geometry
        self._offsets = config.angle_min_rad + config.angle_increment_rad * np.arange(config.beams)

    def origin(self, pose: Pose2D) -> tuple[float, float]:
        """The laser's position in the world for a base pose."""
        laser = pose.ahead(self.config.mount_x_m)
        return laser.x_m, laser.y_m

    def scan(self, pose: Pose2D, stamp_s: float, rng: np.random.Generator) -> LaserScan:
        c = self.config
        ox, oy = self.origin(pose)
        ranges = self.geometry.cast(ox, oy, pose.yaw_rad + self._offsets, c.range_max_m + 1.0)
        if c.noise_sigma_m > 0:
            ranges = ranges + rng.normal(0.0, c.noise_sigma_m, ranges.shape)
        ranges[(ranges < c.range_min_m) | (ranges > c.range_max_m)] = np.nan
        ranges.setflags(write=False)
        return scan_from_config(c, stamp_s, ranges)
