"""Ground truth for the map measures: a raster of the true world and its links to a map.

`GroundTruth(world, start)` rasterises the world at `resolution_m` (0.05 m default) over the
arena plus a border, with the exact signed distance of every cell centre. Explorable cells are
those of `mazebot.eval.explorable` (free, ≥ 0.10 m from every surface, in line of sight of a
pose the robot reaches through passages ≥ 0.42 m: the cells the lower bound counts); surface
cells are obstacle cells (walls included) 4-adjacent to a free cell seen from such a pose. `link(grid)` precomputes, for one map geometry, which map cell
each truth cell falls in and where every map cell centre lies relative to the true obstacles
(outside the arena is solid; only its first 0.10 m counts as wall for precision), so that the
measures themselves are a few array lookups (cheap enough to evaluate every second of a run).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from mazebot.eval.explorable import Explorable, explorable_cells
from mazebot.mapping.grid import FREE, OCCUPIED, UNKNOWN, OccupancyGrid
from mazebot.msgs import Pose2D
from mazebot.world.model import World, distance_to_obstacles

NEAR_M = 0.10  # the 0.10 m of DESIGN.md's wall recall, precision and false-free


@dataclass(frozen=True, slots=True, eq=False)
class MapLink:
    """Precomputed lookups between one map geometry and the ground truth."""

    key: tuple
    explorable_flat: np.ndarray  # map flat index of each explorable truth cell (−1: off-map)
    roi: tuple[slice, slice]  # the map cells near the arena; every cell outside is "far"
    near_obstacle: np.ndarray  # ROI bool: map cell centre within NEAR_M of a true obstacle
    deep_inside: np.ndarray  # ROI bool: map cell centre deeper than NEAR_M inside an obstacle
    surface_nbrs: np.ndarray  # (n_surface, K) map flat indices within NEAR_M (−1 padding)


class GroundTruth:
    def __init__(self, world: World, start: Pose2D, resolution_m: float = 0.05) -> None:
        self.world, self.start, self.res = world, start, resolution_m
        border = 2
        nx = int(math.ceil(world.width_m / resolution_m)) + 2 * border
        ny = int(math.ceil(world.height_m / resolution_m)) + 2 * border
        self.origin = -border * resolution_m
        xs = self.origin + (np.arange(nx) + 0.5) * resolution_m
        ys = self.origin + (np.arange(ny) + 0.5) * resolution_m
        self.cx, self.cy = np.meshgrid(xs, ys)
        self.sd = distance_to_obstacles(world, self.cx, self.cy)
        self._analysis: Explorable | None = None  # computed on first use (≈ 0.1–1 s)
        self._link: MapLink | None = None

    def _analyse(self) -> Explorable:
        if self._analysis is None:
            s = self.start
            self._analysis = explorable_cells(self.sd, self.res, self.origin, (s.x_m, s.y_m))
            free = self.sd > 0.0
            # every free cell seen from a reachable pose, up to the surfaces: whose walls count
            self._seen_free = free & np.isfinite(self._analysis.first_view_m)
            grown = ndimage.binary_dilation(self._seen_free)  # 4-connected cross
            self._surface = grown & ~free
        return self._analysis

    @property
    def analysis(self) -> Explorable:
        """Reachable poses, travel and first-view distances (`mazebot.eval.explorable`)."""
        return self._analyse()

    @property
    def explorable(self) -> np.ndarray:
        return self._analyse().counted

    @property
    def seen_free(self) -> np.ndarray:
        self._analyse()
        return self._seen_free

    @property
    def surface(self) -> np.ndarray:
        self._analyse()
        return self._surface

    @property
    def n_explorable(self) -> int:
        return int(self.explorable.sum())

    def to_map(self, x_w: np.ndarray, y_w: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """World-frame points → map frame (the start pose)."""
        s = self.start
        c, sn = math.cos(s.yaw_rad), math.sin(s.yaw_rad)
        dx, dy = x_w - s.x_m, y_w - s.y_m
        return c * dx + sn * dy, -sn * dx + c * dy

    def to_world(self, x_m: np.ndarray, y_m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        s = self.start
        c, sn = math.cos(s.yaw_rad), math.sin(s.yaw_rad)
        return s.x_m + c * x_m - sn * y_m, s.y_m + sn * x_m + c * y_m

    def link(self, grid: OccupancyGrid) -> MapLink:
        key = (grid.resolution_m, grid.origin_x_m, grid.origin_y_m, grid.data.shape)
        if self._link is not None and self._link.key == key:
            return self._link
        h, w = grid.data.shape

        def flat_of(xw: np.ndarray, yw: np.ndarray) -> np.ndarray:
            mx, my = self.to_map(xw, yw)
            r, c = grid.world_to_cell(mx, my)
            inside = (r >= 0) & (r < h) & (c >= 0) & (c < w)
            return np.where(inside, r * w + c, -1)

        explorable_flat = flat_of(self.cx[self.explorable], self.cy[self.explorable])
        # true signed distance at map cell centres (only near the arena matters; the rest is
        # outside the walls, i.e. inside an obstacle)
        mcx, mcy = grid.cell_centres()
        wx, wy = self.to_world(mcx.ravel(), mcy.ravel())
        pad = 1.0
        near = (
            (wx > -pad)
            & (wx < self.world.width_m + pad)
            & (wy > -pad)
            & (wy < self.world.height_m + pad)
        )
        sd_map = np.full(h * w, -pad, dtype=np.float64)
        sd_map[near] = distance_to_obstacles(self.world, wx[near], wy[near])
        # Outside the arena is solid for false-free, but only the walls' first NEAR_M count as
        # "an obstacle" for precision (an occupied cell 1 m beyond a wall is wrong).
        in_arena = (wx >= 0) & (wx <= self.world.width_m) & (wy >= 0) & (wy <= self.world.height_m)
        near_obstacle = ((sd_map <= NEAR_M) & (in_arena | (sd_map >= -NEAR_M))).reshape(h, w)
        deep_inside = (sd_map < -NEAR_M).reshape(h, w)
        rows, cols = np.nonzero(near.reshape(h, w))
        if len(rows):
            roi = (
                slice(int(rows.min()), int(rows.max()) + 1),
                slice(int(cols.min()), int(cols.max()) + 1),
            )
        else:
            roi = (slice(0, 0), slice(0, 0))
        # map cells whose centre lies within NEAR_M of each surface cell centre
        reach = int(math.ceil(NEAR_M / grid.resolution_m)) + 1
        offs = np.arange(-reach, reach + 1) * grid.resolution_m
        ox, oy = np.meshgrid(offs, offs)
        sx, sy = self.cx[self.surface], self.cy[self.surface]
        mx, my = self.to_map(sx, sy)
        cand_x = mx[:, None] + ox.ravel()[None, :]
        cand_y = my[:, None] + oy.ravel()[None, :]
        r, c = grid.world_to_cell(cand_x, cand_y)
        ccx = grid.origin_x_m + (c + 0.5) * grid.resolution_m
        ccy = grid.origin_y_m + (r + 0.5) * grid.resolution_m
        ok = np.hypot(ccx - mx[:, None], ccy - my[:, None]) <= NEAR_M + 1e-9
        ok &= (r >= 0) & (r < h) & (c >= 0) & (c < w)
        nbrs = np.where(ok, r * w + c, -1)
        self._link = MapLink(
            key, explorable_flat, roi, near_obstacle[roi].copy(), deep_inside[roi].copy(), nbrs
        )
        return self._link

    def as_grid(self, resolution_m: float = 0.05, size_m: float = 16.0) -> OccupancyGrid:
        """The perfect map in the map frame: the free space in sight free, a one-cell obstacle skin
        occupied, everything else unknown (the oracle map; also the measures' own check)."""
        n = int(math.ceil(size_m / resolution_m))
        o = -0.5 * n * resolution_m
        grid = OccupancyGrid(resolution_m, o, o, np.zeros((n, n), dtype=np.int8))
        mx, my = grid.cell_centres()
        wx, wy = self.to_world(mx, my)
        col = np.floor((wx - self.origin) / self.res).astype(np.int64)
        row = np.floor((wy - self.origin) / self.res).astype(np.int64)
        inside = (row >= 0) & (row < self.sd.shape[0]) & (col >= 0) & (col < self.sd.shape[1])
        rr, cc = np.where(inside, row, 0), np.where(inside, col, 0)
        explorable = inside & self.seen_free[rr, cc]
        sd = distance_to_obstacles(self.world, wx, wy)
        data = np.full(mx.shape, UNKNOWN, dtype=np.int8)
        data[(sd <= 0) & (sd > -resolution_m) & inside & self.surface[rr, cc]] = OCCUPIED
        data[explorable] = FREE
        return OccupancyGrid(resolution_m, o, o, data)
