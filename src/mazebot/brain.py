"""The robot's brain for one tick: mapper → strategy → safety governor.

Shared by the simulator loop (`mazebot.runner`) and the ROS node (`mazebot.ros.explorer_node`),
so a robot runs exactly the code that was measured in simulation. Pure: time arrives with the
messages, randomness from the seed. The true pose reaches only a mapper that declares
`needs_truth` (simulation's `truth` mapper), never the strategy.

Seeding: `seed_streams(seed)` is the one split of a run's seed, `SeedSequence(seed).spawn(3)`:
the simulator's generator, the mapper's and the strategy's. The Brain takes the last two from
it, the simulator (the run loop, the ROS simulator node) the first, so one seed gives the same
streams in simulation and on the robot.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mazebot.config import MazebotConfig
from mazebot.explore.base import StrategyOutput
from mazebot.mapping.grid import OccupancyGrid
from mazebot.msgs import LaserScan, Observation, Odometry, Pose2D, Twist
from mazebot.plugins import governor_sections, make_mapper, make_strategy
from mazebot.safety import Governor, GovernorOutput


@dataclass(frozen=True, slots=True)
class SeedStreams:
    sim: np.random.Generator
    mapper: np.random.Generator
    strategy: np.random.Generator


def seed_streams(seed: int) -> SeedStreams:
    """The generators of one run: simulator, mapper, strategy (independent, reproducible)."""
    sim, mapper, strategy = (
        np.random.default_rng(s) for s in np.random.SeedSequence(seed).spawn(3)
    )
    return SeedStreams(sim, mapper, strategy)


@dataclass(frozen=True, slots=True)
class Decision:
    obs: Observation
    grid: OccupancyGrid
    output: StrategyOutput
    governor: GovernorOutput

    @property
    def twist(self) -> Twist:
        return self.governor.twist


class Brain:
    def __init__(self, config: MazebotConfig, strategy: str, mapper: str, seed: int) -> None:
        streams = seed_streams(seed)
        self.config = config
        self.mapper = make_mapper(mapper, config, streams.mapper)
        self.strategy = make_strategy(strategy, config, streams.strategy)
        self.governor = Governor(governor_sections(config))
        self.pose = Pose2D()
        self.scan: LaserScan | None = None
        self._scan_is_new = False

    @property
    def needs_truth(self) -> bool:
        return bool(self.mapper.needs_truth)

    def sense(self, odom: Odometry, scan: LaserScan | None, truth: Pose2D | None = None) -> Pose2D:
        """Fold in the latest odometry and, if one arrived, a scan; returns the pose estimate."""
        self.pose = self.mapper.update(odom, scan, truth if self.needs_truth else None)
        if scan is not None:
            self.scan, self._scan_is_new = scan, True
        return self.pose

    def decide(self, t_s: float, odom: Odometry, bumpers: tuple[bool, bool, bool]) -> Decision:
        grid = self.mapper.grid()
        obs = Observation(t_s, odom, self.scan, self._scan_is_new, bumpers, self.pose)
        self._scan_is_new = False
        out = self.strategy.step(obs, grid, t_s)
        gov = self.governor.step(obs, grid, out.twist, t_s)
        return Decision(obs, grid, out, gov)
