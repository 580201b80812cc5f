"""The robot's brain for one tick: mapper → strategy → safety governor.

Shared by the simulator loop (`mazebot.runner`) and the ROS node (`mazebot.ros.explorer_node`),
so a robot runs exactly the code that was measured in simulation. Pure: time arrives with the
messages, randomness from the generators passed in. The true pose reaches only a mapper that
declares `needs_truth` (simulation's `truth` mapper), never the strategy.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from mazebot.explore.base import Observation, StrategyOutput, make_strategy
from mazebot.mapping.base import make_mapper
from mazebot.mapping.grid import OccupancyGrid
from mazebot.msgs import LaserScan, Odometry, Pose2D, Twist
from mazebot.safety import Governor, GovernorOutput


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
    def __init__(
        self,
        config: Any,
        strategy: str,
        mapper: str,
        map_rng: np.random.Generator,
        strategy_rng: np.random.Generator,
    ) -> None:
        self.config = config
        self.mapper = make_mapper(mapper, config, map_rng)
        self.strategy = make_strategy(strategy)
        self.strategy.reset(config, strategy_rng)
        self.governor = Governor(config)
        self.governor.reset()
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
