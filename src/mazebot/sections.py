"""Typed config sections shared by several components: the robot, its sensors, the contest rules,
the simulator's tick and the grid mapper.

The bottom of the config tree: plain pydantic models with no imports from mazebot. Each
component is constructed with the section(s) it reads (the tree is assembled in
`mazebot.config`); a quantity lives in exactly one field here, everything else derives from it.
"""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict, Field, model_validator

MAX_GRID_CELLS = 4096  # a side of the mapper's grid: 4096² cells of float32 = 64 MB


class Section(BaseModel):
    """Base of every config section: unknown keys are errors, values are frozen."""

    model_config = ConfigDict(extra="forbid", frozen=True)


class RobotConfig(Section):
    """Kobuki base (kobuki_description, turtlebot_bringup smoother.yaml, kobuki_node)."""

    radius_m: float = Field(0.178, gt=0, description="footprint radius, m")
    wheel_separation_m: float = Field(0.230, gt=0, description="m")
    accel_linear_mps2: float = Field(1.0, gt=0, description="linear acceleration limit, m/s²")
    accel_angular_radps2: float = Field(2.0, gt=0, description="angular accel limit, rad/s²")
    cmd_timeout_s: float = Field(0.6, gt=0, description="stop when no command for this long, s")
    max_linear_mps: float = Field(0.7, gt=0, description="hardware speed limit, m/s")
    max_angular_radps: float = Field(3.14, gt=0, description="hardware yaw-rate limit, rad/s")


class LaserConfig(Section):
    """Kinect through depthimage_to_laserscan (turtlebot_bringup 3dsensor.launch)."""

    beams: int = Field(640, ge=1, le=10_000)
    angle_min_rad: float = -0.5216
    angle_increment_rad: float = Field(0.0016367, gt=0)
    range_min_m: float = Field(0.45, ge=0)
    range_max_m: float = Field(10.0, gt=0)
    noise_sigma_m: float = Field(0.01, ge=0, description="Gaussian range noise σ, m")
    rate_hz: float = Field(10.0, gt=0)
    mount_x_m: float = Field(-0.087, description="laser position ahead of the base centre, m")


class OdometryConfig(Section):
    """Wheel encoders + gyro. A wheel-scale bias makes the true path veer against odometry."""

    encoder_noise_frac: float = Field(0.01, ge=0, description="σ of wheel travel, fraction")
    right_wheel_scale: float = Field(
        0.995, gt=0, description="true/commanded right-wheel travel (<1: veers right)"
    )
    gyro_noise_radps: float = Field(0.002, ge=0, description="σ of gyro yaw rate, rad/s")
    gyro_drift_radps: float = Field(0.0005, description="slow gyro bias, rad/s")


class ContestConfig(Section):
    time_limit_s: float = Field(480.0, gt=0, description="run length, s of robot time")
    max_speed_mps: float = Field(0.25, gt=0, description="linear speed limit, m/s")
    near_speed_mps: float = Field(0.10, gt=0, description="limit near obstacles, m/s")
    near_distance_m: float = Field(0.25, gt=0, description="edge-to-obstacle 'near' distance, m")


class SimConfig(Section):
    dt_s: float = Field(0.1, gt=0, description="control tick, s of robot time")
    substeps: int = Field(5, ge=1, description="physics sub-steps per tick")


class MapperConfig(Section):
    resolution_m: float = Field(0.05, gt=0, description="map cell size, m")
    size_m: float = Field(24.0, gt=0, description="side of the square map around the start, m")
    hit_log_odds: float = Field(0.9, gt=0)
    miss_log_odds: float = Field(0.4, gt=0)
    clamp_log_odds: float = Field(5.0, gt=0)

    @model_validator(mode="after")
    def _bounded_grid(self) -> MapperConfig:
        cells = self.size_m / self.resolution_m
        if cells > MAX_GRID_CELLS:
            raise ValueError(
                f"size_m / resolution_m = {cells:.0f} cells a side; at most {MAX_GRID_CELLS} "
                "(a larger cell or a smaller map)"
            )
        return self
