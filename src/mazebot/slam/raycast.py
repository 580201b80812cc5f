"""Fold laser beams into particles' maps (numba): free cells along each ray, a hit at its end.

`integrate` takes the maps being written as one `PoolWriter` bundle (`TilePool.writer()`: the
tables of the particles written, the pool and the map geometry) and the scan as one `ScanRays`
bundle (`scan_rays`: for every particle the base pose in the map frame, the laser mount, and the
beams in the laser frame: endpoint coordinates and whether the beam ends on a hit); beams
without a hit (no return, or longer than the usable range) were already cut to the usable range
by the caller and only clear free space. Poses are indexed with `X`, `Y`, `YAW`, listed tiles
with `TY`, `TX`. Rays are walked with integer Bresenham steps. Shared (copy-on-write) tiles are
copied before they change, and the particles are written in parallel threads:

1. serially, the tiles under points sampled along every ray are made private to their particle
   (copied or allocated: the only step that touches the shared pool bookkeeping);
2. in parallel, one particle per thread, every ray is walked and written where its tile is
   private; a ray that meets a tile step 1 missed (a corner the samples cut) is flagged;
3. serially, the flagged rays' missed tiles are made private and only their cells are written.

Every cell of every ray is therefore written exactly once, as in a plain serial walk.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numba as nb
import numpy as np

from mazebot.slam.beams import Beams
from mazebot.slam.tilemap import (
    DIRX,
    DIRY,
    HITS,
    SUMX,
    SUMY,
    VISITS,
    PoolWriter,
    writable_tile,
)

SAMPLE_TILE_FRACTION = 0.5  # spacing of the points of step 1 along a ray, tiles

WRITE_PRIVATE, COLLECT, WRITE_LISTED = 0, 1, 2
X, Y, YAW = 0, 1, 2  # a pose row (base pose, laser mount): x_m, y_m, yaw_rad
TY, TX = 0, 1  # a row of the listed tiles of step 3


class ScanRays(NamedTuple):
    """One scan as the writing kernels take it: the base pose (x, y, yaw) of every particle
    written (rows of the `PoolWriter`'s tables), the laser mount in the base frame, and the
    beams' endpoints in the laser frame (m) with whether each ends on a hit."""

    poses: np.ndarray
    mount: np.ndarray
    end_x: np.ndarray
    end_y: np.ndarray
    is_hit: np.ndarray


def scan_rays(poses: np.ndarray, mount: np.ndarray, beams: Beams) -> ScanRays:
    """The bundle of `integrate`: `beams`' mapping beams seen from base poses `poses` (n, 3)."""
    return ScanRays(
        np.asarray(poses, dtype=np.float64), np.asarray(mount, dtype=np.float64),
        beams.map_x, beams.map_y, beams.map_hit,
    )  # fmt: skip


@nb.njit(cache=True)
def _walk(mode, pw, refc, p, x0, y0, ex, ey, hit, listed, nlisted):  # pragma: no cover - numba
    """Walk one ray of particle p from cell (x0, y0) to the cell of (ex, ey); a tile is private
    when `refc` (the pool's counts, or a copy of them) says so.

    WRITE_PRIVATE: write cells of private tiles; returns 1 when a cell was skipped.
    COLLECT: append the (ty, tx) of non-private tiles not yet in listed[:nlisted]; returns the
    new count. WRITE_LISTED: write only cells of tiles in listed[:nlisted]; returns 0.
    """
    tables, cells, res, origin, shift = pw.tables, pw.cells, pw.res_m, pw.origin_m, pw.tile_shift
    side = tables.shape[1]
    inv = 1.0 / res
    x1 = int(math.floor((ex - origin) * inv))
    y1 = int(math.floor((ey - origin) * inv))
    dx = abs(x1 - x0)
    dy = abs(y1 - y0)
    sx = 1 if x1 > x0 else -1
    sy = 1 if y1 > y0 else -1
    err = dx - dy
    x = x0
    y = y0
    out = nlisted if mode == COLLECT else 0
    cur_tx = -1
    cur_ty = -1
    cur_ok = False
    while True:
        last = x == x1 and y == y1
        tx = x >> shift
        ty = y >> shift
        if x >= 0 and y >= 0 and tx < side and ty < side:
            write = False
            if mode == WRITE_PRIVATE:
                if tx != cur_tx or ty != cur_ty:  # a new tile: look it up once
                    cur_tx = tx
                    cur_ty = ty
                    t = tables[p, ty, tx]
                    cur_ok = t >= 0 and refc[t] == 1
                if cur_ok:
                    write = True
                else:
                    out = 1
            else:
                found = False
                for k in range(out if mode == COLLECT else nlisted):
                    if listed[k, TY] == ty and listed[k, TX] == tx:
                        found = True
                        break
                if mode == COLLECT:
                    t = tables[p, ty, tx]
                    if not found and not (t >= 0 and refc[t] == 1):
                        listed[out, TY] = ty
                        listed[out, TX] = tx
                        out += 1
                else:
                    write = found
            if write:
                t = tables[p, ty, tx]
                iy = y - (ty << shift)
                ix = x - (tx << shift)
                cells[t, iy, ix, VISITS] += 1.0
                if last and hit:
                    cells[t, iy, ix, HITS] += 1.0
                    cells[t, iy, ix, SUMX] += ex - (origin + (x + 0.5) * res)
                    cells[t, iy, ix, SUMY] += ey - (origin + (y + 0.5) * res)
                    # the beam's direction (from the laser's cell centre): the side it hit
                    ux = ex - (origin + (x0 + 0.5) * res)
                    uy = ey - (origin + (y0 + 0.5) * res)
                    un = math.hypot(ux, uy)
                    if un > 0.0:
                        cells[t, iy, ix, DIRX] += ux / un
                        cells[t, iy, ix, DIRY] += uy / un
        if last:
            break
        e2 = 2 * err
        if e2 > -dy:
            err -= dy
            x += sx
        if e2 < dx:
            err += dx
            y += sy
    return out


@nb.njit(cache=True, inline="always")
def _laser(rays, p):  # pragma: no cover - numba
    """Particle p's laser pose: position and the cosine and sine of its heading."""
    pose, mount = rays.poses[p], rays.mount
    c = math.cos(pose[YAW])
    s = math.sin(pose[YAW])
    lx = pose[X] + c * mount[X] - s * mount[Y]
    ly = pose[Y] + s * mount[X] + c * mount[Y]
    la = pose[YAW] + mount[YAW]
    return lx, ly, math.cos(la), math.sin(la)


@nb.njit(cache=True, inline="always")
def _end(rays, b, lx, ly, cl, sl):  # pragma: no cover - numba
    """Beam b's endpoint in the map frame, seen from laser pose (lx, ly) of heading (cl, sl)."""
    bx, by = rays.end_x[b], rays.end_y[b]
    return lx + cl * bx - sl * by, ly + sl * bx + cl * by


@nb.njit(cache=True, inline="always")
def _start_cell(pw, lx, ly):  # pragma: no cover - numba
    inv = 1.0 / pw.res_m
    return int(math.floor((lx - pw.origin_m) * inv)), int(math.floor((ly - pw.origin_m) * inv))


@nb.njit(cache=True)
def _claim(pw, rays):  # pragma: no cover - numba
    """Step 1: make private the tiles under points sampled along every ray."""
    side = pw.tables.shape[1]
    inv = 1.0 / pw.res_m
    origin = pw.origin_m
    shift = pw.tile_shift
    spacing = max(1.0, SAMPLE_TILE_FRACTION * (1 << shift))
    for p in range(rays.poses.shape[0]):
        lx, ly, cl, sl = _laser(rays, p)
        for b in range(rays.end_x.shape[0]):
            ex, ey = _end(rays, b, lx, ly, cl, sl)
            length = math.hypot(ex - lx, ey - ly) * inv
            n = int(length / spacing) + 1
            ptx = -1
            pty = -1
            for k in range(n + 1):
                f = k / n
                gx = int(math.floor((lx + f * (ex - lx) - origin) * inv))
                gy = int(math.floor((ly + f * (ey - ly) - origin) * inv))
                tx = gx >> shift
                ty = gy >> shift
                if (tx != ptx or ty != pty) and gx >= 0 and gy >= 0 and tx < side and ty < side:
                    writable_tile(pw.tables, p, ty, tx, pw.cells, pw.refc, pw.free, pw.top)
                ptx = tx
                pty = ty


@nb.njit(cache=True, parallel=True)
def _write(pw, rays, missed):  # pragma: no cover - numba
    """Step 2: every particle's rays in parallel, private tiles only; flags rays that missed."""
    empty = np.zeros((0, 2), dtype=np.int64)
    for p in nb.prange(rays.poses.shape[0]):
        lx, ly, cl, sl = _laser(rays, p)
        x0, y0 = _start_cell(pw, lx, ly)
        for b in range(rays.end_x.shape[0]):
            ex, ey = _end(rays, b, lx, ly, cl, sl)
            missed[p, b] = _walk(
                WRITE_PRIVATE, pw, pw.refc, p, x0, y0, ex, ey, rays.is_hit[b], empty, 0
            )


@nb.njit(cache=True)
def _mend(pw, rays, missed):  # pragma: no cover - numba
    """Step 3: per particle, claim the tiles its flagged rays skipped in step 2 (all of them
    first: a tile two rays skipped must be written by both), then write just those cells."""
    tables = pw.tables
    listed = np.empty((tables.shape[1] * tables.shape[2], 2), dtype=np.int64)  # unique tiles
    # what was private in step 2: claims below make other particles' shared tiles private
    # (their reference count drops), so decide from the counts as they were
    refc0 = pw.refc.copy()
    for p in range(rays.poses.shape[0]):
        lx, ly, cl, sl = _laser(rays, p)
        x0, y0 = _start_cell(pw, lx, ly)
        n = 0
        for b in range(rays.end_x.shape[0]):
            if missed[p, b] != 0:
                ex, ey = _end(rays, b, lx, ly, cl, sl)
                n = _walk(COLLECT, pw, refc0, p, x0, y0, ex, ey, False, listed, n)
        for k in range(n):
            writable_tile(tables, p, listed[k, TY], listed[k, TX], pw.cells, pw.refc, pw.free,
                          pw.top)  # fmt: skip
        for b in range(rays.end_x.shape[0]):
            if missed[p, b] != 0:
                ex, ey = _end(rays, b, lx, ly, cl, sl)
                _walk(WRITE_LISTED, pw, pw.refc, p, x0, y0, ex, ey, rays.is_hit[b], listed, n)


def integrate(pw: PoolWriter, rays: ScanRays) -> None:
    """Integrate one scan into every particle p's map (table row p of `pw`) at base pose
    `rays.poses[p]` = (x, y, yaw).

    The pool must have enough free tiles (`TilePool.reserve` with `TilePool.bound_tiles`) and
    `pw` be built after the reserve (`TilePool.writer`)."""
    _claim(pw, rays)
    missed = np.zeros((rays.poses.shape[0], rays.end_x.shape[0]), dtype=np.int8)
    _write(pw, rays, missed)
    if missed.any():
        _mend(pw, rays, missed)
