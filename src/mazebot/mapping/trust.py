"""Does the scan agree with the map at the estimated pose? The brain's check for a lost pose.

A return (every `trust_beam_stride`-th valid beam) contradicts the map when its end point lies
on a mapped free cell with no occupied cell within `trust_tolerance_m` — a wall where the map
is sure there is none, as after a kidnap. Returns on unknown cells say nothing. A scan with at
least `trust_min_returns` judged returns and a contradicting share ≥ `trust_suspect_frac`
makes the pose *suspect*; suspect for `trust_lost_s` of robot time: *lost*. The first scan
under half that share clears the suspicion. Pure: time arrives with each call.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numba
import numpy as np

from mazebot.mapping.grid import FREE, OCCUPIED, UNKNOWN, OccupancyGrid
from mazebot.msgs import LaserScan, Pose2D
from mazebot.recovery_config import RecoveryConfig


@dataclass(frozen=True, slots=True)
class TrustReport:
    state: str  # "ok" | "suspect" | "lost"
    contradicting_frac: float | None  # of the last judged scan
    reason: str = ""


def contradicting_share(
    scan: LaserScan, pose: Pose2D, mount_x_m: float, grid: OccupancyGrid, c: RecoveryConfig
) -> tuple[float, int]:
    """(share of judged returns that contradict the map, number judged)."""
    k = max(int(math.ceil(c.trust_tolerance_m / grid.resolution_m)), 0)
    bad, judged = _contradicting(
        np.asarray(scan.ranges, dtype=np.float64), scan.angle_min, scan.angle_increment,
        scan.range_min, scan.range_max, c.trust_beam_stride, pose.x_m, pose.y_m, pose.yaw_rad,
        mount_x_m, grid.data, grid.origin_x_m, grid.origin_y_m, grid.resolution_m, k,
    )  # fmt: skip
    return (bad / judged if judged else 0.0), judged


@numba.njit(cache=True)
def _contradicting(
    ranges,
    angle_min,
    angle_increment,
    range_min,
    range_max,
    stride,
    x_m,
    y_m,
    yaw_rad,
    mount_x_m,
    data,
    origin_x_m,
    origin_y_m,
    resolution_m,
    k,
):  # pragma: no cover - compiled
    """(contradicting returns, judged returns): every `stride`-th valid beam whose end cell is
    known; it contradicts when that cell is free with no cell ≥ OCCUPIED/2 within ±k cells
    (indices clamped to the grid's edge)."""
    h, w = data.shape
    cy, sy = math.cos(yaw_rad), math.sin(yaw_rad)
    bad, judged = 0, 0
    for i in range(0, ranges.shape[0], stride):
        r = ranges[i]
        if not (math.isfinite(r) and range_min <= r <= range_max):
            continue
        a = angle_min + angle_increment * i
        lx, ly = mount_x_m + r * math.cos(a), r * math.sin(a)
        col = math.floor((x_m + cy * lx - sy * ly - origin_x_m) / resolution_m)
        row = math.floor((y_m + sy * lx + cy * ly - origin_y_m) / resolution_m)
        if not (0 <= row < h and 0 <= col < w) or data[row, col] == UNKNOWN:
            continue
        judged += 1
        if data[row, col] != FREE:
            continue
        near_wall = False
        for dr in range(-k, k + 1):
            rr = min(max(row + dr, 0), h - 1)
            for dc in range(-k, k + 1):
                if data[rr, min(max(col + dc, 0), w - 1)] >= OCCUPIED // 2:
                    near_wall = True
        if not near_wall:
            bad += 1
    return bad, judged


class MapTrust:
    def __init__(self, config: RecoveryConfig, mount_x_m: float) -> None:
        self.config = config
        self.mount_x_m = mount_x_m
        self.reset()

    def reset(self) -> None:
        self._suspect_since: float | None = None
        self.report = TrustReport("ok", None)

    def update(
        self, t_s: float, scan: LaserScan | None, pose: Pose2D, grid: OccupancyGrid
    ) -> TrustReport:
        """Judge a new scan (None: keep the last verdict, ageing the suspicion)."""
        c = self.config
        frac = self.report.contradicting_frac
        if scan is not None:
            share, n = contradicting_share(scan, pose, self.mount_x_m, grid, c)
            if n >= c.trust_min_returns:
                frac = share
                if share >= c.trust_suspect_frac:
                    if self._suspect_since is None:
                        self._suspect_since = t_s
                elif share < 0.5 * c.trust_suspect_frac:
                    self._suspect_since = None
        if self._suspect_since is None:
            self.report = TrustReport("ok", frac)
            return self.report
        age = t_s - self._suspect_since
        pct = f"{100 * (frac or 0.0):.0f} % of the returns fall on mapped free space"
        if age >= c.trust_lost_s - 1e-9:
            self.report = TrustReport("lost", frac, f"{pct} for {age:.1f} s: the map is lost")
        else:
            self.report = TrustReport("suspect", frac, f"{pct}: the pose may be wrong")
        return self.report
