from __future__ import annotations

import numpy as np

from mazebot.slam.raycast import integrate
from mazebot.slam.tilemap import TilePool, render


def _write(pool: TilePool, p: int, x: float) -> None:
    """Fold one beam from the origin to (x, 0) into particle p's map."""
    tables = pool.tables[p : p + 1]
    pool.reserve(16)
    integrate(
        tables, pool.cells, pool.refc, pool.free, pool.top, pool.res, pool.origin_m, pool.tile,
        np.zeros((1, 3)), np.zeros(3), np.array([x]), np.array([0.0]), np.array([True]),
    )  # fmt: skip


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
