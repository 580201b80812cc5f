"""Dijkstra on a cost grid (8-connected, compiled): the shortest-path kernel of the planners.

`dijkstra(cost, row, col)` returns the path cost from a cell to every cell and the flat index of
each cell's parent (−1: none); `dijkstra_within` stops at a cost limit. A step between
4-adjacent cells costs the mean of their two cell costs, a diagonal step √2 times that;
infinite cells are impassable. Pure, no I/O.
"""

from __future__ import annotations

import heapq
import math

import numba
import numpy as np


@numba.njit(cache=True)
def dijkstra(
    cost: np.ndarray, sr: int, sc: int
) -> tuple[np.ndarray, np.ndarray]:  # pragma: no cover
    return dijkstra_within(cost, sr, sc, math.inf)


@numba.njit(cache=True)
def dijkstra_within(
    cost: np.ndarray, sr: int, sc: int, limit: float
) -> tuple[np.ndarray, np.ndarray]:  # pragma: no cover
    """`dijkstra` that stops once every cell within `limit` is settled: those cells' costs
    are exact, every other cell's is above `limit` (or inf)."""
    h, w = cost.shape
    dist = np.full((h, w), np.inf)
    parent = np.full(h * w, -1, dtype=np.int64)
    dist[sr, sc] = 0.0
    heap = [(0.0, sr * w + sc)]
    drs = (-1, -1, -1, 0, 0, 1, 1, 1)
    dcs = (-1, 0, 1, -1, 1, -1, 0, 1)
    while heap:
        d, i = heapq.heappop(heap)
        if d > limit:
            break
        r, c = i // w, i % w
        if d > dist[r, c]:
            continue
        for k in range(8):
            nr, nc = r + drs[k], c + dcs[k]
            if nr < 0 or nr >= h or nc < 0 or nc >= w:
                continue
            cc = cost[nr, nc]
            if not math.isfinite(cc):
                continue
            step = 1.4142135623730951 if (drs[k] != 0 and dcs[k] != 0) else 1.0
            nd = d + step * 0.5 * (cost[r, c] + cc)
            if nd < dist[nr, nc]:
                dist[nr, nc] = nd
                parent[nr * w + nc] = i
                heapq.heappush(heap, (nd, nr * w + nc))
    return dist, parent
