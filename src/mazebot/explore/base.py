"""The strategy interface (a small plugin contract, as Nav2's) and the registry.

A strategy is reset with its config and a seeded `numpy.random.Generator`, then stepped once
per tick (0.1 s of robot time) with what the robot senses and the map so far. It returns the
twist it wants, a status, and a JSON-serialisable telemetry dict (its inner state, which the
dashboard draws). Strategies never see the true pose. Every command passes through the safety
governor (`mazebot.safety`) before it reaches the robot.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, ClassVar, Literal, Protocol

import numpy as np

from mazebot.errors import ConfigError, did_you_mean
from mazebot.mapping.grid import OccupancyGrid
from mazebot.msgs import LaserScan, Odometry, Pose2D, Twist

Status = Literal["exploring", "searching", "scanning", "bumper", "done"]


@dataclass(frozen=True, slots=True)
class Observation:
    """What a strategy knows at one tick.

    `odom`: latest odometry (odom frame = start pose as the wheels saw it). `scan`: the latest
    scan (None until the first arrives); `scan_is_new` is True on the tick it arrived.
    `bumpers`: (left, center, right) pressed now. `pose`: the mapper's estimate in the map frame.
    """

    t_s: float
    odom: Odometry
    scan: LaserScan | None
    scan_is_new: bool
    bumpers: tuple[bool, bool, bool]
    pose: Pose2D


@dataclass(frozen=True, slots=True)
class StrategyOutput:
    twist: Twist
    status: Status
    telemetry: dict[str, Any] = field(default_factory=dict)


class Strategy(Protocol):
    name: ClassVar[str]

    def reset(self, config: Any, rng: np.random.Generator) -> None: ...

    def step(self, obs: Observation, grid: OccupancyGrid, t_s: float) -> StrategyOutput: ...


StrategyFactory = Callable[[], Strategy]
_STRATEGIES: dict[str, StrategyFactory] = {}
# Preferred order for "the best strategy available" (first registered name wins).
PREFERENCE = ("frontier", "grid", "wall", "wander")


def register_strategy(name: str) -> Callable[[StrategyFactory], StrategyFactory]:
    def deco(factory: StrategyFactory) -> StrategyFactory:
        _STRATEGIES[name] = factory
        return factory

    return deco


def _load_builtin() -> None:
    import importlib

    for mod in ("wander", "grid", "wall", "frontier"):
        try:
            importlib.import_module(f"mazebot.explore.{mod}")
        except ModuleNotFoundError as err:
            if err.name != f"mazebot.explore.{mod}":
                raise


def strategy_names() -> list[str]:
    _load_builtin()
    return sorted(_STRATEGIES)


def best_strategy() -> str:
    _load_builtin()
    return next(n for n in PREFERENCE if n in _STRATEGIES)


def make_strategy(name: str) -> Strategy:
    _load_builtin()
    if name not in _STRATEGIES:
        raise ConfigError(
            f"strategy: unknown strategy '{name}'{did_you_mean(name, _STRATEGIES)}; "
            f"choose one of {', '.join(sorted(_STRATEGIES))}"
        )
    return _STRATEGIES[name]()
