"""Odometry as a Kobuki reports it: wheel-encoder travel for distance, a gyro for heading.

The true motion of the base comes from the wheels' true travel; the encoders report the
commanded travel with Gaussian noise, so a wheel whose true scale is not 1 (`right_wheel_scale`)
makes the robot veer while odometry believes it drives straight — the report's §4.3. The gyro
integrates the true yaw rate plus white noise and a slow constant bias. Nothing here reads a
clock: each update is given its time step.
"""

from __future__ import annotations

import math

import numpy as np

from mazebot.config import OdometryConfig
from mazebot.msgs import Pose2D, wrap_angle


class OdometryModel:
    def __init__(self, config: OdometryConfig, rng: np.random.Generator) -> None:
        self.config = config
        self.rng = rng
        self.pose = Pose2D()

    def reset(self) -> None:
        self.pose = Pose2D()

    def update(self, left_m: float, right_m: float, true_dyaw_rad: float, dt_s: float) -> Pose2D:
        """Fold in one step: encoder wheel travel (as measured) and the true yaw change."""
        c = self.config
        if c.encoder_noise_frac > 0:
            left_m += self.rng.normal(0.0, c.encoder_noise_frac * abs(left_m) + 1e-9)
            right_m += self.rng.normal(0.0, c.encoder_noise_frac * abs(right_m) + 1e-9)
        ds = 0.5 * (left_m + right_m)
        gyro_dyaw = true_dyaw_rad + c.gyro_drift_radps * dt_s
        if c.gyro_noise_radps > 0:
            gyro_dyaw += self.rng.normal(0.0, c.gyro_noise_radps * math.sqrt(dt_s))
        mid = self.pose.yaw_rad + 0.5 * gyro_dyaw
        self.pose = Pose2D(
            self.pose.x_m + ds * math.cos(mid),
            self.pose.y_m + ds * math.sin(mid),
            wrap_angle(self.pose.yaw_rad + gyro_dyaw),
        )
        return self.pose
