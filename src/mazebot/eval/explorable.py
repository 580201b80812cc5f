"""What can be mapped at all, and how soon: the explorable cells and the physical lower bound.

On a raster of the true world (cell centres with their exact signed distance to the nearest
surface, as `mazebot.eval.truth.GroundTruth` holds it) this module finds

- **reachable poses**: cell centres where the robot's centre clears every surface by
  `passage_m / 2` (so passages at least `passage_m` wide are passable), 4-connected to the
  start (or, when the start itself is that tight, to the components next to it);
- **travel distance** from the start to every reachable cell: Dijkstra on the 16-neighbourhood
  (orthogonal, diagonal and knight moves, each only between reachable cells whose straddled
  cells are reachable too), divided by 1.0274, the largest ratio of a 16-neighbour path to the
  straight line, so that it never exceeds the true shortest path of the disc's centre;
- **first view**: for every cell, the smallest travel distance of a reachable pose from which the
  cell's centre is in line of sight within `range_m`: 720 rays from one pose per 0.1 m block of
  reachable cells (the block's least-travel cell, credited with that travel), through cells
  whose centre is more than 0.75 cell from every obstacle, so thin walls stay opaque; a 360°
  sensor, free rotation, no minimum range;
- **explorable cells**: free cells at least `margin_m` from every surface (a map cell that holds
  a wall is rightly occupied, so cells that close cannot count against a map) that are seen from
  some reachable pose. Coverage (`mazebot.eval.measures`) counts exactly these cells.

`lower_bound` turns the first views into times: no strategy driving at `speed_mps` can have
seen a share q of the explorable cells before the q-quantile of their first-view distances
divided by the speed. Pure numpy/numba, no I/O.
"""

from __future__ import annotations

import heapq
import math
from dataclasses import dataclass

import numba
import numpy as np
from scipy import ndimage

PASSAGE_M = 0.42  # narrowest passage the robot (0.356 m wide) must go through
MARGIN_M = 0.10  # the measures' 0.10 m tolerance: cells this near a surface are not counted
RANGE_M = 10.0  # the Kinect's range_max
RAYS = 720
POSE_STRIDE = 2  # rays are cast from one pose per 2 × 2 cells (0.1 m)
_KNIGHT_RATIO = 1.0274  # max (16-neighbour path length) / (straight line)
_FOUR = np.array([[0, 1, 0], [1, 1, 1], [0, 1, 0]], dtype=bool)


@dataclass(frozen=True, slots=True, eq=False)
class Explorable:
    """Per truth cell (same shape as the raster): reachable, travel and first-view distances."""

    reachable: np.ndarray  # bool: a pose the robot can reach through passages ≥ passage_m
    travel_m: np.ndarray  # lower bound of the path length from the start (inf: unreachable)
    first_view_m: np.ndarray  # travel to the nearest pose that sees the cell (inf: never)
    counted: np.ndarray  # bool: the explorable cells (free, ≥ margin from surfaces, seen)
    starts: np.ndarray  # (n, 2) rows/cols the travel is measured from
    opaque: np.ndarray  # bool: cells that stop the rays
    range_m: float  # the sensor range the first views were found with

    @property
    def n_counted(self) -> int:
        return int(self.counted.sum())


@dataclass(frozen=True, slots=True)
class LowerBound:
    cells: int
    t95_s: float
    t99_s: float
    t100_s: float
    speed_mps: float


