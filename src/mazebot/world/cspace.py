"""Configuration-space raster: where the robot disc fits, and which of that space is connected.

Pure numpy/scipy, no I/O. Cells are squares of `cell_m` whose centres lie at ((i + ½)·cell,
(j + ½)·cell) inside the arena; array index [row, col] = [y, x], row 0 the lowest y. A cell is
free when the exact distance from its centre to every obstacle and wall is at least the required
clearance (robot radius + margin). Components use 4-connectivity: two 4-adjacent free cells are
joined by a segment whose clearance is at least `clearance_m - cell_m / 2`, so a 4-connected
component is truly traversable by the robot disc whenever that stays above its radius.
The radius is a parameter (`clearance_for(radius_m)`); the defaults are the default robot's.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from mazebot.msgs import Pose2D
from mazebot.world.model import ROBOT_RADIUS_M, Obstacle, World, obstacle_distances, wall_distance

CELL_M = 0.02
MARGIN_M = 0.05
CLEARANCE_M = ROBOT_RADIUS_M + MARGIN_M  # the default robot's; see clearance_for
_FOUR = np.array([[0, 1, 0], [1, 1, 1], [0, 1, 0]], dtype=bool)


@dataclass(frozen=True, slots=True, eq=False)
class CSpaceRaster:
    """Cell centres (`xs_m` columns, `ys_m` rows) and the clearance at each centre."""

    cell_m: float
    xs_m: np.ndarray
    ys_m: np.ndarray
    clearance_m: np.ndarray

    def free(self, clearance_m: float = CLEARANCE_M) -> np.ndarray:
        """Boolean mask of cells where the robot disc (plus margin) fits."""
        return self.clearance_m >= clearance_m

    def cell_of(self, x_m: float, y_m: float) -> tuple[int, int]:
        """(row, col) of the cell containing a point, clipped to the raster."""
        col = int(np.clip(np.floor(x_m / self.cell_m), 0, len(self.xs_m) - 1))
        row = int(np.clip(np.floor(y_m / self.cell_m), 0, len(self.ys_m) - 1))
        return row, col


def clearance_for(radius_m: float) -> float:
    """The clearance a robot disc of `radius_m` needs: its radius plus the margin."""
    return radius_m + MARGIN_M


def cell_centres(
    width_m: float, height_m: float, cell_m: float = CELL_M
) -> tuple[np.ndarray, np.ndarray]:
    """Centres of the cells along x and along y (only centres strictly inside the arena)."""
    xs = (np.arange(int(np.ceil(width_m / cell_m))) + 0.5) * cell_m
    ys = (np.arange(int(np.ceil(height_m / cell_m))) + 0.5) * cell_m
    return xs[xs < width_m], ys[ys < height_m]


def wall_clearance(width_m: float, height_m: float, cell_m: float = CELL_M) -> CSpaceRaster:
    """The raster of an empty arena: clearance to the walls only."""
    xs, ys = cell_centres(width_m, height_m, cell_m)
    gx, gy = np.meshgrid(xs, ys)
    d = wall_distance(World(width_m, height_m), gx, gy)
    return CSpaceRaster(cell_m, xs, ys, d)


def obstacle_clearance(raster: CSpaceRaster, ob: Obstacle) -> np.ndarray:
    """Signed distance from every cell centre to one obstacle."""
    gx, gy = np.meshgrid(raster.xs_m, raster.ys_m)
    return obstacle_distances(World(1.0, 1.0, (ob,)), gx, gy)[0]


def with_obstacle(raster: CSpaceRaster, ob: Obstacle) -> CSpaceRaster:
    """The raster after adding one obstacle."""
    d = np.minimum(raster.clearance_m, obstacle_clearance(raster, ob))
    return CSpaceRaster(raster.cell_m, raster.xs_m, raster.ys_m, d)


def clearance_raster(world: World, cell_m: float = CELL_M) -> CSpaceRaster:
    """The clearance at every cell centre of a world (exact distance to obstacles and walls)."""
    raster = wall_clearance(world.width_m, world.height_m, cell_m)
    for ob in world.obstacles:
        raster = with_obstacle(raster, ob)
    return raster


def label_free(free: np.ndarray) -> tuple[np.ndarray, int]:
    """4-connected components of a free mask: (labels with 0 = not free, count)."""
    labels, n = ndimage.label(free, structure=_FOUR)
    return labels, int(n)


def start_components(
    raster: CSpaceRaster,
    labels: np.ndarray,
    start: Pose2D,
    clearance_m: float,
    radius_m: float = ROBOT_RADIUS_M,
) -> set[int]:
    """Labels of the free components the robot reaches from the start.

    The start cell's own component when it is free; otherwise every component with a cell within
    (clearance − robot radius + one cell) of the start, which the robot reaches by a short move.
    """
    row, col = raster.cell_of(start.x_m, start.y_m)
    if labels[row, col] > 0:
        return {int(labels[row, col])}
    reach = clearance_m - radius_m + raster.cell_m
    cols = np.abs(raster.xs_m - start.x_m) <= reach
    rows = np.abs(raster.ys_m - start.y_m) <= reach
    sub = labels[np.ix_(rows, cols)]
    gx, gy = np.meshgrid(raster.xs_m[cols], raster.ys_m[rows])
    near = np.hypot(gx - start.x_m, gy - start.y_m) <= reach
    return {int(v) for v in np.unique(sub[near & (sub > 0)])}


def _reachable(
    world: World, start: Pose2D | None, cell_m: float, radius_m: float
) -> tuple[np.ndarray, np.ndarray]:
    start = start if start is not None else world.start
    if start is None:
        raise ValueError("a start pose is needed (the world has none)")
    clearance_m = clearance_for(radius_m)
    raster = clearance_raster(world, cell_m)
    free = raster.free(clearance_m)
    labels, _ = label_free(free)
    keep = sorted(start_components(raster, labels, start, clearance_m, radius_m))
    reach = np.isin(labels, keep) if keep else np.zeros(labels.shape, dtype=bool)
    return free, reach


def unreachable_free_cells(
    world: World,
    start: Pose2D | None = None,
    *,
    cell_m: float = CELL_M,
    radius_m: float = ROBOT_RADIUS_M,
) -> int:
    """How many cells fit the robot disc (plus margin) but are not connected to the start."""
    free, reach = _reachable(world, start, cell_m, radius_m)
    return int(free.sum() - reach.sum())
