"""Fold laser beams into particles' maps (numba): free cells along each ray, a hit at its end.

`integrate` takes, for every particle, the base pose in the map frame and the beams in the laser
frame (endpoint coordinates and whether the beam ends on a hit); beams without a hit (no return,
or longer than the usable range) were already cut to the usable range by the caller and only
clear free space. Rays are walked with integer Bresenham steps. Shared (copy-on-write) tiles are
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

import numba as nb
import numpy as np

from mazebot.slam.tilemap import HITS, SUMX, SUMY, VISITS, writable_tile

SAMPLE_TILE_FRACTION = 0.5  # spacing of the points of step 1 along a ray, tiles

WRITE_PRIVATE, COLLECT, WRITE_LISTED = 0, 1, 2


@nb.njit(cache=True, inline="always")
def _private(tables, refc, p, ty, tx):  # pragma: no cover - numba
    t = tables[p, ty, tx]
    return t >= 0 and refc[t] == 1


@nb.njit(cache=True)
def _walk(
    mode, tables, cells, refc, p, x0, y0, ex, ey, hit, res, origin, shift, listed, nlisted
):  # pragma: no cover - numba
    """Walk one ray of particle p from cell (x0, y0) to the cell of (ex, ey).

    WRITE_PRIVATE: write cells of private tiles; returns 1 when a cell was skipped.
    COLLECT: append the (ty, tx) of non-private tiles not yet in listed[:nlisted]; returns the
    new count. WRITE_LISTED: write only cells of tiles in listed[:nlisted]; returns 0.
    """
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
                    cur_ok = _private(tables, refc, p, ty, tx)
                if cur_ok:
                    write = True
                else:
                    out = 1
            else:
                found = False
                for k in range(out if mode == COLLECT else nlisted):
                    if listed[k, 0] == ty and listed[k, 1] == tx:
                        found = True
                        break
                if mode == COLLECT:
                    if not found and not _private(tables, refc, p, ty, tx):
                        listed[out, 0] = ty
                        listed[out, 1] = tx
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
def _laser(poses, p, mount):  # pragma: no cover - numba
    c = math.cos(poses[p, 2])
    s = math.sin(poses[p, 2])
    lx = poses[p, 0] + c * mount[0] - s * mount[1]
    ly = poses[p, 1] + s * mount[0] + c * mount[1]
    la = poses[p, 2] + mount[2]
    return lx, ly, math.cos(la), math.sin(la)


@nb.njit(cache=True)
def _claim(
    tables, cells, refc, free, top, res, origin, shift, poses, mount, bx, by
):  # pragma: no cover
    """Step 1: make private the tiles under points sampled along every ray."""
    side = tables.shape[1]
    inv = 1.0 / res
    spacing = max(1.0, SAMPLE_TILE_FRACTION * (1 << shift))
    for p in range(poses.shape[0]):
        lx, ly, cl, sl = _laser(poses, p, mount)
        for b in range(bx.shape[0]):
            ex = lx + cl * bx[b] - sl * by[b]
            ey = ly + sl * bx[b] + cl * by[b]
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
                    writable_tile(tables, p, ty, tx, cells, refc, free, top)
                ptx = tx
                pty = ty


@nb.njit(cache=True, parallel=True)
def _write(
    tables, cells, refc, res, origin, shift, poses, mount, bx, by, is_hit, missed
):  # pragma: no cover
    """Step 2: every particle's rays in parallel, private tiles only; flags rays that missed."""
    inv = 1.0 / res
    empty = np.zeros((0, 2), dtype=np.int64)
    for p in nb.prange(poses.shape[0]):
        lx, ly, cl, sl = _laser(poses, p, mount)
        x0 = int(math.floor((lx - origin) * inv))
        y0 = int(math.floor((ly - origin) * inv))
        for b in range(bx.shape[0]):
            ex = lx + cl * bx[b] - sl * by[b]
            ey = ly + sl * bx[b] + cl * by[b]
            missed[p, b] = _walk(
                WRITE_PRIVATE, tables, cells, refc, p, x0, y0, ex, ey, is_hit[b], res, origin,
                shift, empty, 0,
            )  # fmt: skip


@nb.njit(cache=True)
def _mend(
    tables, cells, refc, free, top, res, origin, shift, poses, mount, bx, by, is_hit, missed
):  # pragma: no cover
    """Step 3: per particle, claim the tiles its flagged rays skipped in step 2 (all of them
    first: a tile two rays skipped must be written by both), then write just those cells."""
    inv = 1.0 / res
    listed = np.empty((tables.shape[1] * tables.shape[2], 2), dtype=np.int64)  # unique tiles
    # what was private in step 2: claims below make other particles' shared tiles private
    # (their reference count drops), so decide from the counts as they were
    refc0 = refc.copy()
    for p in range(poses.shape[0]):
        lx, ly, cl, sl = _laser(poses, p, mount)
        x0 = int(math.floor((lx - origin) * inv))
        y0 = int(math.floor((ly - origin) * inv))
        n = 0
        for b in range(bx.shape[0]):
            if missed[p, b] != 0:
                ex = lx + cl * bx[b] - sl * by[b]
                ey = ly + sl * bx[b] + cl * by[b]
                n = _walk(
                    COLLECT, tables, cells, refc0, p, x0, y0, ex, ey, False, res, origin, shift,
                    listed, n,
                )  # fmt: skip
        for k in range(n):
            writable_tile(tables, p, listed[k, 0], listed[k, 1], cells, refc, free, top)
        for b in range(bx.shape[0]):
            if missed[p, b] != 0:
                ex = lx + cl * bx[b] - sl * by[b]
                ey = ly + sl * bx[b] + cl * by[b]
                _walk(
                    WRITE_LISTED, tables, cells, refc, p, x0, y0, ex, ey, is_hit[b], res, origin,
                    shift, listed, n,
                )  # fmt: skip


def integrate(tables, cells, refc, free, top, res, origin, tile, poses, mount, bx, by, is_hit):
    """Integrate one scan into every particle p's map at base pose poses[p] = (x, y, yaw).

    `tables` rows are the particles of `poses`; the pool must have enough free tiles
    (`TilePool.reserve` with `TilePool.bound_tiles`)."""
    shift = int(tile).bit_length() - 1
    _claim(tables, cells, refc, free, top, res, origin, shift, poses, mount, bx, by)
    missed = np.zeros((poses.shape[0], bx.shape[0]), dtype=np.int8)
    _write(tables, cells, refc, res, origin, shift, poses, mount, bx, by, is_hit, missed)
    if missed.any():
        _mend(
            tables, cells, refc, free, top, res, origin, shift, poses, mount, bx, by, is_hit,
            missed,
        )  # fmt: skip
