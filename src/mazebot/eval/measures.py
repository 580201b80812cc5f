"""The map measures of DESIGN.md, computed against a `GroundTruth`.

- coverage: share of explorable truth cells whose map cell is free.
- wall recall: share of true surface cells with a map-occupied cell centre within 0.10 m.
- wall precision: share of map-occupied cells whose centre is within 0.10 m of (or inside) a
  true obstacle (beyond the arena, only within 0.10 m of the wall); 1.0 for a map with no
  occupied cell (nothing claimed, nothing wrong).
- false free: map-free cells lying deeper than 0.10 m inside an obstacle (count and share of
  the map's free cells).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numba
import numpy as np

from mazebot.eval.truth import GroundTruth
from mazebot.mapping.grid import FREE, OCCUPIED, OccupancyGrid


@dataclass(frozen=True, slots=True)
class MapMeasures:
    coverage: float
    wall_recall: float
    wall_precision: float
    false_free: float
    false_free_cells: int

    def as_dict(self) -> dict[str, float]:
        return asdict(self)


def coverage(truth: GroundTruth, grid: OccupancyGrid) -> float:
    idx = truth.link(grid).explorable_flat
    if idx.size == 0:
        return 0.0
    return _free_count(grid.data.ravel(), idx) / idx.size


@numba.njit(cache=True)
def _free_count(flat: np.ndarray, idx: np.ndarray) -> int:  # pragma: no cover - compiled
    """How many of the map cells `idx` (−1: off the map, never free) are free. Compiled: the
    Gymnasium environment's reward needs coverage every tick."""
    n = 0
    for i in idx:
        if i >= 0 and flat[i] == FREE:
            n += 1
    return n


def map_measures(truth: GroundTruth, grid: OccupancyGrid) -> MapMeasures:
    link = truth.link(grid)
    data = grid.data
    n_occ = int(np.count_nonzero(data == OCCUPIED))
    n_free = int(np.count_nonzero(data == FREE))
    roi = data[link.roi]  # cells outside the ROI are far beyond the walls: wrong if known
    occ_roi, free_roi = roi == OCCUPIED, roi == FREE
    precision = float(np.count_nonzero(occ_roi & link.near_obstacle)) / n_occ if n_occ else 1.0
    nb = link.surface_nbrs
    hit = np.where(nb >= 0, data.ravel()[np.maximum(nb, 0)] == OCCUPIED, False).any(axis=1)
    recall = float(hit.mean()) if hit.size else 1.0
    ff = (
        int(np.count_nonzero(free_roi & link.deep_inside))
        + n_free
        - int(np.count_nonzero(free_roi))
    )
    return MapMeasures(
        coverage=coverage(truth, grid),
        wall_recall=recall,
        wall_precision=precision,
        false_free=ff / n_free if n_free else 0.0,
        false_free_cells=ff,
    )
