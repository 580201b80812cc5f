"""Odometry as a Kobuki reports it: wheel-encoder travel for distance, a gyro for heading.

The true motion of the base comes from the wheels' true travel; the encoders report the
commanded travel with Gaussian noise, so a wheel whose true scale is not 1 (`right_wheel_scale`)
makes the robot veer while odometry believes it drives straight — the report's §4.3. Wheels
that spin against an obstacle still count travel, as real encoders do. The gyro integrates the
true yaw rate plus white noise and a slow constant bias. Noise arrives as standard-normal draws
from the caller's generator, so the compiled kernel stays deterministic.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numba

from mazebot.angles import wrap_angle
from mazebot.sections import OdometryConfig

# `mazebot.angles.wrap_angle` compiled for the kernels (one source for every wrap).
wrap_angle_nb = numba.njit(cache=True)(wrap_angle)


@numba.njit(cache=True)
def odometry_increment(
    ox: float,
    oy: float,
    oyaw: float,
    left_m: float,
    right_m: float,
    true_dyaw_rad: float,
    dt_s: float,
    noise_frac: float,
    drift_radps: float,
    gyro_noise_radps: float,
    z_left: float,
    z_right: float,
    z_gyro: float,
) -> tuple[float, float, float]:  # pragma: no cover - compiled
    """One odometry step from measured wheel travel and the true yaw change."""  # fmt: skip
    left_m += z_left * (noise_frac * abs(left_m) + 1e-12)
    right_m += z_right * (noise_frac * abs(right_m) + 1e-12)
    ds = 0.5 * (left_m + right_m)
    gyro = true_dyaw_rad + drift_radps * dt_s + z_gyro * gyro_noise_radps * math.sqrt(dt_s)
    mid = oyaw + 0.5 * gyro
    yaw = oyaw + gyro
    yaw = wrap_angle_nb(yaw)
    return ox + ds * math.cos(mid), oy + ds * math.sin(mid), yaw


class OdometryNoise(NamedTuple):
    """The odometry section as the compiled kernels take it (floats)."""

    encoder_noise_frac: float
    gyro_drift_radps: float
    gyro_noise_radps: float


def odometry_noise(c: OdometryConfig) -> OdometryNoise:
    return OdometryNoise(
        float(c.encoder_noise_frac), float(c.gyro_drift_radps), float(c.gyro_noise_radps)
    )
