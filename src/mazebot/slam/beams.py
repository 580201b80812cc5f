"""Turn a LaserScan into the beam arrays the kernels use (laser frame, metres).

Guarantees, per beam of range r (REP 117 conventions):
* finite r in [range_min, min(range_max, usable)) → a hit at r (mapped and matched);
* +inf, r ≥ range_max ("no return") or r beyond the usable range → free space up to
  min(usable, range_max), no hit (never matched);
* NaN → ignored, or "no return" when `nan_beams == "free"`; −inf and r < range_min → ignored.
Beams are subsampled evenly to at most `map_beams` for mapping and `match_beams` for matching.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mazebot.msgs import LaserScan
from mazebot.slam.config import FilterConfig


@dataclass(frozen=True, slots=True, eq=False)
class Beams:
    map_x: np.ndarray  # endpoints of the beams folded into the map, laser frame, m
    map_y: np.ndarray
    map_hit: np.ndarray  # bool: the beam ends on a hit
    match_x: np.ndarray  # endpoints of the (hit) beams used for matching, m
    match_y: np.ndarray
    free_x: np.ndarray  # a point one cell back along each matching beam, m
    free_y: np.ndarray

    @property
    def n_hits(self) -> int:
        return int(self.map_hit.sum())


def _even(idx: np.ndarray, most: int) -> np.ndarray:
    if len(idx) <= most:
        return idx
    return idx[np.linspace(0, len(idx) - 1, most).round().astype(np.int64)]


def prepare(scan: LaserScan, cfg: FilterConfig) -> Beams:
    r = np.asarray(scan.ranges, dtype=np.float64)
    ang = scan.angle_min + scan.angle_increment * np.arange(len(r))
    reach = min(cfg.usable_range_m, scan.range_max) if scan.range_max > 0 else cfg.usable_range_m
    with np.errstate(invalid="ignore"):
        hit = np.isfinite(r) & (r >= scan.range_min) & (r < scan.range_max) & (r < reach)
        noret = (r == np.inf) | (np.isfinite(r) & (r >= min(reach, scan.range_max)))
    if cfg.nan_beams == "free":
        noret |= np.isnan(r)
    use = np.flatnonzero(hit | noret)
    use = _even(use, cfg.map_beams)
    rr = np.where(hit[use], r[use], reach)
    c, s = np.cos(ang[use]), np.sin(ang[use])
    m = np.flatnonzero(hit)
    m = _even(m, cfg.match_beams)
    cm, sm = np.cos(ang[m]), np.sin(ang[m])
    back = r[m] - cfg.resolution_m * 1.4142
    return Beams(rr * c, rr * s, hit[use].copy(), r[m] * cm, r[m] * sm, back * cm, back * sm)
