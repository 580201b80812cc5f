"""Per-particle occupancy maps that share memory: copy-on-write tiles in one pool.

Every particle owns a *table* of tile ids (``tables[p, ty, tx]``, −1 = never written) into one
pool of tiles ``cells[tile, iy, ix, k]`` (float32; k = 0 visits, 1 hits, 2/3 the summed offset of
the hits from the cell centre in x/y, m, 4/5 the summed unit direction of the beams that hit
it, x/y: the side a wall was seen from). Resampling copies tables, not tiles: a tile is shared by
every particle whose table holds it (``refc`` counts them) and is copied only when a particle
writes to a shared tile. Cells are counters as in gmapping: occupancy = hits / visits, and the
mean hit point gives the matcher sub-cell precision.

The table covers a square of ``extent_m`` centred on the map frame's origin (the start pose);
writes outside it are dropped. The pool grows (by half) from Python before each batch of
writes, sized by an upper bound on the tiles the batch can touch, so kernels never run out.
The kernels that read the maps take them as one `TileMaps` bundle (`TilePool.maps()`), those
that write them as one `PoolWriter` bundle (`TilePool.writer()`), and index a cell's counters
with `VISITS`, `HITS`, `SUMX`, `SUMY`, `DIRX`, `DIRY` (`CHANNELS` of them).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numba as nb
import numpy as np

VISITS, HITS, SUMX, SUMY, DIRX, DIRY = 0, 1, 2, 3, 4, 5  # a cell's counters: cells[tile, iy, ix, k]
CHANNELS = 6
TX0, TX1, TY0, TY1 = 0, 1, 2, 3  # the columns of a tile box (first/last tile column, row)


class TileMaps(NamedTuple):
    """The maps as read-only kernels take them: every particle's table (n, side, side) of tile
    ids into `cells`, the cell size, the lower-left corner (both axes) and the tile side."""

    tables: np.ndarray
    cells: np.ndarray
    res_m: float
    origin_m: float
    tile_cells: int


class PoolWriter(NamedTuple):
    """The maps as writing kernels take them: the tables (n, side, side) of the particles
    written, the pool's cells, reference counts, free stack and its size (`top`, one element),
    the cell size, the lower-left corner (both axes) and log2 of the tile side."""

    tables: np.ndarray
    cells: np.ndarray
    refc: np.ndarray
    free: np.ndarray
    top: np.ndarray
    res_m: float
    origin_m: float
    tile_shift: int


class TilePool:
    """The pool, the tables and the map geometry (one instance per filter)."""

    def __init__(self, n_particles: int, resolution_m: float, tile_cells: int, extent_m: float):
        self.res = float(resolution_m)
        self.tile = int(tile_cells)
        side = max(1, math.ceil(extent_m / (resolution_m * tile_cells)))
        self.tiles_per_side = side
        self.origin_m = -0.5 * side * tile_cells * resolution_m  # lower-left corner, both axes
        self.tables = np.full((n_particles, side, side), -1, dtype=np.int32)
        self.cells = np.zeros((0, tile_cells, tile_cells, CHANNELS), dtype=np.float32)
        self.refc = np.zeros(0, dtype=np.int32)
        self.free = np.zeros(0, dtype=np.int32)
        self.top = np.zeros(1, dtype=np.int64)  # number of ids on the free stack
        self.reserve(1024)  # 16 MB at 32-cell tiles: no growth during a contest run

    def maps(self, tables: np.ndarray | None = None) -> TileMaps:
        """The bundle of the kernels (of `tables`, a subset of the tables, if given); build it
        before each kernel call: resampling replaces the tables, `reserve` the cells."""
        t = self.tables if tables is None else tables
        return TileMaps(t, self.cells, self.res, float(self.origin_m), self.tile)

    def writer(self, rows: slice | None = None) -> PoolWriter:
        """The bundle of the writing kernels for the particles of `rows` (all if None): build
        it after `reserve`, which replaces the reference counts and the free stack."""
        t = self.tables if rows is None else self.tables[rows]
        shift = self.tile.bit_length() - 1
        return PoolWriter(
            t, self.cells, self.refc, self.free, self.top, self.res, float(self.origin_m), shift
        )

    @property
    def tiles_in_use(self) -> int:
        return int(len(self.refc) - self.top[0])

    @property
    def nbytes(self) -> int:
        return int(self.cells.nbytes + self.tables.nbytes + self.refc.nbytes + self.free.nbytes)

    def reserve(self, needed: int) -> None:
        """Make sure at least `needed` tiles are free (grows the pool by half its size or more)."""
        if self.top[0] >= needed:
            return
        cap = len(self.refc)
        new_cap = max(cap + cap // 2, cap + needed - int(self.top[0]) + 64)
        # in place (realloc: a large block is remapped, not copied next to the old one, so the
        # peak memory stays one pool); the pool is the only owner, kernels hold no views
        self.cells.resize((new_cap, self.tile, self.tile, CHANNELS), refcheck=False)
        self.refc = np.concatenate([self.refc, np.zeros(new_cap - cap, dtype=np.int32)])
        top = int(self.top[0])
        free = np.empty(new_cap, dtype=np.int32)
        free[:top] = self.free[:top]
        free[top : top + new_cap - cap] = np.arange(new_cap - 1, cap - 1, -1, dtype=np.int32)
        self.free = free
        self.top[0] = top + new_cap - cap

    def bound_tiles(self, xs: np.ndarray, ys: np.ndarray, rows: np.ndarray | None = None) -> int:
        """Upper bound on the new tiles that rays inside the boxes of rows of xs/ys (m) need:
        tiles in each box that particle `rows[i]` does not own alone yet."""
        span = self.tile * self.res
        side = self.tiles_per_side
        box = np.empty((len(xs), 4))  # columns TX0, TX1, TY0, TY1
        box[:, TX0] = np.floor((xs.min(axis=1) - self.origin_m) / span)
        box[:, TX1] = np.floor((xs.max(axis=1) - self.origin_m) / span)
        box[:, TY0] = np.floor((ys.min(axis=1) - self.origin_m) / span)
        box[:, TY1] = np.floor((ys.max(axis=1) - self.origin_m) / span)
        box = np.clip(box, 0, side - 1).astype(np.int64)
        if rows is None:
            rows = np.arange(len(xs))
        return int(_count_unowned(self.tables, self.refc, rows.astype(np.int64), box))

    def resample(self, parents: np.ndarray) -> None:
        """New particle i takes a copy of old particle parents[i]'s table (tiles shared)."""
        _retable(self.tables, parents.astype(np.int64), self.refc, self.free, self.top)
        self.tables = self.tables[parents]

    def share_from(self, src: int) -> None:
        """Every particle takes particle `src`'s table (used once, after the first scan)."""
        self.resample(np.full(self.tables.shape[0], src, dtype=np.int64))


