"""The world model: an arena of walls with static boxes and cylinders, and a start pose.

Pure geometry, no I/O. Coordinates are metres in the world frame; the arena's walls enclose
[0, width] × [0, height]. `distance_to_obstacles` is the exact Euclidean distance from points to
the nearest obstacle surface or wall (negative inside an obstacle or outside the arena); the
simulator, the measures and the maze generator all use it, so they agree on the geometry.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from mazebot.msgs import Pose2D, wrap_angle
from mazebot.sections import RobotConfig

# The default robot's radius: the config tree's `robot.radius_m` (its one home). Functions of
# this layer take `radius_m` and default to it; runs pass the configured robot's.
ROBOT_RADIUS_M = RobotConfig().radius_m


def pose_from_deg(x_m: float, y_m: float, yaw_deg: float) -> Pose2D:
    """The start pose for a yaw in degrees, as `load_world` builds it (yaw wrapped to [-π, π))."""
    return Pose2D(float(x_m), float(y_m), wrap_angle(math.radians(yaw_deg)))


MAX_ARENA_M = 50.0  # a side; the contest's is 4.87 m, the course's Gazebo worlds up to 5.85 m


@dataclass(frozen=True, slots=True)
class Box:
    """A box: centre (x, y), `length_m` along its yaw, `width_m` across it."""

    x_m: float
    y_m: float
    length_m: float
    width_m: float
    yaw_deg: float = 0.0

    @property
    def yaw_rad(self) -> float:
        return math.radians(self.yaw_deg)

    def corners(self) -> np.ndarray:
        """The four corners, counter-clockwise, shape (4, 2)."""
        c, s = math.cos(self.yaw_rad), math.sin(self.yaw_rad)
        hl, hw = self.length_m / 2, self.width_m / 2
        local = np.array([[hl, hw], [-hl, hw], [-hl, -hw], [hl, -hw]])
        rot = np.array([[c, -s], [s, c]])
        return local @ rot.T + np.array([self.x_m, self.y_m])


@dataclass(frozen=True, slots=True)
class Cylinder:
    """A cylinder standing on the floor: centre (x, y) and radius."""

    x_m: float
    y_m: float
    radius_m: float


Obstacle = Box | Cylinder


@dataclass(frozen=True, slots=True)
class World:
    """A contest maze. `start` is None until a generator or the user picks one."""

    width_m: float
    height_m: float
    obstacles: tuple[Obstacle, ...] = ()
    start: Pose2D | None = None
    name: str = "maze"

    def with_start(self, start: Pose2D) -> World:
        return World(self.width_m, self.height_m, self.obstacles, start, self.name)

    @property
    def boxes(self) -> tuple[Box, ...]:
        return tuple(o for o in self.obstacles if isinstance(o, Box))

    @property
    def cylinders(self) -> tuple[Cylinder, ...]:
        return tuple(o for o in self.obstacles if isinstance(o, Cylinder))


def _box_distance(box: Box, px: np.ndarray, py: np.ndarray) -> np.ndarray:
    """Signed distance from points to a box (negative inside)."""
    c, s = math.cos(box.yaw_rad), math.sin(box.yaw_rad)
    dx, dy = px - box.x_m, py - box.y_m
    lx = np.abs(c * dx + s * dy) - box.length_m / 2
    ly = np.abs(-s * dx + c * dy) - box.width_m / 2
    outside = np.hypot(np.maximum(lx, 0.0), np.maximum(ly, 0.0))
    inside = np.minimum(np.maximum(lx, ly), 0.0)
    return outside + inside


def obstacle_distances(world: World, px: np.ndarray, py: np.ndarray) -> np.ndarray:
    """Signed distance to each obstacle, shape (n_obstacles, *px.shape); walls excluded."""
    px, py = np.asarray(px, float), np.asarray(py, float)
    out = np.empty((len(world.obstacles), *px.shape))
    for i, ob in enumerate(world.obstacles):
        if isinstance(ob, Box):
            out[i] = _box_distance(ob, px, py)
        else:
            out[i] = np.hypot(px - ob.x_m, py - ob.y_m) - ob.radius_m
    return out


def wall_distance(world: World, px: np.ndarray, py: np.ndarray) -> np.ndarray:
    """Signed distance to the arena walls (positive inside the arena)."""
    px, py = np.asarray(px, float), np.asarray(py, float)
    return np.minimum(np.minimum(px, world.width_m - px), np.minimum(py, world.height_m - py))


def distance_to_obstacles(world: World, px: np.ndarray, py: np.ndarray) -> np.ndarray:
    """Signed distance from points to the nearest obstacle surface or wall."""
    d = wall_distance(world, px, py)
    if world.obstacles:
        d = np.minimum(d, obstacle_distances(world, px, py).min(axis=0))
    return d


def nearest_surface_direction(world: World, x_m: float, y_m: float) -> tuple[float, float]:
    """(distance, bearing in world frame) from a point to the nearest surface point.

    The bearing is the direction in which the nearest surface lies; found from a numerical
    gradient of the distance field, which is exact away from medial axes.
    """
    eps = 1e-4
    xs = np.array([x_m, x_m + eps, x_m - eps, x_m, x_m])
    ys = np.array([y_m, y_m, y_m, y_m + eps, y_m - eps])
    d = distance_to_obstacles(world, xs, ys)
    gx, gy = (d[1] - d[2]) / (2 * eps), (d[3] - d[4]) / (2 * eps)
    return float(d[0]), math.atan2(-gy, -gx)
