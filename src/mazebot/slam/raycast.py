"""Fold laser beams into particles' maps (numba): free cells along each ray, a hit at its end.

`integrate` takes, for every particle, the base pose in the map frame and the beams in the laser
frame (endpoint coordinates and whether the beam ends on a hit); beams without a hit (no return,
or longer than the usable range) were already cut to the usable range by the caller and only
clear free space. Rays are walked with integer Bresenham steps; writes go through
`writable_tile`, so shared tiles are copied before they change.
"""

from __future__ import annotations

import math

import numba as nb

from mazebot.slam.tilemap import writable_tile


@nb.njit(cache=True)
def integrate(
    tables, cells, refc, free, top, res, origin, tile, poses, mount, bx, by, is_hit
):  # pragma: no cover - numba
    """Integrate one scan into every particle p's map at base pose poses[p] = (x, y, yaw)."""
    side = tables.shape[1]
    inv = 1.0 / res
    shift = 0
    while (1 << shift) < tile:
        shift += 1
    for p in range(poses.shape[0]):
        c = math.cos(poses[p, 2])
        s = math.sin(poses[p, 2])
        lx = poses[p, 0] + c * mount[0] - s * mount[1]
        ly = poses[p, 1] + s * mount[0] + c * mount[1]
        la = poses[p, 2] + mount[2]
        cl = math.cos(la)
        sl = math.sin(la)
        x0 = int(math.floor((lx - origin) * inv))
        y0 = int(math.floor((ly - origin) * inv))
        for b in range(bx.shape[0]):
            ex = lx + cl * bx[b] - sl * by[b]
            ey = ly + sl * bx[b] + cl * by[b]
            x1 = int(math.floor((ex - origin) * inv))
            y1 = int(math.floor((ey - origin) * inv))
            dx = abs(x1 - x0)
            dy = abs(y1 - y0)
            sx = 1 if x1 > x0 else -1
            sy = 1 if y1 > y0 else -1
            err = dx - dy
            x = x0
            y = y0
            cur_tx = -1
            cur_ty = -1
            t = -1
            while True:
                last = x == x1 and y == y1
                tx = x >> shift
                ty = y >> shift
                if x >= 0 and y >= 0 and tx < side and ty < side:
                    if tx != cur_tx or ty != cur_ty:
                        t = writable_tile(tables, p, ty, tx, cells, refc, free, top)
                        cur_tx = tx
                        cur_ty = ty
                    iy = y - (ty << shift)
                    ix = x - (tx << shift)
                    cells[t, iy, ix, 0] += 1.0
                    if last and is_hit[b]:
                        cells[t, iy, ix, 1] += 1.0
                        cells[t, iy, ix, 2] += ex - (origin + (x + 0.5) * res)
                        cells[t, iy, ix, 3] += ey - (origin + (y + 0.5) * res)
                if last:
                    break
                e2 = 2 * err
                if e2 > -dy:
                    err -= dy
                    x += sx
                if e2 < dx:
                    err += dx
                    y += sy
