from __future__ import annotations

import numpy as np

from mazebot.slam.raycast import ScanRays, integrate
from mazebot.slam.tilemap import CHANNELS, TilePool, render


def _write(pool: TilePool, p: int, x: float) -> None:
    """Fold one beam from the origin to (x, 0) into particle p's map."""
    pool.reserve(16)
    rays = ScanRays(np.zeros((1, 3)), np.zeros(3), np.array([x]), np.array([0.0]), np.array([True]))
    integrate(pool.writer(slice(p, p + 1)), rays)


def test_resampled_particles_share_tiles_until_one_writes() -> None:
    pool = TilePool(3, 0.05, 16, 20.0)
    _write(pool, 0, 0.5)
    pool.share_from(0)
    used = pool.tiles_in_use
    assert (pool.tables[1] == pool.tables[0]).all() and (pool.tables[2] == pool.tables[0]).all()
    _write(pool, 1, 0.7)  # particle 1 writes: it gets its own copy of the tile(s) it touched
    assert pool.tiles_in_use > used
    g0, _, _ = render(pool.tables[0], pool.cells, pool.tile, 0.25)
    g1, _, _ = render(pool.tables[1], pool.cells, pool.tile, 0.25)
    g2, _, _ = render(pool.tables[2], pool.cells, pool.tile, 0.25)
    assert (g0 == g2).all() and not (g0 == g1).all()
    assert (g1 == 100).sum() == 2 and (g0 == 100).sum() == 1


def test_resampling_frees_tiles_of_dropped_particles() -> None:
    pool = TilePool(2, 0.05, 16, 20.0)
    _write(pool, 0, 0.5)
    _write(pool, 1, -0.5)
    own0 = pool.tables[0][pool.tables[0] >= 0]
    own1 = pool.tables[1][pool.tables[1] >= 0]
    assert pool.tiles_in_use == len(own0) + len(own1) and not set(own0) & set(own1)
    pool.resample(np.array([0, 0]))
    assert pool.tiles_in_use == len(own0)
    assert (pool.refc[own0] == 2).all() and (pool.refc[own1] == 0).all()


def test_pool_grows_on_demand() -> None:
    pool = TilePool(1, 0.05, 8, 50.0)
    cap = len(pool.refc)
    pool.reserve(cap + 10)
    assert pool.top[0] >= cap + 10 and len(pool.refc) > cap


def _dense(pool: TilePool, p: int) -> np.ndarray:
    t = pool.tables[p]
    k = pool.tile
    out = np.zeros((t.shape[0] * k, t.shape[1] * k, CHANNELS), dtype=np.float64)
    for ty, tx in zip(*np.nonzero(t >= 0), strict=True):
        out[ty * k : (ty + 1) * k, tx * k : (tx + 1) * k] = pool.cells[t[ty, tx]]
    return out


def _reference(dense: np.ndarray, pool: TilePool, pose, bx, by, hit) -> None:
    """A plain serial Bresenham walk in Python: what the parallel kernel must reproduce."""
    res, o = pool.res, pool.origin_m
    x0, y0 = int(np.floor((pose[0] - o) / res)), int(np.floor((pose[1] - o) / res))
    c, s = np.cos(pose[2]), np.sin(pose[2])
    for b in range(len(bx)):
        ex, ey = pose[0] + c * bx[b] - s * by[b], pose[1] + s * bx[b] + c * by[b]
        x1, y1 = int(np.floor((ex - o) / res)), int(np.floor((ey - o) / res))
        dx, dy = abs(x1 - x0), abs(y1 - y0)
        sx, sy = (1 if x1 > x0 else -1), (1 if y1 > y0 else -1)
        err, x, y = dx - dy, x0, y0
        while True:
            last = x == x1 and y == y1
            if 0 <= x < dense.shape[1] and 0 <= y < dense.shape[0]:
                dense[y, x, 0] += 1
                if last and hit[b]:
                    dense[y, x, 1] += 1
                    dense[y, x, 2] += np.float32(ex - (o + (x + 0.5) * res))
                    dense[y, x, 3] += np.float32(ey - (o + (y + 0.5) * res))
                    ux, uy = ex - (o + (x0 + 0.5) * res), ey - (o + (y0 + 0.5) * res)
                    un = np.hypot(ux, uy)
                    if un > 0:  # the beam's direction, from the laser's cell centre
                        dense[y, x, 4] += np.float32(ux / un)
                        dense[y, x, 5] += np.float32(uy / un)
            if last:
                break
            e2 = 2 * err
            if e2 > -dy:
                err, x = err - dy, x + sx
            if e2 < dx:
                err, y = err + dx, y + sy


def test_parallel_integration_writes_every_cell_once_like_a_serial_walk() -> None:
    from mazebot.slam import raycast

    rng = np.random.default_rng(3)
    n, nb = 8, 180
    pool = TilePool(n, 0.05, 8, 12.0)  # small tiles: rays cut many tile corners
    ref = [_dense(pool, p) for p in range(n)]
    mended = 0
    poses = np.zeros((n, 3))
    for step in range(8):
        if step > 0:  # shared tiles: resample as the filter does, from few parents
            parents = rng.integers(0, 3, n)
            pool.resample(parents)
            ref = [ref[i].copy() for i in parents]
            poses = poses[parents]
        # siblings move alike, so their rays skip the same shared tiles in step 2
        poses = poses + np.array([0.3, 0.2, 0.4]) + rng.normal(0.0, 0.01, (n, 3))
        ang = np.linspace(-2.0, 2.0, nb)
        rr = rng.uniform(0.2, 5.5, nb)
        bx, by, hit = rr * np.cos(ang), rr * np.sin(ang), rng.random(nb) < 0.7
        pool.reserve(4000)
        # the first two steps alone: some rays must need step 3 for the test to mean anything
        probe = TilePool(n, 0.05, 8, 12.0)
        probe.reserve(4000)
        rays = raycast.ScanRays(poses, np.zeros(3), bx, by, hit)
        raycast._claim(probe.writer(), rays)
        missed = np.zeros((n, nb), dtype=np.int8)
        raycast._write(probe.writer(), rays, missed)
        mended += int(missed.sum())
        integrate(pool.writer(), rays)
        for p in range(n):
            _reference(ref[p], pool, poses[p], bx, by, hit)
    assert mended > 0
    for p in range(n):
        got = _dense(pool, p)
        assert np.array_equal(got[..., :2], ref[p][..., :2])
        assert np.allclose(got[..., 2:], ref[p][..., 2:], atol=1e-4)
    held = np.bincount(pool.tables[pool.tables >= 0], minlength=len(pool.refc))
    assert np.array_equal(held, pool.refc)  # the copy-on-write bookkeeping stays exact
