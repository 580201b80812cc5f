"""Re-localisation in the existing map, tried before the brain gives a lost map up.

When the map-trust check (`mazebot.mapping.trust`) declares the pose lost — a kidnap, an
odometry fault the repair could not hide — the brain turns the robot in place
(`recovery.reloc_turn_deg` at `reloc_turn_radps`) and hands every scan of that turn to a
`Relocaliser`, with the odometry, which stays good *relative* to itself. The returns of all
the scans, in the frame of the odometry pose at the start of the turn (the anchor) and thinned
to one per 0.05 m cell, are searched for globally against the frozen map: every translation
within `reloc_window_m` of the pose the map was lost at and every heading, scored by the mean
value of a likelihood field of the map's walls (`mazebot.slam.correlative`) under the points.

A coarse exhaustive pass (0.1 m blocks, bounded from above by the field's 2 × 2 maximum, 2°)
finds the three best distinct peaks (greedy: the best, then the best farther than 0.3 m or 15°
from those taken); each is refined by branch and bound within its block (one cell, 0.5°) and
scored as its mean field value less the share of its points that land on mapped free space
away from walls (a return there contradicts the pose: a square room turned by 90° fits its
walls, not its free space); the best is polished to sub-cell precision. The pose is accepted only when it is strong and unambiguous:

- its score is at least `reloc_min_score`,
- the best peak farther than 0.3 m or 15° from it scores under `reloc_max_ambiguity` of it,
- at most `reloc_max_contradicting` of the points land on mapped free space away from walls.

Otherwise the result says why not, and the brain starts a new map as before.

Moved again during the turn (a second kidnap: the brain's scan-to-scan check fires; an
odometry jump only with that check off, as the repair keeps the odometry connected), the scans gathered so far were taken at two places that the
odometry does not connect, so `restart` throws them away and begins the turn again where the
robot now is, the search window still centred on where the map was lost (carried on by the
odometry); after `recovery.reloc_max_restarts` restarts of one turn the next move ends it as a
failed attempt. Pure: no clock, no randomness, no I/O.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numba
import numpy as np

from mazebot.mapping.grid import FREE, OCCUPIED, OccupancyGrid
from mazebot.msgs import LaserScan, Pose2D, Twist, wrap_angle
from mazebot.recovery_config import RecoveryConfig
from mazebot.slam.correlative import likelihood_field, polish, precompute, search

BEAM_STRIDE = 8  # every 8th beam of each scan
THIN_M = 0.05  # one point per cell of this size
COARSE_YAW_RAD = math.radians(2.0)
DISTINCT_M = 0.3  # peaks closer than this and DISTINCT_RAD are the same peak
DISTINCT_RAD = math.radians(15.0)
PEAKS = 3
MIN_WALL_CELLS = 20
WALL_NEAR_M = 0.15  # a point this near a wall does not contradict the map


@dataclass(frozen=True, slots=True)
class RelocResult:
    accepted: bool
    pose: Pose2D  # the robot's pose now, in the map frame (the estimate it had when rejected)
    found: Pose2D  # the best pose of the search, moved to now (= pose when accepted)
    score: float  # mean field value under the points at the best pose less its contradicting
    runner_up: float  # the best distinct other peak's score
    contradicting: float  # share of the points on mapped free space at the best pose
    points: int
    turned_deg: float
    reason: str

    def as_dict(self) -> dict[str, Any]:
        return {
            "accepted": self.accepted,
            "pose": [round(self.pose.x_m, 3), round(self.pose.y_m, 3), round(self.pose.yaw_rad, 4)],
            "found": [
                round(self.found.x_m, 3),
                round(self.found.y_m, 3),
                round(self.found.yaw_rad, 4),
            ],
            "score": round(self.score, 3),
            "runner_up": round(self.runner_up, 3),
            "contradicting": round(self.contradicting, 3),
            "points": self.points,
            "turned_deg": round(self.turned_deg, 1),
            "reason": self.reason,
        }


class Relocaliser:
    def __init__(self, config: RecoveryConfig, mount_x_m: float) -> None:
        self.config = config
        self.mount = Pose2D(mount_x_m, 0.0, 0.0)
        self.active = False
        self.started_s = 0.0
        self._anchor = Pose2D()
        self._lost_at = Pose2D()
        self._grid: OccupancyGrid | None = None
        self._xs: list[np.ndarray] = []
        self._ys: list[np.ndarray] = []
        self._turned = 0.0
        self._last_yaw: float | None = None
        self.lost_s = 0.0  # when this attempt began (its first turn)
        self.restarts: list[dict[str, Any]] = []  # {"t_s", "reason"} per restarted turn
        self._exhausted = ""  # why the attempt ends without a search (moved too often)

    def start(self, t_s: float, odom_pose: Pose2D, estimate: Pose2D, grid: OccupancyGrid) -> None:
        """Begin gathering: `estimate` is the (doubted) map pose at odometry `odom_pose`."""
        self.active, self.started_s, self.lost_s = True, t_s, t_s
        self._anchor, self._lost_at, self._grid = odom_pose, estimate, grid
        self._xs, self._ys = [], []
        self._turned, self._last_yaw = 0.0, None
        self.restarts, self._exhausted = [], ""

    def restart(self, t_s: float, odom_pose: Pose2D, reason: str) -> None:
        """Moved during the turn (`reason`): forget its scans and turn again from `odom_pose`,
        the window's centre carried there by the odometry. Past `reloc_max_restarts` the
        attempt is over instead: `gathered` says so and `solve` rejects it."""
        self.restarts.append({"t_s": round(t_s, 3), "reason": reason})
        if len(self.restarts) > self.config.reloc_max_restarts:
            n = self.config.reloc_max_restarts
            self._exhausted = f"moved during the turn after {n} restart(s) of it (last: {reason})"
            return
        self._lost_at = self._lost_at.compose(odom_pose.relative_to(self._anchor))
        self._anchor, self.started_s = odom_pose, t_s
        self._xs, self._ys = [], []
        self._turned, self._last_yaw = 0.0, None

    @property
    def turned_rad(self) -> float:
        return self._turned

    def gathered(self, t_s: float) -> bool:
        """The turn is complete, or it has taken twice as long as it should (blocked), or it
        was restarted too often."""
        c = self.config
        goal = math.radians(c.reloc_turn_deg)
        late = t_s - self.started_s >= 2.0 * goal / c.reloc_turn_radps + 2.0
        return self._turned >= goal or late or bool(self._exhausted)

    def command(self) -> Twist:
        return Twist(0.0, self.config.reloc_turn_radps)

    def add(self, scan: LaserScan, odom_pose: Pose2D) -> None:
        """One scan of the turn, at its odometry pose."""
        if self._last_yaw is not None:
            self._turned += abs(wrap_angle(odom_pose.yaw_rad - self._last_yaw))
        self._last_yaw = odom_pose.yaw_rad
        r = np.asarray(scan.ranges, dtype=np.float64)[::BEAM_STRIDE]
        a = np.asarray(scan.angles_rad, dtype=np.float64)[::BEAM_STRIDE]
        ok = np.isfinite(r) & (r >= scan.range_min) & (r < scan.range_max)
        if not ok.any():
            return
        p = odom_pose.relative_to(self._anchor).compose(self.mount)
        c, s = math.cos(p.yaw_rad), math.sin(p.yaw_rad)
        lx, ly = r[ok] * np.cos(a[ok]), r[ok] * np.sin(a[ok])
        self._xs.append(p.x_m + c * lx - s * ly)
        self._ys.append(p.y_m + s * lx + c * ly)

    def solve(self, odom_pose: Pose2D) -> RelocResult:
        """Search the map for the anchor pose; the result gives the pose at `odom_pose`."""
        self.active = False
        c, grid = self.config, self._grid
        moved = odom_pose.relative_to(self._anchor)
        qx, qy = _thin(self._xs, self._ys)
        turned = math.degrees(self._turned)

        def reject(reason: str, score=0.0, runner=0.0, contra=0.0, found=None) -> RelocResult:
            pose = self._lost_at.compose(moved)
            found = pose if found is None else found.compose(moved)
            return RelocResult(False, pose, found, score, runner, contra, len(qx), turned, reason)

        if grid is None:
            return reject("no map to re-localise in")
        if self._exhausted:
            return reject(self._exhausted)
        occupied = grid.data >= OCCUPIED // 2
        if int(occupied.sum()) < MIN_WALL_CELLS:
            return reject("the map holds too few walls")
        if len(qx) < c.reloc_min_points:
            return reject(f"{len(qx)} distinct returns (< {c.reloc_min_points})")
        res = grid.resolution_m
        field = likelihood_field(occupied, res, c.reloc_sigma_m)
        peaks = self._coarse_peaks(field, grid, qx, qy)
        if not peaks:
            return reject("no pose in the window puts a return near a wall")
        stack = precompute(field, 3)
        found = []  # (score, pose) of each peak refined within its coarse block
        for x, y, yaw in peaks:
            p, sc = search(
                stack, grid.origin_x_m, grid.origin_y_m, res, np.array([x, y, yaw]), qx, qy, 3,
                COARSE_YAW_RAD, math.radians(0.5), 0.0,
            )  # fmt: skip
            q = Pose2D(float(p[0]), float(p[1]), float(p[2]))
            found.append((float(sc) - _contradicting(grid, field, q, qx, qy, c.reloc_sigma_m), p))
        found.sort(key=lambda f: -f[0])
        score, top = found[0]
        p, _ = polish(
            field, grid.origin_x_m, grid.origin_y_m, res, top, qx, qy, 0.5 * res,
            math.radians(0.25), 3,
        )  # fmt: skip
        best = Pose2D(float(p[0]), float(p[1]), wrap_angle(float(p[2])))
        runner = max(
            (sc for sc, q in found[1:] if _distinct(Pose2D(*q), Pose2D(*top))), default=0.0
        )
        contra = _contradicting(grid, field, best, qx, qy, c.reloc_sigma_m)
        if score < c.reloc_min_score:
            why = f"best score {score:.2f} < {c.reloc_min_score}"
            return reject(why, score, runner, contra, best)
        if runner >= c.reloc_max_ambiguity * score:
            return reject(
                f"ambiguous: another pose scores {runner:.2f} against {score:.2f}",
                score, runner, contra, best,
            )  # fmt: skip
        if contra > c.reloc_max_contradicting:
            return reject(
                f"{100 * contra:.0f} % of the returns fall on mapped free space at the best pose",
                score, runner, contra, best,
            )  # fmt: skip
        now = best.compose(moved)
        return RelocResult(
            True, now, now, score, runner, contra, len(qx), turned,
            f"re-localised: score {score:.2f}, next {runner:.2f}, {len(qx)} points",
        )  # fmt: skip

    def _coarse_peaks(
        self, field: np.ndarray, grid: OccupancyGrid, qx: np.ndarray, qy: np.ndarray
    ) -> list[tuple[float, float, float]]:
        """The best `PEAKS` distinct (x, y, yaw) of the coarse pass, best first."""
        res = grid.resolution_m
        block = precompute(field, 2)[1]
        half = int(math.ceil(self.config.reloc_window_m / res / 2.0)) * 2
        yaws = self._lost_at.yaw_rad + np.arange(-math.pi, math.pi, COARSE_YAW_RAD)
        vol = bound_volume(
            block, grid.origin_x_m, grid.origin_y_m, res, self._lost_at.x_m, self._lost_at.y_m,
            qx, qy, half, 2, yaws,
        )  # fmt: skip
        offs = (np.arange(vol.shape[1]) * 2 - half + 0.5) * res  # block centres
        j, a, b = np.meshgrid(
            np.arange(vol.shape[0]), np.arange(vol.shape[1]), np.arange(vol.shape[2]),
            indexing="ij",
        )  # fmt: skip
        xs = self._lost_at.x_m + offs[a]
        ys = self._lost_at.y_m + offs[b]
        left = vol.copy()
        peaks: list[tuple[float, float, float]] = []
        for _ in range(PEAKS):  # greedy: the best left, then everything near it out
            k = np.unravel_index(int(np.argmax(left)), left.shape)
            if left[k] <= 0.0:
                break
            peak = (float(xs[k]), float(ys[k]), float(yaws[j[k]]))
            peaks.append(peak)
            near = np.hypot(xs - peak[0], ys - peak[1]) <= DISTINCT_M
            turn = np.abs(wrap_angle(yaws[j] - peak[2]))
            left[near & (turn <= DISTINCT_RAD)] = -1.0
        return peaks


def _distinct(p: Pose2D, q: Pose2D) -> bool:
    far = math.hypot(p.x_m - q.x_m, p.y_m - q.y_m) > DISTINCT_M
    return far or abs(wrap_angle(p.yaw_rad - q.yaw_rad)) > DISTINCT_RAD


def _thin(xs: list[np.ndarray], ys: list[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """The points, one per THIN_M cell (its first), as float64 arrays."""
    if not xs:
        return np.zeros(0), np.zeros(0)
    x, y = np.concatenate(xs), np.concatenate(ys)
    cells = np.stack([np.floor(x / THIN_M), np.floor(y / THIN_M)], axis=1)
    _, first = np.unique(cells, axis=0, return_index=True)
    first.sort()
    return x[first].copy(), y[first].copy()


def _contradicting(
    grid: OccupancyGrid, field: np.ndarray, pose: Pose2D, qx: np.ndarray, qy: np.ndarray,
    sigma_m: float,
) -> float:  # fmt: skip
    """Share of the points on mapped free cells with no wall within WALL_NEAR_M."""
    c, s = math.cos(pose.yaw_rad), math.sin(pose.yaw_rad)
    col = np.floor((pose.x_m + c * qx - s * qy - grid.origin_x_m) / grid.resolution_m)
    row = np.floor((pose.y_m + s * qx + c * qy - grid.origin_y_m) / grid.resolution_m)
    h, w = grid.data.shape
    inside = (row >= 0) & (row < h) & (col >= 0) & (col < w)
    r, k = row[inside].astype(np.int64), col[inside].astype(np.int64)
    near = 255.0 * math.exp(-0.5 * (WALL_NEAR_M / sigma_m) ** 2)
    bad = (grid.data[r, k] == FREE) & (field[r, k] < near)
    return float(bad.sum()) / max(1, len(qx))


@numba.njit(cache=True)
def bound_volume(
    block, origin_x, origin_y, res, cx, cy, qx, qy, half, step, yaws
):  # pragma: no cover - numba
    """Mean field bound for every (yaw, x block, y block): offsets −half … +half cells from
    (cx, cy) in `step`-cell blocks; `block` holds the field's maximum over each block."""
    h, w = block.shape
    n = qx.shape[0]
    nu = (2 * half) // step + 1
    out = np.zeros((yaws.shape[0], nu, nu))
    ix = np.empty(n, dtype=np.int64)
    iy = np.empty(n, dtype=np.int64)
    for j in range(yaws.shape[0]):
        c = math.cos(yaws[j])
        s = math.sin(yaws[j])
        for p in range(n):
            ix[p] = int(math.floor((cx + c * qx[p] - s * qy[p] - origin_x) / res)) - half
            iy[p] = int(math.floor((cy + s * qx[p] + c * qy[p] - origin_y) / res)) - half
        for a in range(nu):
            for b in range(nu):
                tot = 0
                for p in range(n):
                    x = ix[p] + a * step
                    y = iy[p] + b * step
                    if 0 <= x < w and 0 <= y < h:
                        tot += block[y, x]
                out[j, a, b] = tot / (255.0 * n)
    return out
