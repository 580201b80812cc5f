"""The mapper interface and its registry.

A mapper turns odometry and laser scans into an occupancy grid and a pose in the map frame
(the robot's start pose). `update` is called once per tick with the latest odometry and, when
one arrived this tick, the scan. Mappers that need the true pose (only `truth`, for measuring
exploration apart from mapping error) declare `needs_truth`; nothing else ever sees the truth.
"""

from __future__ import annotations

import contextlib
from collections.abc import Callable
from typing import Any, ClassVar, Protocol

import numpy as np

from mazebot.errors import ConfigError, did_you_mean
from mazebot.mapping.grid import OccupancyGrid
from mazebot.msgs import LaserScan, Odometry, Pose2D


class Mapper(Protocol):
    name: ClassVar[str]
    needs_truth: ClassVar[bool]

    def update(self, odom: Odometry, scan: LaserScan | None, truth: Pose2D | None = None) -> Pose2D:
        """Fold in one tick; return the pose estimate in the map frame."""
        ...

    def grid(self) -> OccupancyGrid:
        """The current map (cheap to call each tick; may return a cached snapshot)."""
        ...

    @property
    def map_version(self) -> int:
        """Increments whenever the map changes (the dashboard sends maps only on change)."""
        ...


MapperFactory = Callable[[Any, np.random.Generator], Mapper]
_MAPPERS: dict[str, MapperFactory] = {}


def register_mapper(name: str) -> Callable[[MapperFactory], MapperFactory]:
    def deco(factory: MapperFactory) -> MapperFactory:
        _MAPPERS[name] = factory
        return factory

    return deco


def mapper_names() -> list[str]:
    _load_builtin()
    return sorted(_MAPPERS)


def make_mapper(name: str, config: Any, rng: np.random.Generator) -> Mapper:
    """Build a mapper by name from the full run config."""
    _load_builtin()
    if name not in _MAPPERS:
        raise ConfigError(
            f"mapper: unknown mapper '{name}'{did_you_mean(name, _MAPPERS)}; "
            f"choose one of {', '.join(sorted(_MAPPERS))}"
        )
    return _MAPPERS[name](config, rng)


def _load_builtin() -> None:
    import mazebot.mapping.odom_mapper

    with contextlib.suppress(ModuleNotFoundError):  # SLAM registers itself when present
        import mazebot.slam.mapper  # noqa: F401
