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

import numpy as np

from mazebot.mapping.grid import FREE, OCCUPIED, OccupancyGrid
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
    r = np.asarray(scan.ranges, dtype=np.float64)[:: c.trust_beam_stride]
    a = scan.angles_rad[:: c.trust_beam_stride]
    ok = np.isfinite(r) & (r >= scan.range_min) & (r <= scan.range_max)
    r, a = r[ok], a[ok]
    cy, sy = math.cos(pose.yaw_rad), math.sin(pose.yaw_rad)
    lx, ly = mount_x_m + r * np.cos(a), r * np.sin(a)
    row, col = grid.world_to_cell(pose.x_m + cy * lx - sy * ly, pose.y_m + sy * lx + cy * ly)
    h, w = grid.data.shape
    inside = (row >= 0) & (row < h) & (col >= 0) & (col < w)
    row, col = row[inside], col[inside]
    known = grid.data[row, col] != -1
    row, col = row[known], col[known]
    if len(row) == 0:
        return 0.0, 0
    k = max(int(math.ceil(c.trust_tolerance_m / grid.resolution_m)), 0)
    d = np.arange(-k, k + 1)
    rr = np.clip(row[:, None, None] + d[None, :, None], 0, h - 1)
    cc = np.clip(col[:, None, None] + d[None, None, :], 0, w - 1)
    near_wall = np.any(grid.data[rr, cc] >= OCCUPIED // 2, axis=(1, 2))
    bad = (grid.data[row, col] == FREE) & ~near_wall
    return float(np.mean(bad)), int(len(row))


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
