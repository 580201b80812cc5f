"""The report's perception grid (team 27, §3.2.2.1 and `updateGrid`/`checkAdj`/`assign_blocked`).

A coarse `size × size` grid of `cell_m` cells in the odometry frame, centred on the start pose
(the start sits at the centre of cell (size/2, size/2)). Each cell holds a code: UNEXPLORED
(−1), BLOCKED (−2) or its visit count 1…max_visits (the report's grey levels 50 / 0 / 128+20·k,
kept only for its picture). Indexing is ``cells[gx][gy]`` as the report's ``grid.at(grid_x,
grid_y)``. The eight grid directions are 45° sectors of the odometry yaw, 0 = the start
heading (+x), counter-clockwise, as the report's figure 12 and monitor (3 2 1 / 4 X 0 / 5 6 7).

Guarantees: visits only grow, a blocked cell never becomes visited and a visited cell never
becomes blocked (``assign_blocked`` touches unexplored cells only, as the report's), cells
outside the grid read as "not unexplored" and are never written.
"""

from __future__ import annotations

import math

import numpy as np

from mazebot.angles import wrap_positive

UNEXPLORED = -1
BLOCKED = -2

# (dx, dy) of the neighbour in each grid direction 0..7 (counter-clockwise from +x).
OFFSETS: tuple[tuple[int, int], ...] = (
    (1, 0),
    (1, 1),
    (0, 1),
    (-1, 1),
    (-1, 0),
    (-1, -1),
    (0, -1),
    (1, -1),
)


def grid_direction(yaw_rad: float) -> int:
    """The report's get_grid_direction: the 45° sector of a yaw, 0 centred on +x."""
    a = wrap_positive(yaw_rad)
    return int(math.floor((a + math.pi / 8.0) / (math.pi / 4.0))) % 8


class PerceptionGrid:
    """Visit counts and blocked marks; see the module docstring."""

    def __init__(self, size: int, cell_m: float, max_visits: int) -> None:
        self.size = size
        self.cell_m = cell_m
        self.max_visits = max_visits
        self.cells = np.full((size, size), UNEXPLORED, dtype=np.int16)
        self.version = 0  # increments whenever a cell changes (sinks may skip unchanged grids)

    def cell_of(self, x_m: float, y_m: float) -> tuple[int, int]:
        """(gx, gy) of a position in the odometry frame (may lie outside the grid)."""
        half = self.size // 2
        return (
            int(math.floor(x_m / self.cell_m + 0.5)) + half,
            int(math.floor(y_m / self.cell_m + 0.5)) + half,
        )

    def inside(self, gx: int, gy: int) -> bool:
        return 0 <= gx < self.size and 0 <= gy < self.size

    def value(self, gx: int, gy: int) -> int:
        """The code of a cell; BLOCKED outside the grid (the report's bound check refuses it)."""
        return int(self.cells[gx, gy]) if self.inside(gx, gy) else BLOCKED

    def neighbour(self, gx: int, gy: int, direction: int) -> tuple[int, int]:
        dx, dy = OFFSETS[direction % 8]
        return gx + dx, gy + dy

    def is_unexplored(self, gx: int, gy: int, direction: int) -> bool:
        """The report's checkAdj: is the neighbour in `direction` inside and unexplored?"""
        nx, ny = self.neighbour(gx, gy, direction)
        return self.inside(nx, ny) and self.cells[nx, ny] == UNEXPLORED

    def unexplored_dirs(self, gx: int, gy: int) -> list[int]:
        return [d for d in range(8) if self.is_unexplored(gx, gy, d)]

    def all_known(self, gx: int, gy: int) -> bool:
        """The report's all_known flag: no neighbour is unexplored."""
        return not self.unexplored_dirs(gx, gy)

    def assign_blocked(self, gx: int, gy: int, direction: int) -> bool:
        """Mark the neighbour in `direction` blocked if it is unexplored; True if it changed."""
        nx, ny = self.neighbour(gx, gy, direction)
        if self.inside(nx, ny) and self.cells[nx, ny] == UNEXPLORED:
            self.cells[nx, ny] = BLOCKED
            self.version += 1
            return True
        return False

    def visit(self, gx: int, gy: int, entered: bool) -> int | None:
        """Count a tick spent in (gx, gy); `entered` is True when the robot just came from
        another cell. Returns the new visit count when it changed, else None."""
        if not self.inside(gx, gy):
            return None
        v = int(self.cells[gx, gy])
        if v == UNEXPLORED:
            self.cells[gx, gy] = 1
            self.version += 1
            return 1
        if v >= 1 and entered and v < self.max_visits:
            self.cells[gx, gy] = v + 1
            self.version += 1
            return v + 1
        return None

    def neighbour_values(self, gx: int, gy: int) -> list[int]:
        return [self.value(*self.neighbour(gx, gy, d)) for d in range(8)]

    def to_list(self) -> list[list[int]]:
        return self.cells.astype(int).tolist()
