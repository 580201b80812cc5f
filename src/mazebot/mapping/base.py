"""The mapper interface.

A mapper turns odometry and laser scans into an occupancy grid and a pose in the map frame
(the robot's start pose). `update` is called once per tick with the latest odometry and, when
one arrived this tick, the scan. Mappers that need the true pose (only `truth`, for measuring
exploration apart from mapping error) declare `needs_truth`; nothing else ever sees the truth.
A mapper is constructed with its own config section(s) and a seeded generator; the built-in
ones are listed, with how each is built, in `mazebot.plugins`.
"""

from __future__ import annotations

from typing import ClassVar, Protocol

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
