"""Occupancy grids as nav_msgs/OccupancyGrid: int8 cells, −1 unknown, 0 free, 100 occupied.

`data[row, col]`: row 0 is the lowest y; cell (row, col) covers
[origin_x + col·res, origin_x + (col+1)·res) × [origin_y + row·res, ...). The origin carries no
rotation (as map_server's origin yaw is normally 0). The map frame is the robot's start pose.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

UNKNOWN = -1
FREE = 0
OCCUPIED = 100


@dataclass(frozen=True, slots=True, eq=False)
class OccupancyGrid:
    """A snapshot of a map; `data` is int8 of shape (height, width) and is not mutated."""

    resolution_m: float
    origin_x_m: float
    origin_y_m: float
    data: np.ndarray

    @property
    def height(self) -> int:
        return int(self.data.shape[0])

    @property
    def width(self) -> int:
        return int(self.data.shape[1])

    def world_to_cell(self, x_m: np.ndarray, y_m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(row, col) integer indices of the cells holding the points (may lie outside)."""
        col = np.floor((np.asarray(x_m) - self.origin_x_m) / self.resolution_m).astype(np.int64)
        row = np.floor((np.asarray(y_m) - self.origin_y_m) / self.resolution_m).astype(np.int64)
        return row, col

    def cell_centres(self) -> tuple[np.ndarray, np.ndarray]:
        """x and y of every cell centre, each of shape (height, width)."""
        xs = self.origin_x_m + (np.arange(self.width) + 0.5) * self.resolution_m
        ys = self.origin_y_m + (np.arange(self.height) + 0.5) * self.resolution_m
        return np.meshgrid(xs, ys)

    def window(self, x_m: float, y_m: float, reach_m: float) -> tuple[slice, slice] | None:
        """(rows, cols) slices of the cells in the square of half-side `reach_m` around a point,
        clipped to the grid; None when the square lies wholly off the grid."""
        r0, c0 = self.world_to_cell(np.array(x_m - reach_m), np.array(y_m - reach_m))
        r1, c1 = self.world_to_cell(np.array(x_m + reach_m), np.array(y_m + reach_m))
        r0, c0 = max(int(r0), 0), max(int(c0), 0)
        r1, c1 = min(int(r1), self.height - 1), min(int(c1), self.width - 1)
        if r0 > r1 or c0 > c1:
            return None
        return slice(r0, r1 + 1), slice(c0, c1 + 1)

    def value_at(self, x_m: float, y_m: float) -> int:
        """The cell value at a point; UNKNOWN outside the grid."""
        r, c = self.world_to_cell(np.array(x_m), np.array(y_m))
        r, c = int(r), int(c)
        if 0 <= r < self.height and 0 <= c < self.width:
            return int(self.data[r, c])
        return UNKNOWN
