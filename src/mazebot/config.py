"""The config tree of a run: robot, sensors, contest rules, strategies, mappers, SLAM.

The composition root's data: each section is defined by the layer that owns it
(`mazebot.sections`, `mazebot.safety_config`, `mazebot.explore.config`, `mazebot.slam.config`,
`mazebot.recovery_config`, `mazebot.faults_config`)
and only the run loop, the ROS nodes and the CLI see the whole tree; components are handed
their own sections. Loadable from YAML (`load_config`), overridable field by field
(`with_overrides`, e.g. `--time` → `contest.time_limit_s`), dumped into every run's output
(`dump_config`), validated with one-line errors that name the file, the key and what is allowed.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml
from pydantic import BaseModel, ValidationError

from mazebot.errors import ConfigError, did_you_mean
from mazebot.explore.config import StrategiesConfig
from mazebot.faults_config import FaultsConfig
from mazebot.recovery_config import RecoveryConfig
from mazebot.safety_config import SafetyConfig
from mazebot.sections import (
    ContestConfig,
    LaserConfig,
    MapperConfig,
    OdometryConfig,
    RobotConfig,
    Section,
    SimConfig,
)
from mazebot.slam.config import SlamConfig


class MazebotConfig(Section):
    """The whole tree; each component is handed only its own section(s) of it."""

    robot: RobotConfig = RobotConfig()
    laser: LaserConfig = LaserConfig()
    odometry: OdometryConfig = OdometryConfig()
    contest: ContestConfig = ContestConfig()
    sim: SimConfig = SimConfig()
    mapper: MapperConfig = MapperConfig()
    safety: SafetyConfig = SafetyConfig()
    strategies: StrategiesConfig = StrategiesConfig()
    slam: SlamConfig = SlamConfig()
    recovery: RecoveryConfig = RecoveryConfig()
    faults: FaultsConfig = FaultsConfig()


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
    msg = str(e["msg"]).removeprefix("Value error, ")
    return f"{source}: {loc}: {msg}"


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


def with_overrides(
    config: MazebotConfig, values: dict[str, Any], source: str = "override"
) -> MazebotConfig:
    """A validated copy with dotted fields replaced, e.g. {"contest.time_limit_s": 20.0}."""
    data = dump_config(config)
    for dotted, value in values.items():
        *parents, leaf = dotted.split(".")
        node = data
        for part in parents:
            node = node[part]
        node[leaf] = value
    return config_from_dict(data, source)