@numba.njit(cache=True)
def _dijkstra16(
    mask: np.ndarray, starts: np.ndarray, res: float, slowness: np.ndarray
) -> np.ndarray:  # pragma: no cover
    """Least cost from `starts` over `mask`: a step costs its length times the mean of the two
    cells' `slowness` (1: metres; s/m: seconds)."""
    h, w = mask.shape
    dist = np.full((h, w), np.inf)
    heap = [(0.0, np.int64(0))]
    heap.pop()
    for k in range(starts.shape[0]):
        r, c = starts[k, 0], starts[k, 1]
        dist[r, c] = 0.0
        heap.append((0.0, np.int64(r * w + c)))
    heapq.heapify(heap)
    drs = (-1, -1, -1, 0, 0, 1, 1, 1, -2, -2, -1, -1, 1, 1, 2, 2)
    dcs = (-1, 0, 1, -1, 1, -1, 0, 1, -1, 1, -2, 2, -2, 2, -1, 1)
    while heap:
        d, i = heapq.heappop(heap)
        r, c = i // w, i % w
        if d > dist[r, c]:
            continue
        for k in range(16):
            dr, dc = drs[k], dcs[k]
            nr, nc = r + dr, c + dc
            if nr < 0 or nr >= h or nc < 0 or nc >= w or not mask[nr, nc]:
                continue
            if abs(dr) == 1 and abs(dc) == 1:  # diagonal: both cells beside it
                ok = mask[r + dr, c] and mask[r, c + dc]
            elif abs(dr) == 2:  # knight moves: the two cells the segment crosses
                ok = mask[r + dr // 2, c] and mask[r + dr // 2, c + dc]
            elif abs(dc) == 2:
                ok = mask[r, c + dc // 2] and mask[r + dr, c + dc // 2]
            else:
                ok = True
            if not ok:
                continue
            nd = d + res * math.sqrt(dr * dr + dc * dc) * 0.5 * (slowness[r, c] + slowness[nr, nc])
            if nd < dist[nr, nc]:
                dist[nr, nc] = nd
                heapq.heappush(heap, (nd, np.int64(nr * w + nc)))
    return dist


@numba.njit(cache=True)
def first_view(
    opaque: np.ndarray, travel: np.ndarray, res: float, range_m: float, rays: int, stride: int
) -> np.ndarray:  # pragma: no cover
    """For every cell, the least travel of a reachable pose whose rays reach the cell (one pose
    per `stride` × `stride` block of cells, credited with the block's least travel)."""
    h, w = opaque.shape
    out = np.full((h, w), np.inf)
    step = 0.5 * res
    n_steps = int(range_m / step) + 1
    cs = np.cos(np.arange(rays) * (2.0 * math.pi / rays))
    sn = np.sin(np.arange(rays) * (2.0 * math.pi / rays))
    for br in range(0, h, stride):
        for bc in range(0, w, stride):
            # one pose per stride × stride block: its reachable cell of least travel
            t, r0, c0 = math.inf, -1, -1
            for r in range(br, min(br + stride, h)):
                for c in range(bc, min(bc + stride, w)):
                    if travel[r, c] < t:
                        t, r0, c0 = travel[r, c], r, c
            if not math.isfinite(t):
                continue
            if t < out[r0, c0]:
                out[r0, c0] = t
            x0, y0 = (c0 + 0.5) * res, (r0 + 0.5) * res
            for k in range(rays):
                pr, pc = r0, c0
                for s in range(1, n_steps):
                    x = x0 + cs[k] * s * step
                    y = y0 + sn[k] * s * step
                    c, r = int(x / res), int(y / res)
                    if r < 0 or r >= h or c < 0 or c >= w:
                        break
                    if r != pr and c != pc and opaque[pr, c] and opaque[r, pc]:
                        break  # between two opaque cells that touch at a corner
                    if t < out[r, c]:
                        out[r, c] = t
                    if opaque[r, c]:
                        break
                    pr, pc = r, c
    return out


def explorable_cells(
    sd_m: np.ndarray,
    res_m: float,
    origin_m: float,
    start_xy_m: tuple[float, float],
    *,
    passage_m: float = PASSAGE_M,
    margin_m: float = MARGIN_M,
    range_m: float = RANGE_M,
    robot_radius_m: float = 0.178,
) -> Explorable:
    """The analysis of the module docstring on a raster whose cell (row, col) has its centre at
    (origin + (col + ½)·res, origin + (row + ½)·res) and signed distance `sd_m[row, col]`."""
    pose_ok = sd_m >= passage_m / 2.0
    labels, _ = ndimage.label(pose_ok, structure=_FOUR)
    sc = int((start_xy_m[0] - origin_m) // res_m)
    sr = int((start_xy_m[1] - origin_m) // res_m)
    h, w = sd_m.shape
    sr, sc = min(max(sr, 0), h - 1), min(max(sc, 0), w - 1)
    if labels[sr, sc] > 0:
        keep = [int(labels[sr, sc])]
    else:  # the start is tighter than a passage: the components a short move away
        reach = passage_m / 2.0 - robot_radius_m + 2 * res_m
        k = int(math.ceil(reach / res_m))
        sub = labels[max(sr - k, 0) : sr + k + 1, max(sc - k, 0) : sc + k + 1]
        keep = [int(v) for v in np.unique(sub[sub > 0])]
    reachable = np.isin(labels, keep) if keep else np.zeros_like(pose_ok)
    starts = np.argwhere(reachable & (labels == labels[sr, sc])) if labels[sr, sc] > 0 else None
    if starts is None or len(starts) == 0:
        # seed every reachable cell within the short move with its straight-line distance 0
        # (a lower bound), or the start cell alone
        rr, cc = np.nonzero(reachable)
        near = np.hypot(rr - sr, cc - sc) * res_m <= passage_m / 2.0 - robot_radius_m + 2 * res_m
        starts = np.column_stack((rr[near], cc[near])) if near.any() else np.zeros((0, 2), int)
    else:
        starts = np.array([[sr, sc]])
    starts = starts.astype(np.int64)
    travel = _dijkstra16(reachable, starts, res_m, np.ones(sd_m.shape)) / _KNIGHT_RATIO
    opaque = sd_m < 0.75 * res_m  # walls thinner than a cell still stop the rays
    first = first_view(opaque, travel, res_m, range_m, RAYS, POSE_STRIDE)
    counted = (sd_m >= margin_m) & np.isfinite(first)
    return Explorable(reachable, travel, first, counted, starts, opaque, range_m)


def travel_time_s(ex: Explorable, slowness_s_per_m: np.ndarray, res_m: float) -> np.ndarray:
    """Least travel time from the start to every reachable cell when crossing a cell takes
    `slowness_s_per_m` per metre (a lower bound of the disc centre's, as `travel_m` is)."""
    return _dijkstra16(ex.reachable, ex.starts, res_m, slowness_s_per_m) / _KNIGHT_RATIO


def first_view_s(ex: Explorable, travel_s: np.ndarray, res_m: float) -> np.ndarray:
    """Per cell, the least of `travel_s` over the reachable poses that see it (as
    `first_view_m`)."""
    return first_view(ex.opaque, travel_s, res_m, ex.range_m, RAYS, POSE_STRIDE)


def lower_bound(ex: Explorable, speed_mps: float = 0.25) -> LowerBound:
    """Times before which no strategy can have seen 95 %, 99 %, 100 % of the explorable cells."""
    return bound_of(ex.first_view_m[ex.counted] / speed_mps, speed_mps)


def bound_of(times_s: np.ndarray, speed_mps: float) -> LowerBound:
    """The 95 %, 99 % and 100 % quantiles of the explorable cells' first-view times."""
    d = np.sort(times_s)
    if d.size == 0:
        return LowerBound(0, 0.0, 0.0, 0.0, speed_mps)

    def q(frac: float) -> float:
        return float(d[max(0, math.ceil(frac * d.size) - 1)])

    return LowerBound(int(d.size), q(0.95), q(0.99), q(1.0), speed_mps)
