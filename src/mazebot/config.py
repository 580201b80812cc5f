"""One typed configuration for a run: robot, sensors, contest rules, strategies, mappers, SLAM.

Loadable from YAML (`load_config`), dumped into every run's output (`dump_config`), validated
with one-line errors that name the file, the key and what is allowed.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError

from mazebot.errors import ConfigError, did_you_mean
from mazebot.explore.config import StrategiesConfig
from mazebot.safety_config import SafetyConfig
from mazebot.slam.config import SlamConfig


class _Section(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class RobotConfig(_Section):
    """Kobuki base (kobuki_description, turtlebot_bringup smoother.yaml, kobuki_node)."""

    radius_m: float = Field(0.178, gt=0, description="footprint radius, m")
    wheel_separation_m: float = Field(0.230, gt=0, description="m")
    wheel_radius_m: float = Field(0.035, gt=0, description="m")
    accel_linear_mps2: float = Field(1.0, gt=0, description="linear acceleration limit, m/s²")
    accel_angular_radps2: float = Field(2.0, gt=0, description="angular accel limit, rad/s²")
    cmd_timeout_s: float = Field(0.6, gt=0, description="stop when no command for this long, s")
    max_linear_mps: float = Field(0.7, gt=0, description="hardware speed limit, m/s")
    max_angular_radps: float = Field(3.14, gt=0, description="hardware yaw-rate limit, rad/s")


class LaserConfig(_Section):
    """Kinect through depthimage_to_laserscan (turtlebot_bringup 3dsensor.launch)."""

    beams: int = Field(640, ge=1)
    angle_min_rad: float = -0.5216
    angle_increment_rad: float = Field(0.0016367, gt=0)
    range_min_m: float = Field(0.45, ge=0)
    range_max_m: float = Field(10.0, gt=0)
    noise_sigma_m: float = Field(0.01, ge=0, description="Gaussian range noise σ, m")
    rate_hz: float = Field(10.0, gt=0)
    mount_x_m: float = Field(-0.087, description="laser position ahead of the base centre, m")


class OdometryConfig(_Section):
    """Wheel encoders + gyro. A wheel-scale bias makes the true path veer against odometry."""

    encoder_noise_frac: float = Field(0.01, ge=0, description="σ of wheel travel, fraction")
    right_wheel_scale: float = Field(
        0.995, gt=0, description="true/commanded right-wheel travel (<1: veers right)"
    )
    gyro_noise_radps: float = Field(0.002, ge=0, description="σ of gyro yaw rate, rad/s")
    gyro_drift_radps: float = Field(0.0005, description="slow gyro bias, rad/s")


class ContestConfig(_Section):
    time_limit_s: float = Field(480.0, gt=0, description="run length, s of robot time")
    max_speed_mps: float = Field(0.25, gt=0, description="linear speed limit, m/s")
    near_speed_mps: float = Field(0.10, gt=0, description="limit near obstacles, m/s")
    near_distance_m: float = Field(0.25, gt=0, description="edge-to-obstacle 'near' distance, m")


class SimConfig(_Section):
    dt_s: float = Field(0.1, gt=0, description="control tick, s of robot time")
    substeps: int = Field(5, ge=1, description="physics sub-steps per tick")


class MapperConfig(_Section):
    resolution_m: float = Field(0.05, gt=0, description="map cell size, m")
    size_m: float = Field(24.0, gt=0, description="side of the square map around the start, m")
    hit_log_odds: float = Field(0.9, gt=0)
    miss_log_odds: float = Field(0.4, gt=0)
    clamp_log_odds: float = Field(5.0, gt=0)


class MazebotConfig(_Section):
    robot: RobotConfig = RobotConfig()
    laser: LaserConfig = LaserConfig()
    odometry: OdometryConfig = OdometryConfig()
    contest: ContestConfig = ContestConfig()
    sim: SimConfig = SimConfig()
    mapper: MapperConfig = MapperConfig()
    safety: SafetyConfig = SafetyConfig()
    strategies: StrategiesConfig = StrategiesConfig()
    slam: SlamConfig = SlamConfig()


def _format_validation(source: str, err: ValidationError, model: type[BaseModel]) -> str:
    e = err.errors()[0]
    loc = ".".join(str(p) for p in e["loc"])
    if e["type"] == "extra_forbidden":
        parent: Any = model
        for part in e["loc"][:-1]:
            parent = parent.model_fields[str(part)].annotation
        names = list(getattr(parent, "model_fields", {}))
        key = str(e["loc"][-1])
        return (
            f"{source}: unknown key '{loc}'{did_you_mean(key, names)}; allowed: {', '.join(names)}"
        )
    return f"{source}: {loc}: {e['msg']}"


def config_from_dict(data: dict[str, Any], source: str = "config") -> MazebotConfig:
    try:
        return MazebotConfig.model_validate(data)
    except ValidationError as err:
        raise ConfigError(_format_validation(source, err, MazebotConfig)) from None


def load_config(path: str | Path | None) -> MazebotConfig:
    """Load a YAML config (missing sections take defaults); None gives the defaults."""
    if path is None:
        return MazebotConfig()
    p = Path(path)
    try:
        data = yaml.safe_load(p.read_text()) or {}
    except OSError as err:
        raise ConfigError(f"{p}: cannot read config ({err.strerror}); pass a YAML file") from None
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None)
        where = f" at line {mark.line + 1}" if mark else ""
        raise ConfigError(f"{p}: not valid YAML{where}; fix the syntax") from None
    if not isinstance(data, dict):
        raise ConfigError(f"{p}: the top level must be a mapping of sections, e.g. 'robot:'")
    return config_from_dict(data, str(p))


def dump_config(config: MazebotConfig) -> dict[str, Any]:
    return config.model_dump(mode="json")