@nb.njit(cache=True)
def _count_unowned(tables, refc, rows, box):  # pragma: no cover - numba
    n = 0
    for i in range(rows.shape[0]):
        p = rows[i]
        for ty in range(box[i, TY0], box[i, TY1] + 1):
            for tx in range(box[i, TX0], box[i, TX1] + 1):
                t = tables[p, ty, tx]
                if t < 0 or refc[t] > 1:
                    n += 1
    return n


@nb.njit(cache=True)
def _retable(tables, parents, refc, free, top):  # pragma: no cover - numba
    n = tables.shape[0]
    children = np.zeros(n, dtype=np.int64)
    for i in range(parents.shape[0]):
        children[parents[i]] += 1
    for p in range(n):
        d = children[p] - 1
        if d == 0:
            continue
        for ty in range(tables.shape[1]):
            for tx in range(tables.shape[2]):
                t = tables[p, ty, tx]
                if t >= 0:
                    refc[t] += d
                    if refc[t] == 0:
                        free[top[0]] = t
                        top[0] += 1


@nb.njit(cache=True, inline="always")
def writable_tile(tables, p, ty, tx, cells, refc, free, top):  # pragma: no cover - numba
    """The id of particle p's tile (ty, tx), made private to p (copied or allocated) first."""
    t = tables[p, ty, tx]
    if t >= 0 and refc[t] == 1:
        return t
    top[0] -= 1
    nt = free[top[0]]
    if t >= 0:
        cells[nt] = cells[t]
        refc[t] -= 1
    else:
        cells[nt] = 0.0
    refc[nt] = 1
    tables[p, ty, tx] = nt
    return nt


@nb.njit(cache=True)
def render(table, cells, tile, occ_threshold):  # pragma: no cover - numba
    """One particle's map as int8 (−1/0/100) over its allocated tiles' bounding box.

    Returns (data, tile_x0, tile_y0); data row 0 is the lowest y.
    """
    side_y, side_x = table.shape
    ty0, ty1, tx0, tx1 = side_y, -1, side_x, -1
    for ty in range(side_y):
        for tx in range(side_x):
            if table[ty, tx] >= 0:
                ty0 = min(ty0, ty)
                ty1 = max(ty1, ty)
                tx0 = min(tx0, tx)
                tx1 = max(tx1, tx)
    if ty1 < 0:
        return np.full((1, 1), -1, dtype=np.int8), side_x // 2, side_y // 2
    out = np.full(((ty1 - ty0 + 1) * tile, (tx1 - tx0 + 1) * tile), -1, dtype=np.int8)
    for ty in range(ty0, ty1 + 1):
        for tx in range(tx0, tx1 + 1):
            t = table[ty, tx]
            if t < 0:
                continue
            for iy in range(tile):
                for ix in range(tile):
                    v = cells[t, iy, ix, VISITS]
                    if v > 0:
                        h = cells[t, iy, ix, HITS]
                        val = 100 if h / v > occ_threshold else 0
                        out[(ty - ty0) * tile + iy, (tx - tx0) * tile + ix] = val
    return out, tx0, ty0
