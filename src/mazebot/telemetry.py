"""Telemetry: one frame per tick, the picture a run makes visible.

The run loop (`mazebot.run`) builds a `Frame` every tick and hands it to every `FrameSink`
(the recorder, the live dashboard). Frames hold plain values and numpy arrays; sinks serialise
them. The map is referenced, not copied: `map_version` changes exactly when the map changes, so
a sink sends or writes the grid only then. Fields known only in simulation are None on a robot.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Protocol

from mazebot.mapping.grid import OccupancyGrid
from mazebot.msgs import LaserScan, Pose2D, Twist


@dataclass(frozen=True, slots=True, eq=False)
class Frame:
    t_s: float  # robot time since the start
    time_limit_s: float  # the config's contest.time_limit_s
    tick_s: float  # the config's sim.dt_s (the control tick)
    pose: Pose2D  # the mapper's estimate, map frame
    odom_pose: Pose2D  # odometry, odom frame
    cmd: Twist  # what the governor sent to the base
    desired: Twist  # what the strategy asked for
    velocity: Twist  # the base's measured velocity (odometry twist)
    scan: LaserScan | None  # the latest scan (new when scan_is_new)
    scan_is_new: bool
    bumpers: tuple[bool, bool, bool]  # left, center, right
    strategy: str
    status: str
    strategy_state: dict[str, Any]  # the strategy's own telemetry (JSON-serialisable)
    safety_state: dict[str, Any]  # the governor's state (JSON-serialisable)
    grid: OccupancyGrid
    map_version: int
    robot_radius_m: float  # the config's robot.radius_m (the dashboard draws the footprint)
    laser_mount_x_m: float  # the config's laser.mount_x_m (where the dashboard's rays start)
    # simulation only
    true_pose_map: Pose2D | None = None  # the true pose expressed in the map frame
    coverage: float | None = None  # coverage so far (updated every 1 s of robot time)
    violation: bool | None = None  # did this tick break the speed rule (ground truth)?
    min_obstacle_edge_m: float | None = None  # true edge-to-obstacle distance
    extra: dict[str, Any] = field(default_factory=dict)


class FrameSink(Protocol):
    def on_frame(self, frame: Frame) -> None: ...

    def close(self) -> None: ...
