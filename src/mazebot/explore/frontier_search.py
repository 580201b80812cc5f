"""Frontier search on an occupancy grid: a pure function of the map and the robot's pose.

As explore_lite splits it, this module only *finds* frontiers; `mazebot.explore.frontier` acts
on them. Given an `OccupancyGrid` (map frame) and a pose it:

1. crops the grid to the known region (plus a margin) for speed;
2. builds a costmap: cells closer than `inflation_m` to an occupied cell are lethal, cells near
   walls cost more (`wall_penalty`), known free space is traversable, unknown space is
   traversable only within `unknown_ok_m` of the robot (the Kinect is blind below 0.45 m, so
   the robot's own surroundings start unknown);
3. runs Dijkstra (8-connected, numba) from the robot's cell;
   Extra obstacle points (bump locations) count as occupied cells.
4. marks frontier cells — traversable, known-free cells with an unknown cell within
   `frontier_reach_cells` — clusters them (8-connected) and keeps clusters of at least
   `min_cells` reachable cells;
5. returns two goals per cluster — the cell nearest the cluster's middle (explore_lite's
   choice, the better view) and the cell nearest in path cost — each with the cluster's size and
   the direction from the goal towards the unknown it borders; paths to any goal on demand.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from mazebot.explore.dijkstra import dijkstra
from mazebot.mapping.grid import FREE, OCCUPIED, UNKNOWN, OccupancyGrid
from mazebot.msgs import Pose2D

_EIGHT = np.ones((3, 3), dtype=bool)


@dataclass(frozen=True, slots=True)
class Frontier:
    goal_x_m: float
    goal_y_m: float
    look_yaw_rad: float  # from the goal towards the unknown it borders
    size_m: float  # cluster extent (cells × resolution)
    path_cost_m: float
    centroid_x_m: float
    centroid_y_m: float


@dataclass(frozen=True, slots=True, eq=False)
class SearchResult:
    frontiers: tuple[Frontier, ...]
    dist: np.ndarray  # path cost from the robot per cropped cell (inf: unreachable)
    parent: np.ndarray  # flat parent index per cropped cell (−1: none)
    row0: int
    col0: int
    resolution_m: float
    origin_x_m: float
    origin_y_m: float
    lethal: np.ndarray  # cropped bool

    def cell_xy(self, r: int, c: int) -> tuple[float, float]:
        return (
            self.origin_x_m + (self.col0 + c + 0.5) * self.resolution_m,
            self.origin_y_m + (self.row0 + r + 0.5) * self.resolution_m,
        )

    def path_to(self, x_m: float, y_m: float) -> list[tuple[float, float]]:
        """Cell centres from the robot to the goal (empty if unreachable)."""
        r = int((y_m - self.origin_y_m) // self.resolution_m) - self.row0
        c = int((x_m - self.origin_x_m) // self.resolution_m) - self.col0
        h, w = self.dist.shape
        if not (0 <= r < h and 0 <= c < w) or not np.isfinite(self.dist[r, c]):
            return []
        out = []
        i = r * w + c
        while i >= 0:
            out.append(self.cell_xy(i // w, i % w))
            i = int(self.parent.flat[i])
        return out[::-1]

    def is_lethal(self, x_m: float, y_m: float) -> bool:
        r = int((y_m - self.origin_y_m) // self.resolution_m) - self.row0
        c = int((x_m - self.origin_x_m) // self.resolution_m) - self.col0
        h, w = self.lethal.shape
        return bool(self.lethal[r, c]) if (0 <= r < h and 0 <= c < w) else True


def _look_yaw(unknown: np.ndarray, xs: np.ndarray, ys: np.ndarray, br: int, bc: int,
              pose: Pose2D, win: int = 6) -> float:  # fmt: skip
    """Direction from a goal cell towards the unknown cells around it."""
    r0, r1 = max(0, br - win), min(unknown.shape[0], br + win + 1)
    c0, c1 = max(0, bc - win), min(unknown.shape[1], bc + win + 1)
    ur, uc = np.nonzero(unknown[r0:r1, c0:c1])
    gx, gy = xs[bc], ys[br]
    if len(ur):
        return math.atan2(float(np.mean(ys[ur + r0])) - gy, float(np.mean(xs[uc + c0])) - gx)
    return math.atan2(gy - pose.y_m, gx - pose.x_m)


def search(
    grid: OccupancyGrid,
    pose: Pose2D,
    *,
    inflation_m: float,
    comfort_m: float,
    wall_penalty: float,
    unknown_ok_m: float,
    frontier_reach_cells: int = 1,
    min_cells: int = 4,
    margin_cells: int = 8,
    extra_obstacles: tuple[tuple[float, float], ...] = (),
) -> SearchResult:
    res = grid.resolution_m
    known = grid.data != UNKNOWN
    rows = np.flatnonzero(known.any(axis=1))
    cols = np.flatnonzero(known.any(axis=0))
    rr, rc = grid.world_to_cell(np.array(pose.x_m), np.array(pose.y_m))
    rr, rc = int(rr), int(rc)
    if len(rows):
        r0 = max(0, min(int(rows[0]), rr) - margin_cells)
        r1 = min(grid.height, max(int(rows[-1]), rr) + margin_cells + 1)
        c0 = max(0, min(int(cols[0]), rc) - margin_cells)
        c1 = min(grid.width, max(int(cols[-1]), rc) + margin_cells + 1)
    else:
        r0, r1 = max(0, rr - margin_cells), min(grid.height, rr + margin_cells + 1)
        c0, c1 = max(0, rc - margin_cells), min(grid.width, rc + margin_cells + 1)
    data = grid.data[r0:r1, c0:c1]
    occ, free, unknown = data == OCCUPIED, data == FREE, data == UNKNOWN
    for ox, oy in extra_obstacles:  # e.g. where a bumper hit something the map does not show
        orow = int((oy - grid.origin_y_m) // res) - r0
        ocol = int((ox - grid.origin_x_m) // res) - c0
        if 0 <= orow < occ.shape[0] and 0 <= ocol < occ.shape[1]:
            occ[orow, ocol] = True
    clearance = (
        ndimage.distance_transform_edt(~occ) * res if occ.any() else np.full(data.shape, 1e9)
    )
    lethal = clearance < inflation_m
    ys = (np.arange(r0, r1) + 0.5) * res + grid.origin_y_m
    xs = (np.arange(c0, c1) + 0.5) * res + grid.origin_x_m
    near_robot = np.hypot(xs[None, :] - pose.x_m, ys[:, None] - pose.y_m) < unknown_ok_m
    passable = ~lethal & (free | (unknown & near_robot))
    penalty = 1.0 + wall_penalty * np.clip((comfort_m - clearance) / comfort_m, 0.0, 1.0)
    cost = np.where(passable, penalty, np.inf)
    sr, sc = rr - r0, rc - c0
    if not (0 <= sr < data.shape[0] and 0 <= sc < data.shape[1]):
        empty = np.full(data.shape, np.inf)
        return SearchResult((), empty, np.full(data.size, -1), r0, c0, res, grid.origin_x_m,
                            grid.origin_y_m, lethal)  # fmt: skip
    cost[sr, sc] = 1.0  # the robot's own cell is where it is
    dist, parent = dijkstra(cost, sr, sc)
    near_unknown = ndimage.binary_dilation(unknown, _EIGHT, iterations=frontier_reach_cells)
    frontier = free & ~lethal & near_unknown & np.isfinite(dist)
    labels, n = ndimage.label(frontier, _EIGHT)
    out: list[Frontier] = []
    if n:
        idx = np.arange(1, n + 1)
        sizes = ndimage.sum_labels(frontier, labels, idx)
        big = idx[sizes >= min_cells]
        flat_l = labels.ravel()
        flat_d = dist.ravel()
        for lab in big:
            cells = np.flatnonzero(flat_l == lab)
            cr, cc = np.divmod(cells, data.shape[1])
            mx, my = float(xs[cc].mean()), float(ys[cr].mean())
            nearest = int(cells[np.argmin(flat_d[cells])])
            middle = int(cells[np.argmin(np.hypot(xs[cc] - mx, ys[cr] - my))])
            for best in dict.fromkeys((middle, nearest)):  # two vantage points per frontier
                br, bc = divmod(best, data.shape[1])
                gx, gy = float(xs[bc]), float(ys[br])
                out.append(Frontier(gx, gy, _look_yaw(unknown, xs, ys, br, bc, pose),
                                    float(len(cells) * res), float(flat_d[best] * res), mx, my))  # fmt: skip
    return SearchResult(tuple(out), dist * res, parent, r0, c0, res, grid.origin_x_m,
                        grid.origin_y_m, lethal)  # fmt: skip
