"""What the looks promised and did not reveal: cells `nbv` stops expecting to see from that side.

A view's gain counts the unknown cells its rays reach through the map; a drifted or holey map
can show a pocket through a hole in a wall that the sensor cannot see through. Left alone, the
strategy returns to such views again and again (spiral maze 11, `--mapper truth`: 120 s of
looks at 30-40 phantom cells while the outer ring waited; coverage 0.557). `LookLedger`
remembers, per world cell and per side it was looked at from (one of `SECTORS` bearings from
the look's pose to the cell), the looks that promised it and left it unknown: after
`dud_looks` of them, or at once (with its unknown neighbours) when a look revealed less than
`reveal_frac` of its whole promise, the cell adds no gain to rays that reach it within about
45° of that bearing. From another side it still counts: a look through a gap in the map's
wall from the ring outside says nothing of a look from inside the ring (spiral 11, `slam`:
40 inner-ring cells given up for every side left that ring for the last 120 s; coverage
0.934). A failed look counts for its own sector and the two beside it, so looks from nearby
bearings add up; a sector given up blocks its neighbours too.

(`nbv` leaves the at-once rule off: it took spiral 11 from 0.557 to 0.752 with the `truth`
mapper, but with `slam`, whose map turns a cell known only after more than one look's
evidence, it gave up on whole corridors: spiral 102 0.945 with it, 0.997 without.) Before
"done" every given-up cell is tried once more (a look may have been cut short); what fails
again stays given up, so the exploration ends. Pure: the grid arrives with each call.
"""

from __future__ import annotations

import math

import numpy as np

from mazebot.mapping.grid import UNKNOWN, OccupancyGrid

SECTORS = 16  # bearings a cell's failed looks are told apart by (22.5° each)
_NEIGHBOURS = np.array([(dx, dy) for dx in (-1, 0, 1) for dy in (-1, 0, 1)], dtype=float)


def sector_of(bearing_rad: np.ndarray) -> np.ndarray:
    """The sector (0 … SECTORS−1) of world bearings, rad."""
    k = np.floor(np.mod(bearing_rad, 2.0 * math.pi) / (2.0 * math.pi / SECTORS))
    return np.minimum(k.astype(np.int64), SECTORS - 1)


def _spread(bits: int) -> int:
    """The sectors of `bits` and the one on either side (a ring of SECTORS bits)."""
    full = (1 << SECTORS) - 1
    return (
        bits | (bits << 1) | (bits >> 1) | (bits >> (SECTORS - 1)) | (bits << (SECTORS - 1))
    ) & full


def _unknown(grid: OccupancyGrid, pts: np.ndarray) -> np.ndarray:
    """Which of the world points lie in unknown cells of the grid."""
    res = grid.resolution_m
    r = np.floor((pts[:, 1] - grid.origin_y_m) / res).astype(np.int64)
    c = np.floor((pts[:, 0] - grid.origin_x_m) / res).astype(np.int64)
    ok = (r >= 0) & (r < grid.height) & (c >= 0) & (c < grid.width)
    out = np.zeros(len(pts), dtype=bool)
    out[ok] = grid.data[r[ok], c[ok]] == UNKNOWN
    return out


class LookLedger:
    def __init__(self, dud_looks: int, reveal_frac: float) -> None:
        self.dud_looks, self.reveal_frac = dud_looks, reveal_frac
        self.reset()

    def reset(self) -> None:
        self.promised = np.zeros((0, 2))  # cells the look under way promised (world centres)
        self.origin: tuple[float, float] = (0.0, 0.0)  # … and where it looks from
        # failed looks per (world cell index, sector of the bearing they came from)
        self.looks: dict[tuple[int, int, int], int] = {}
        self.at_retry: dict[tuple[int, int, int], int] | None = None  # the counts at the retry
        # the cells given up on: world centres and the sectors (bit k: bearings in sector k)
        # from which their rays add no gain
        self.dud = np.zeros((0, 3))

    def promise(self, cells: np.ndarray, from_xy: tuple[float, float]) -> None:
        self.promised, self.origin = cells, from_xy

    def settle(self, grid: OccupancyGrid) -> None:
        """The look is over: count its promised cells that are still unknown."""
        pts, self.promised = self.promised, np.zeros((0, 2))
        if not len(pts):
            return
        res = grid.resolution_m
        still = _unknown(grid, pts)
        left, floor = pts[still], 0
        if still.mean() > 1.0 - self.reveal_frac:
            # (almost) nothing of the promise revealed: its cells and their unknown
            # neighbours go at once
            near = (left[:, None, :] + _NEIGHBOURS[None, :, :] * res).reshape(-1, 2)
            left = np.unique(np.concatenate([left, near[_unknown(grid, near)]]), axis=0)
            floor = self.dud_looks
        ox, oy = self.origin
        sectors = sector_of(np.arctan2(left[:, 1] - oy, left[:, 0] - ox))
        added = False
        for (x, y), s in zip(left, sectors, strict=True):
            i, j = int(math.floor(x / res)), int(math.floor(y / res))
            for k in (s - 1, s, s + 1):
                key = (i, j, int(k) % SECTORS)
                n = max(self.looks.get(key, 0) + 1, floor)
                self.looks[key] = n
                added |= n >= self.dud_looks
        if added:
            self._given_up(res)

    def _given_up(self, res: float) -> None:
        was = self.at_retry or {}
        bits: dict[tuple[int, int], int] = {}
        for (i, j, k), n in self.looks.items():
            if n >= self.dud_looks and n > was.get((i, j, k), 0):
                bits[(i, j)] = bits.get((i, j), 0) | (1 << k)
        self.dud = np.array(
            [((i + 0.5) * res, (j + 0.5) * res, _spread(b)) for (i, j), b in bits.items()]
        ).reshape(-1, 3)

    def retry(self) -> bool:
        """Before "done": give every given-up cell one more chance (once per run); True if
        there were any."""
        if self.at_retry is not None or not len(self.dud):
            return False
        self.at_retry = dict(self.looks)
        self.dud = np.zeros((0, 3))
        return True
