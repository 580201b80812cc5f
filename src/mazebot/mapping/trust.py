"""Does the scan agree with the map at the estimated pose? The brain's check for a lost pose.

Two kinds of contradiction, judged on every `trust_beam_stride`-th valid beam:

- *on free*: the return's end point lies on a mapped free cell with no occupied cell within
  `trust_tolerance_m` — a wall where the map is sure there is none, as after a kidnap. Returns
  ending on unknown cells say nothing here.
- *through a wall*: the beam's ray crosses a mapped wall more than `trust_through_margin_m`
  before its end — the sensor sees on where the map has a wall — and so do the two rays
  parallel to it `trust_tolerance_m` either side (not a wall's end, nor one the ray grazes:
  fault-free maps are fat there, and one ray alone saw "through" walls all the time). This one needs no mapped end
  point, so it also speaks when the robot was put down facing space the map has not seen (the
  returns end on unknown cells) but its rays start across the mapped part.

Two verdicts on two strengths of evidence:

- *doubt* (cheap, reversible: the governor holds the robot to a creep, `mazebot.safety_faults`):
  a scan with ≥ `trust_doubt_returns` contradicting returns of either kind making up
  ≥ `trust_doubt_frac` of its judged returns. It lasts `trust_doubt_hold_s` after the last such
  scan and ends only so: a kidnap along a corridor gives scans that mostly fit the map (walls
  alike 0.5 m further on) between the doubtful ones, so "a scan agreed" is no evidence.
- *lost* at once when the brain saw the robot moved without its odometry (`mark_moved`: a scan
  that does not continue the last one, `mazebot.mapping.scan_jump`).
- *suspect* → *lost* (expensive: re-localise or a new map, `mazebot.brain`): on the stronger
  evidence — a scan with at least `trust_min_returns` returns on mapped cells and an *on free*
  share ≥ `trust_suspect_frac`, or mixed evidence: an *on free* share ≥
  `trust_suspect_mixed_on_free` with returns *through a wall* ≥ `trust_suspect_mixed_frac` of
  the judged ones (a kidnap to a place whose view half fits the map: random maze 2's second
  kidnap gave 10–20 % on free and 20–25 % through walls for 6 s; fault-free runs stay under 5 %
  through walls over 2 s, 10 % in a scan; on free space alone, 28 % at a right pose was seen
  in random maze 17, so the lower on-free bar needs the walls seen through), makes the pose
  *suspect*; suspect for `trust_lost_s` of robot time: *lost*. The first scan under half both
  thresholds clears it. Walls seen through alone never make it suspect (fault-free maps are
  fat at wall ends).

Pure: time arrives with each call.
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
    state: str  # "ok" | "doubt" | "suspect" | "lost"
    contradicting_frac: float | None  # on-free share of the last scan judged for suspicion
    reason: str = ""
    doubt_frac: float | None = None  # either-kind share of the last scan judged for doubt


@dataclass(frozen=True, slots=True)
class ScanVerdict:
    """One scan against the map: returns judged and contradicting, of each kind."""

    on_free: int  # returns ending on mapped free space away from walls
    judged: int  # returns ending on a mapped (known) cell
    through: int  # returns whose ray crossed a mapped wall well before their end
    judged_any: int  # returns ending on a mapped cell or seen through a wall

    @property
    def on_free_share(self) -> float:
        return self.on_free / self.judged if self.judged else 0.0

    @property
    def contradicting(self) -> int:
        """Returns contradicting the map in either way (a beam counts once)."""
        return self.on_free + self.through

    @property
    def through_share(self) -> float:
        return self.through / self.judged_any if self.judged_any else 0.0

    @property
    def doubt_share(self) -> float:
        return self.contradicting / self.judged_any if self.judged_any else 0.0


def judge_scan(
    scan: LaserScan, pose: Pose2D, mount_x_m: float, grid: OccupancyGrid, c: RecoveryConfig
) -> ScanVerdict:
    """The scan at `pose` against the map."""
    k = max(int(math.ceil(c.trust_tolerance_m / grid.resolution_m)), 0)
    return ScanVerdict(
        *_contradicting(
            np.asarray(scan.ranges, dtype=np.float64), scan.angle_min, scan.angle_increment,
            scan.range_min, scan.range_max, c.trust_beam_stride, pose.x_m, pose.y_m,
            pose.yaw_rad, mount_x_m, grid.data, grid.origin_x_m, grid.origin_y_m,
            grid.resolution_m, k, c.trust_through_margin_m,
        )
    )  # fmt: skip


def contradicting_share(
    scan: LaserScan, pose: Pose2D, mount_x_m: float, grid: OccupancyGrid, c: RecoveryConfig
) -> tuple[float, int]:
    """(share of returns on mapped cells that end on free space away from walls, number of
    returns on mapped cells)."""
    v = judge_scan(scan, pose, mount_x_m, grid, c)
    return v.on_free_share, v.judged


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
    through_margin_m,
):  # pragma: no cover - compiled
    """(on free, judged, through, judged either way) over every `stride`-th valid beam. On
    free: the end cell is free with no cell ≥ OCCUPIED/2 within ±k cells (indices clamped to
    the grid's edge). Through: a cell ≥ OCCUPIED/2 on the ray (sampled every half cell) more
    than `through_margin_m` before the end, and on both its parallels k cells either side."""
    h, w = data.shape
    cy, sy = math.cos(yaw_rad), math.sin(yaw_rad)
    ox, oy = x_m + cy * mount_x_m, y_m + sy * mount_x_m
    step = 0.5 * resolution_m
    on_free, judged, through, judged_any = 0, 0, 0, 0
    for i in range(0, ranges.shape[0], stride):
        r = ranges[i]
        if not (math.isfinite(r) and range_min <= r <= range_max):
            continue
        a = angle_min + angle_increment * i
        dx, dy = cy * math.cos(a) - sy * math.sin(a), sy * math.cos(a) + cy * math.sin(a)
        col = math.floor((ox + r * dx - origin_x_m) / resolution_m)
        row = math.floor((oy + r * dy - origin_y_m) / resolution_m)
        known = 0 <= row < h and 0 <= col < w and data[row, col] != UNKNOWN
        bad = False
        if known:
            judged += 1
            if data[row, col] == FREE:
                near_wall = False
                for dr in range(-k, k + 1):
                    rr = min(max(row + dr, 0), h - 1)
                    for dc in range(-k, k + 1):
                        if data[rr, min(max(col + dc, 0), w - 1)] >= OCCUPIED // 2:
                            near_wall = True
                if not near_wall:
                    on_free += 1
                    bad = True
        seen_through = False
        if not bad and r > through_margin_m:
            # the ray and its two parallels `tol` either side must all cross a wall: a wall's
            # end, or one the ray grazes, is crossed by one of them at most
            tol = k * resolution_m
            seen_through = True
            for side in (0.0, -tol, tol):
                if not crosses_wall(
                    ox - side * dy, oy + side * dx, dx, dy, r - through_margin_m, step,
                    data, origin_x_m, origin_y_m, resolution_m,
                ):  # fmt: skip
                    seen_through = False
                    break
        if seen_through:
            through += 1
        if known or seen_through:
            judged_any += 1
    return on_free, judged, through, judged_any


@numba.njit(cache=True)
def crosses_wall(
    x0, y0, dx, dy, length, step, data, origin_x_m, origin_y_m, resolution_m
):  # pragma: no cover - compiled
    """Does the segment from (x0, y0) along (dx, dy) for `length` m, sampled every `step`, meet a
    cell ≥ OCCUPIED/2? (It stops at the grid's edge.)"""
    h, w = data.shape
    for j in range(int(length / step)):
        d = (j + 0.5) * step
        c = math.floor((x0 + d * dx - origin_x_m) / resolution_m)
        r = math.floor((y0 + d * dy - origin_y_m) / resolution_m)
        if not (0 <= r < h and 0 <= c < w):
            return False
        if data[r, c] >= OCCUPIED // 2:
            return True
    return False


def _suspicious(v: ScanVerdict, c: RecoveryConfig, scale: float) -> bool:
    """Is the scan evidence for *suspect* at `scale` × the thresholds (0.5: not yet cleared)?
    Returns on mapped free space alone, or fewer of them with returns seen through walls."""
    on_free = v.on_free_share
    if on_free >= scale * c.trust_suspect_frac:
        return True
    return (
        on_free >= scale * c.trust_suspect_mixed_on_free
        and v.through_share >= scale * c.trust_suspect_mixed_frac
    )


class MapTrust:
    def __init__(self, config: RecoveryConfig, mount_x_m: float) -> None:
        self.config = config
        self.mount_x_m = mount_x_m
        self.reset()

    def reset(self) -> None:
        self._moved = ""  # why the pose is lost at once (`moved`), until the next reset
        self._suspect_since: float | None = None
        self._doubt_until = -math.inf
        self._doubt_reason = ""
        self.report = TrustReport("ok", None)

    @property
    def moved(self) -> bool:
        """Marked moved (`mark_moved`) since the last reset."""
        return bool(self._moved)

    def mark_moved(self, reason: str) -> None:
        """The robot was moved as its odometry did not see (`mapping.scan_jump`): the pose is
        lost now, whatever the map says, until `reset`."""
        self._moved = reason
        self.report = TrustReport("lost", self.report.contradicting_frac, reason)

    def update(
        self, t_s: float, scan: LaserScan | None, pose: Pose2D, grid: OccupancyGrid
    ) -> TrustReport:
        """Judge a new scan (None: keep the last verdict, ageing the suspicion and the doubt)."""
        c = self.config
        if self._moved:
            return self.report
        frac, dfrac = self.report.contradicting_frac, self.report.doubt_frac
        if scan is not None:
            v = judge_scan(scan, pose, self.mount_x_m, grid, c)
            if v.judged >= c.trust_min_returns:
                frac = v.on_free_share
                if _suspicious(v, c, 1.0):
                    if self._suspect_since is None:
                        self._suspect_since = t_s
                elif not _suspicious(v, c, 0.5):
                    self._suspect_since = None
            if v.judged_any:
                dfrac = v.doubt_share
            self._judge_doubt(t_s, v)
        if self._suspect_since is not None:
            age = t_s - self._suspect_since
            pct = f"{100 * (frac or 0.0):.0f} % of the returns fall on mapped free space"
            if dfrac is not None and dfrac > (frac or 0.0):
                pct += f" ({100 * dfrac:.0f} % with those seen through walls)"
            if age >= c.trust_lost_s - 1e-9:
                reason = f"{pct} for {age:.1f} s: the map is lost"
                self.report = TrustReport("lost", frac, reason, dfrac)
            else:
                reason = f"{pct}: the pose may be wrong"
                self.report = TrustReport("suspect", frac, reason, dfrac)
        elif t_s < self._doubt_until - 1e-9:
            self.report = TrustReport("doubt", frac, self._doubt_reason, dfrac)
        else:
            self.report = TrustReport("ok", frac, "", dfrac)
        return self.report

    def _judge_doubt(self, t_s: float, v: ScanVerdict) -> None:
        c = self.config
        if v.contradicting >= c.trust_doubt_returns and v.doubt_share >= c.trust_doubt_frac:
            self._doubt_until = t_s + c.trust_doubt_hold_s
            self._doubt_reason = (
                f"{v.on_free} returns on mapped free space, {v.through} through mapped walls "
                f"({100 * v.doubt_share:.0f} % of {v.judged_any}): the pose may be wrong"
            )
