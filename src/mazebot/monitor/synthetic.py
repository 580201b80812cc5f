"""A scripted stream of telemetry Frames, for exercising sinks without a simulator.

`synthetic_frames(n)` is deterministic: the robot drives a circle of radius 1 m around (0, 1)
in the map frame, the map reveals a disc that grows with time (a new `map_version` every
`map_every` ticks), the scan sees a wall 2 m ahead (NaN at the edges), the centre bumper is
pressed on ticks listed in `bump_ticks`, and `strategy_state` looks like the grid strategy's.
"""

from __future__ import annotations

import math
from collections.abc import Iterator

import numpy as np

from mazebot.mapping.grid import FREE, OCCUPIED, UNKNOWN, OccupancyGrid
from mazebot.msgs import LaserScan, Pose2D, Twist
from mazebot.sections import LaserConfig, RobotConfig
from mazebot.telemetry import Frame

TICK_S = 0.1
ROBOT, LASER = RobotConfig(), LaserConfig()  # the built-in robot the frames describe
BEAMS = 640


def _grid(radius_m: float) -> OccupancyGrid:
    res, size = 0.05, 120
    data = np.full((size, size), UNKNOWN, dtype=np.int8)
    ys, xs = np.mgrid[0:size, 0:size]
    cx, cy = (xs + 0.5) * res - 3.0, (ys + 0.5) * res - 2.0
    d = np.hypot(cx, cy - 1.0)
    data[d <= radius_m] = FREE
    data[(d > radius_m) & (d <= radius_m + 0.05)] = OCCUPIED
    return OccupancyGrid(res, -3.0, -2.0, data)


def synthetic_frames(
    n: int,
    *,
    map_every: int = 5,
    bump_ticks: tuple[int, ...] = (30, 31, 32),
    time_limit_s: float = 480.0,
) -> Iterator[Frame]:
    angles = -0.5216 + 0.0016367 * np.arange(BEAMS)
    ranges = (2.0 / np.cos(angles)).astype(np.float64)
    ranges[:20] = np.nan
    grid, version = _grid(0.3), 0
    for k in range(n):
        t = k * TICK_S
        if k % map_every == 0:
            version = k // map_every
            grid = _grid(min(0.3 + 0.02 * version, 2.5))
        a = 0.2 * t  # 0.2 m/s on a 1 m circle
        pose = Pose2D(math.sin(a), 1.0 - math.cos(a), a)
        pressed = k in bump_ticks
        scan = LaserScan(t, -0.5216, 0.5243, 0.0016367, 0.45, 10.0, ranges + 0.001 * (k % 7))
        perception = np.full((20, 20), -1, dtype=np.int64)
        perception[10, 10 : 10 + min(k // 10, 9)] = 1
        perception[12, 12] = -2
        yield Frame(
            t_s=t,
            time_limit_s=time_limit_s,
            tick_s=TICK_S,
            pose=pose,
            odom_pose=Pose2D(pose.x_m * 1.01, pose.y_m, pose.yaw_rad),
            cmd=Twist(0.2, 0.2),
            desired=Twist(0.2, 0.2),
            velocity=Twist(0.2, 0.2),
            scan=scan,
            scan_is_new=True,
            bumpers=(False, pressed, False),
            strategy="grid",
            status="bumper" if pressed else "exploring",
            strategy_state={
                "perception_grid": perception,
                "robot_cell": [10, 10 + min(k // 10, 9)],
                "direction": int(((a % (2 * math.pi)) + math.pi / 8) // (math.pi / 4)) % 8,
                "neighbour_scores": [np.float64(s) for s in range(8)],
                "mode": "explore",
                "front_m": float("nan") if k % 11 == 0 else 2.0,
            },
            safety_state={"state": "ok", "reason": "", "cap_mps": 0.25},
            grid=grid,
            map_version=version,
            robot_radius_m=ROBOT.radius_m,
            laser_mount_x_m=LASER.mount_x_m,
            true_pose_map=Pose2D(pose.x_m + 0.01, pose.y_m, pose.yaw_rad),
            coverage=min(1.0, k / max(n, 1)),
            violation=k == 40,
            min_obstacle_edge_m=0.5,
        )
