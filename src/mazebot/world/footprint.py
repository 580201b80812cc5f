"""Obstacle footprints against the arena: bounds, containment and clearance of a start pose.

Pure geometry, no I/O. An obstacle's footprint is its outline on the floor (a rotated rectangle
or a disc); it lies inside the arena when it is within [0, width] × [0, height] up to
`FOOTPRINT_TOL_M`, a tolerance that only absorbs floating-point error of the corner maths.
"""

from __future__ import annotations

import numpy as np

from mazebot.msgs import Pose2D
from mazebot.world.model import ROBOT_RADIUS_M, Box, Obstacle, World, distance_to_obstacles

FOOTPRINT_TOL_M = 1e-6


def obstacle_bounds(ob: Obstacle) -> tuple[float, float, float, float]:
    """Axis-aligned bounds (x_min, y_min, x_max, y_max) of an obstacle's footprint."""
    if isinstance(ob, Box):
        c = ob.corners()
        return (
            float(c[:, 0].min()),
            float(c[:, 1].min()),
            float(c[:, 0].max()),
            float(c[:, 1].max()),
        )
    r = ob.radius_m
    return ob.x_m - r, ob.y_m - r, ob.x_m + r, ob.y_m + r


def arena_overflow_m(ob: Obstacle, width_m: float, height_m: float) -> float:
    """How far (m) the footprint reaches beyond the arena's walls; <= 0 when it is inside."""
    x0, y0, x1, y1 = obstacle_bounds(ob)
    return max(-x0, -y0, x1 - width_m, y1 - height_m)


def inside_arena(ob: Obstacle, width_m: float, height_m: float) -> bool:
    """True when the footprint lies inside [0, width] × [0, height] (up to FOOTPRINT_TOL_M)."""
    return arena_overflow_m(ob, width_m, height_m) <= FOOTPRINT_TOL_M


def start_clearance_m(world: World, start: Pose2D) -> float:
    """Distance from the start position to the nearest obstacle surface or wall."""
    d = distance_to_obstacles(world, np.array([start.x_m]), np.array([start.y_m]))
    return float(d[0])


def start_fits(world: World, start: Pose2D, radius_m: float = ROBOT_RADIUS_M) -> bool:
    """True when a robot disc of `radius_m` at the start overlaps no obstacle and no wall."""
    return start_clearance_m(world, start) >= radius_m - FOOTPRINT_TOL_M


def start_problem(world: World, start: Pose2D, radius_m: float = ROBOT_RADIUS_M) -> str | None:
    """Why the robot cannot start there (for a one-line error), or None when it can."""
    w, h = world.width_m, world.height_m
    if not (0.0 < start.x_m < w and 0.0 < start.y_m < h):
        return (
            f"({start.x_m:g}, {start.y_m:g}) is outside the arena, which spans "
            f"[0, {w:g}] x [0, {h:g}] m"
        )
    if not start_fits(world, start, radius_m):
        return (
            f"the robot (radius {radius_m:g} m) at ({start.x_m:g}, {start.y_m:g}) overlaps "
            "an obstacle or a wall"
        )
    return None
