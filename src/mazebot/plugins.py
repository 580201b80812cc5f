"""The built-in strategies and mappers: one explicit table each, and how each is built.

The only place that maps a name (`--strategy`, `--mapper`) to a class, and the place where the
config tree is cut into the section(s) each one is constructed with, so a component never sees
settings it does not own. Every import is explicit: a missing dependency of a built-in fails
loudly here instead of silently removing a name. To add one: write the class behind the
protocol (`mazebot.explore.base.Strategy`, `mazebot.mapping.base.Mapper`), give it a typed
config section, and add a row below. `simulator_sections` and `governor_sections` cut the
sections of the simulator and the safety governor the same way.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping

import numpy as np

from mazebot.config import MazebotConfig
from mazebot.errors import ConfigError, did_you_mean
from mazebot.explore.base import Strategy
from mazebot.explore.frontier import FrontierExplorer
from mazebot.explore.grid import GridExplorer
from mazebot.explore.nbv import NbvExplorer
from mazebot.explore.wall import WallFollower
from mazebot.explore.wander import Wander
from mazebot.mapping.base import Mapper
from mazebot.mapping.odom_mapper import OdomMapper, TruthMapper
from mazebot.safety import GovernorSections
from mazebot.sim.simulator import SimSections
from mazebot.slam.mapper import SlamMapper

StrategyBuilder = Callable[[MazebotConfig, np.random.Generator], Strategy]
MapperBuilder = Callable[[MazebotConfig, np.random.Generator], Mapper]

STRATEGIES: Mapping[str, StrategyBuilder] = {
    "nbv": lambda c, rng: NbvExplorer(c.strategies.nbv, c.robot, c.laser, rng, c.safety.map_pass_m),
    # the explore_lite-style reference (the default before nbv), under both names
    "explore_lite": lambda c, rng: FrontierExplorer(c.strategies.frontier, c.robot, rng),
    "frontier": lambda c, rng: FrontierExplorer(c.strategies.frontier, c.robot, rng),
    "grid": lambda c, rng: GridExplorer(c.strategies.grid, c.contest, rng),
    "wall": lambda c, rng: WallFollower(c.strategies.wall, c.robot, c.laser, rng),
    "wander": lambda c, rng: Wander(c.strategies.wander, rng),
}
MAPPERS: Mapping[str, MapperBuilder] = {
    "slam": lambda c, rng: SlamMapper(c.slam.live, c.laser, rng),
    "odom": lambda c, rng: OdomMapper(c.mapper, c.laser, rng),
    "truth": lambda c, rng: TruthMapper(c.mapper, c.laser, rng),
}
# The defaults of `mazebot run`, `mazebot ros explore` and `RunSpec` alike.
DEFAULT_STRATEGY = "nbv"
DEFAULT_MAPPER = "slam"


def strategy_names() -> list[str]:
    return sorted(STRATEGIES)


def mapper_names() -> list[str]:
    return sorted(MAPPERS)


def check_strategy(name: str, option: str = "strategy") -> str:
    """`name` if it is a built-in strategy, else a one-line ConfigError naming the choices."""
    return _check(name, STRATEGIES, option, "strategy")


def check_mapper(name: str, option: str = "mapper") -> str:
    """`name` if it is a built-in mapper, else a one-line ConfigError naming the choices."""
    return _check(name, MAPPERS, option, "mapper")


def make_strategy(name: str, config: MazebotConfig, rng: np.random.Generator) -> Strategy:
    return STRATEGIES[check_strategy(name)](config, rng)


def make_mapper(name: str, config: MazebotConfig, rng: np.random.Generator) -> Mapper:
    return MAPPERS[check_mapper(name)](config, rng)


def _check(name: str, table: Mapping[str, object], option: str, what: str) -> str:
    if name not in table:
        raise ConfigError(
            f"{option}: unknown {what} '{name}'{did_you_mean(name, list(table))}; "
            f"choose one of {', '.join(sorted(table))}"
        )
    return name


def simulator_sections(config: MazebotConfig) -> SimSections:
    return SimSections(config.robot, config.laser, config.odometry, config.contest, config.sim)


def governor_sections(config: MazebotConfig) -> GovernorSections:
    return GovernorSections(config.safety, config.contest, config.robot, config.laser, config.sim)
