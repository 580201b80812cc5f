"""The environment's own options (`gymnasium.make("mazebot/Explore-v0", **options)`).

The robot, its sensors and the contest rules (time limit included) are not here: they come from
the run configuration (`config=`, a `MazebotConfig`, a dict of its sections or a YAML path), the
one home of every quantity. These options only say how the contest is presented to a learner:
which mapper, whether the safety governor sits between action and robot, what the observation
holds and how the reward is made. Bad options raise a one-line `ConfigError`.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from mazebot.config import MazebotConfig, config_from_dict, load_config
from mazebot.errors import ConfigError, did_you_mean


class GymConfig(BaseModel):
    """Options of `mazebot.gym.ExploreEnv` (each one documented in the README's gym section)."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    mapper: str = Field("odom", description="mapper by name: odom | truth | slam")
    governor: bool = Field(
        True, description="the safety governor filters every action (the contest's speed rule)"
    )
    world: str | None = Field(
        None, description="world file used by every reset (default: a random contest maze)"
    )
    nan_range_m: float = Field(
        0.0, ge=0, description="what a NaN beam (no valid return) reads as in the observation, m"
    )
    map_crop_cells: int = Field(
        64, ge=0, description="side of the egocentric map crop, cells (0: no 'map' observation)"
    )
    done_coverage: float = Field(
        0.99, gt=0, le=1, description="coverage at which the maze counts as fully explored"
    )
    reward_per_m2: float = Field(
        1.0, ge=0, description="reward per m² of explorable free space newly known in the map"
    )
    bump_penalty: float = Field(1.0, ge=0, description="penalty per bumper press")
    time_penalty_per_s: float = Field(0.01, ge=0, description="penalty per second of robot time")
    render_size_px: int = Field(760, ge=64, description="side of the rendered picture, px")


def gym_config(options: dict[str, Any], source: str) -> GymConfig:
    """Validate the environment's keyword options; one-line `ConfigError` naming the key."""
    try:
        return GymConfig.model_validate(options)
    except ValidationError as err:
        e = err.errors()[0]
        key = ".".join(str(p) for p in e["loc"])
        names = list(GymConfig.model_fields)
        if e["type"] == "extra_forbidden":
            raise ConfigError(
                f"{source}: unknown option '{key}'{did_you_mean(key, names)}; "
                f"allowed: config, render_mode, {', '.join(names)}"
            ) from None
        raise ConfigError(f"{source}: option '{key}': {e['msg']}") from None


def run_config(config: MazebotConfig | dict[str, Any] | str | Path | None) -> MazebotConfig:
    """The run configuration from what `config=` was given (None: the defaults)."""
    if config is None or isinstance(config, MazebotConfig):
        return config or MazebotConfig()
    if isinstance(config, dict):
        return config_from_dict(config, "config")
    if isinstance(config, str | Path):
        return load_config(config)
    raise ConfigError(
        f"config: expected a MazebotConfig, a dict of sections or a YAML path, "
        f"got {type(config).__name__}"
    )
