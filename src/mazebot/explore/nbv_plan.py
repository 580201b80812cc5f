"""Next-best-view planning on an occupancy grid: a pure function of the map, the pose and the
remembered bump points.

`plan_views` crops the grid to the known region, then

1. builds a clearance field (distance from every cell centre to the nearest occupied cell or
   bump point) and a second one to the nearest unknown cell;
2. turns it into a travel-time costmap: cells closer than `lethal_m` are impassable, cells
   closer than `tight_m` are squeezes (passable at `tight_cost` times the cost: a narrow gap
   is taken when it is the only way in); a cell is
   *fast* (the contest's top speed is allowed there: the robot's edge is more than the rule's
   0.25 m plus a margin from everything, known or unknown) or *slow* (the near-obstacle speed);
   cells under `comfort_m` cost extra, so routes keep to the middle of passages;
3. runs Dijkstra from the robot's cell (seconds of travel; `mazebot.explore.dijkstra`);
4. scores viewpoints — every reachable cell of a lattice of `view_step_m`, plus the reachable
   frontier cells — by the unknown cells each would see (rays through free and unknown cells,
   stopped by occupied ones, by unknown cells touching them and between two blocking cells
   that touch only at a corner, within `view_range_m`, none nearer than the sensor's minimum
   range; unknown cells within 0.10 m of an obstacle, which coverage does not count either,
   let rays through but add nothing; the compiled rays are `mazebot.explore.nbv_rays`),
   discounted by the time to get there and look: utility = gain · exp(−decay · time) (as
   receding-horizon next-best-view planners weigh it), so nearby views are taken first and
   the robot does not leave small pockets behind to come back for.

The result answers paths, clearances and per-direction gains on demand. No I/O, no clock.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from mazebot.explore.config import NbvConfig
from mazebot.explore.dijkstra import dijkstra
from mazebot.explore.nbv_rays import ray_cast, view_gains
from mazebot.mapping.grid import FREE, OCCUPIED, UNKNOWN, OccupancyGrid
from mazebot.msgs import Pose2D

_EIGHT = np.ones((3, 3), dtype=bool)
S_FREE, S_OCC, S_UNK, S_UNK_NEAR = 0, 1, 2, 3
MARGIN_M = 0.10  # unknown nearer than this to an obstacle does not count as gain


@dataclass(frozen=True, slots=True)
class PlanParams:
    lethal_m: float  # centre-to-obstacle distance below which a cell is impassable
    tight_m: float  # below this a cell is a squeeze: passable, but only when there is no other way
    tight_cost: float  # cost factor of a squeeze cell
    fast_m: float  # centre clearance from known obstacles from which the top speed is allowed
    fast_unknown_m: float  # … and from unknown cells (what is unseen may hold a wall's face)
    comfort_m: float  # routes prefer at least this clearance
    comfort_penalty: float  # extra cost fraction at the lethal edge
    fast_mps: float
    slow_mps: float
    view_range_m: float
    min_range_m: float
    view_step_m: float
    rays: int
    look_s: float  # time a look at the goal is expected to take
    decay_per_s: float  # utility = gain · exp(−decay · (travel + look)): near views first
    blind_m: float  # unknown within this of the robot is passable (the sensor's blind ring)

    @staticmethod
    def of(c: NbvConfig, lethal_m: float, min_range_m: float) -> PlanParams:
        """The strategy's settings, its lethal distance and the sensor's minimum range."""
        return PlanParams(
            lethal_m=lethal_m, tight_m=c.tight_m, tight_cost=c.tight_cost, fast_m=c.fast_m,
            fast_unknown_m=c.fast_unknown_m, comfort_m=c.comfort_m,
            comfort_penalty=c.comfort_penalty, fast_mps=c.fast_mps, slow_mps=c.slow_mps,
            view_range_m=c.view_range_m, min_range_m=min_range_m, view_step_m=c.view_step_m,
            rays=c.rays, look_s=c.look_s, blind_m=c.blind_m, decay_per_s=c.decay_per_s,
        )  # fmt: skip


@dataclass(frozen=True, slots=True)
class View:
    x_m: float
    y_m: float
    gain: int  # unknown cells in sight
    travel_s: float
    score: float  # gain discounted by the time to get there and look


@dataclass(frozen=True, slots=True, eq=False)
class ViewPlan:
    views: tuple[View, ...]  # best first
    travel_s: np.ndarray  # per cropped cell (inf: unreachable)
    parent: np.ndarray
    state: np.ndarray  # cropped S_FREE / S_OCC / S_UNK / S_UNK_NEAR
    clearance_m: np.ndarray  # cropped, to occupied cells and bumps
    unknown_m: np.ndarray  # cropped, to unknown cells
    dud_bits: np.ndarray  # cropped int64: bit k set, rays in sector k count the cell nothing
    row0: int
    col0: int
    res_m: float
    origin_x_m: float
    origin_y_m: float
    unknown_slack_m: float = 0.0  # fast_m − fast_unknown_m: unknown may be this much nearer
    cost: np.ndarray | None = None  # cropped travel cost per cell, s (inf: impassable)
    cand: np.ndarray | None = None  # every candidate viewpoint's cropped cell (n, 2)
    cand_gain: np.ndarray | None = None
    cand_score: np.ndarray | None = None  # penalised areas' a tenth
    cand_penalised: np.ndarray | None = None

    def _rc(self, x_m: float, y_m: float) -> tuple[int, int] | None:
        r = int((y_m - self.origin_y_m) // self.res_m) - self.row0
        c = int((x_m - self.origin_x_m) // self.res_m) - self.col0
        h, w = self.state.shape
        return (r, c) if (0 <= r < h and 0 <= c < w) else None

    def path_to(self, x_m: float, y_m: float) -> list[tuple[float, float]]:
        """Cell centres from the robot to the point (empty if unreachable)."""
        rc = self._rc(x_m, y_m)
        if rc is None or not np.isfinite(self.travel_s[rc]):
            return []
        w = self.state.shape[1]
        out, i = [], rc[0] * w + rc[1]
        while i >= 0:
            out.append(self.cell_xy(i // w, i % w))
            i = int(self.parent[i])
        return out[::-1]

    def cell_xy(self, r: int, c: int) -> tuple[float, float]:
        return (
            self.origin_x_m + (self.col0 + c + 0.5) * self.res_m,
            self.origin_y_m + (self.row0 + r + 0.5) * self.res_m,
        )

    def clearance_at(self, x_m: float, y_m: float) -> float:
        """Centre distance to the nearest known obstacle, or to the nearest unknown cell plus the
        slack unknown is allowed (0 off the crop): compared with fast_m for the top speed."""
        rc = self._rc(x_m, y_m)
        if rc is None:
            return 0.0
        return float(min(self.clearance_m[rc], self.unknown_m[rc] + self.unknown_slack_m))

    def obstacle_clearance_at(self, x_m: float, y_m: float) -> float:
        rc = self._rc(x_m, y_m)
        return 0.0 if rc is None else float(self.clearance_m[rc])

    def view_at(self, x_m: float, y_m: float, p: PlanParams) -> View | None:
        """The view from one point scored as `plan_views` scores its candidates (no penalty);
        None where it is off the crop or unreachable."""
        rc = self._rc(x_m, y_m)
        if rc is None or not np.isfinite(self.travel_s[rc]):
            return None
        gain = int(self.ray_gains(Pose2D(x_m, y_m, 0.0), p).sum())
        t = float(self.travel_s[rc])
        return View(x_m, y_m, gain, t, gain * math.exp(-p.decay_per_s * (t + p.look_s)))

    def rays_from(self, pose: Pose2D, p: PlanParams) -> tuple[np.ndarray, np.ndarray]:
        """One cast from a pose: the unknown cells in sight along each of `p.rays` directions
        (world angles k·2π/rays), and the world centres (n, 2) of those cells (each once)."""
        rc = self._rc(pose.x_m, pose.y_m)
        if rc is None:
            return np.zeros(p.rays), np.zeros((0, 2))
        gains, seen = ray_cast(
            self.state, self.dud_bits, rc[0], rc[1], p.rays, *ray_steps(p, self.res_m)
        )
        rr, cc = np.nonzero(seen)
        return gains, np.column_stack([
            self.origin_x_m + (self.col0 + cc + 0.5) * self.res_m,
            self.origin_y_m + (self.row0 + rr + 0.5) * self.res_m,
        ])  # fmt: skip

    def gain_cells(self, pose: Pose2D, p: PlanParams) -> np.ndarray:
        """World centres (n, 2) of the unknown cells counted as gain from a pose."""
        return self.rays_from(pose, p)[1]

    def ray_gains(self, pose: Pose2D, p: PlanParams) -> np.ndarray:
        """Unknown cells in sight along each of `p.rays` directions from a pose (world angles
        k·2π/rays)."""
        return self.rays_from(pose, p)[0]


def ray_steps(p: PlanParams, res_m: float) -> tuple[int, int, float]:
    """The gain rays' (steps to the view range, steps inside the minimum range, step in
    cells): half a cell per step."""
    step = 0.5 * res_m
    return int(p.view_range_m / step), int(p.min_range_m / step), step / res_m


def _crop(grid: OccupancyGrid, rr: int, rc: int, margin: int) -> tuple[int, int, int, int]:
    known = grid.data != UNKNOWN
    rows = np.flatnonzero(known.any(axis=1))
    cols = np.flatnonzero(known.any(axis=0))
    if len(rows) == 0:
        rows, cols = np.array([rr]), np.array([rc])
    r0 = max(0, min(int(rows[0]), rr) - margin)
    r1 = min(grid.height, max(int(rows[-1]), rr) + margin + 1)
    c0 = max(0, min(int(cols[0]), rc) - margin)
    c1 = min(grid.width, max(int(cols[-1]), rc) + margin + 1)
    return r0, r1, c0, c1


def plan_views(
    grid: OccupancyGrid,
    pose: Pose2D,
    p: PlanParams,
    bumps: tuple[tuple[float, float], ...] = (),
    penalised: tuple[tuple[float, float, float], ...] = (),
    dud: np.ndarray | None = None,
    unseen: np.ndarray | None = None,
    unseen_m: float | None = None,
) -> ViewPlan:
    """See the module docstring. `penalised`: (x, y, radius) areas whose views score a tenth
    (goals that failed recently: tried again later, from elsewhere, never dropped for good).
    `dud`: (x, y, sector bits) rows (n, 3) of unknown cells that looks promised and did not
    reveal (`LookLedger.dud`): rays pass them; rays whose direction lies in one of the cell's
    sectors do not count it. `unseen`: world centres (n, 2) of unknown cells
    that no beam crossed lately (`ArcGuard.unseen_near`): no route comes nearer to them than
    `unseen_m` (centre to centre; the arc guard's `unseen_keep_m`, default `lethal_m`), in the
    blind ring too (what the sensor never had in view may hold a wall's face) — or, where the
    robot already stands nearer, nearer than it stands (never below `lethal_m`), so the way
    out is a route."""
    res = grid.resolution_m
    rr, rc = (int(v) for v in grid.world_to_cell(np.array(pose.x_m), np.array(pose.y_m)))
    margin = int(math.ceil(p.fast_m / res)) + 2
    r0, r1, c0, c1 = _crop(grid, rr, rc, margin)
    data = grid.data[r0:r1, c0:c1]
    occ = data == OCCUPIED
    for bx, by in bumps:
        br = int((by - grid.origin_y_m) // res) - r0
        bc = int((bx - grid.origin_x_m) // res) - c0
        if 0 <= br < occ.shape[0] and 0 <= bc < occ.shape[1]:
            occ[br, bc] = True
    unknown = data == UNKNOWN
    big = np.full(data.shape, 1e3)
    clearance = ndimage.distance_transform_edt(~occ) * res if occ.any() else big
    unk_m = ndimage.distance_transform_edt(~unknown) * res if unknown.any() else big
    ys = (np.arange(r0, r1) + 0.5) * res + grid.origin_y_m
    xs = (np.arange(c0, c1) + 0.5) * res + grid.origin_x_m
    d_robot = np.hypot(xs[None, :] - pose.x_m, ys[:, None] - pose.y_m)
    passable = (clearance >= p.lethal_m) & ((data == FREE) | (unknown & (d_robot < p.blind_m)))
    if unseen is not None and len(unseen):
        # never-seen cells keep the lethal distance, as occupied ones do
        ur = np.floor((unseen[:, 1] - grid.origin_y_m) / res).astype(np.int64) - r0
        uc = np.floor((unseen[:, 0] - grid.origin_x_m) / res).astype(np.int64) - c0
        ok = (ur >= 0) & (ur < data.shape[0]) & (uc >= 0) & (uc < data.shape[1])
        hidden = np.zeros(data.shape, dtype=bool)
        hidden[ur[ok], uc[ok]] = True
        to_hidden = ndimage.distance_transform_edt(~hidden) * res
        keep = p.lethal_m if unseen_m is None else max(unseen_m, p.lethal_m)
        sr0, sc0 = rr - r0, rc - c0
        if 0 <= sr0 < data.shape[0] and 0 <= sc0 < data.shape[1]:
            keep = min(keep, max(float(to_hidden[sr0, sc0]), p.lethal_m))
        passable &= to_hidden >= keep
    fast = (clearance >= p.fast_m) & (unk_m >= p.fast_unknown_m)
    per_m = np.where(fast, 1.0 / p.fast_mps, 1.0 / p.slow_mps)
    squeeze = np.clip((p.comfort_m - clearance) / max(p.comfort_m - p.lethal_m, 1e-6), 0.0, 1.0)
    factor = (1.0 + p.comfort_penalty * squeeze) * np.where(
        clearance < p.tight_m, p.tight_cost, 1.0
    )
    cost = np.where(passable, res * per_m * factor, np.inf)
    sr, sc = rr - r0, rc - c0
    h, w = data.shape
    # rays for the gain stop at occupied cells and at unknown cells touching them: a one-cell
    # hole in a wall's skin does not open the inside of a box or the space beyond the arena
    skin = unknown & ndimage.binary_dilation(occ, _EIGHT)
    state = np.where(occ | skin, S_OCC, np.where(unknown, S_UNK, S_FREE)).astype(np.int8)
    # unknown cells this near a wall are not worth a trip (coverage does not count them
    # either): rays pass them, the gain does not count them
    state[(state == S_UNK) & (clearance < MARGIN_M)] = S_UNK_NEAR
    dud_bits = np.zeros(state.shape, dtype=np.int64)
    if dud is not None and len(dud):
        dr = np.floor((dud[:, 1] - grid.origin_y_m) / res).astype(np.int64) - r0
        dc = np.floor((dud[:, 0] - grid.origin_x_m) / res).astype(np.int64) - c0
        ok = (dr >= 0) & (dr < state.shape[0]) & (dc >= 0) & (dc < state.shape[1])
        dud_bits[dr[ok], dc[ok]] = dud[ok, 2].astype(np.int64)
    if not (0 <= sr < h and 0 <= sc < w):
        inf = np.full(data.shape, np.inf)
        return ViewPlan((), inf, np.full(data.size, -1), state, clearance, unk_m, dud_bits, r0, c0, res,
                        grid.origin_x_m, grid.origin_y_m)  # fmt: skip
    # the robot stands where it is: its own disc is passable at the slow cost (a way out)
    own = (d_robot < 0.1) & ~occ
    cost = np.where(own & ~np.isfinite(cost), res / p.slow_mps, cost)
    travel, parent = dijkstra(cost, sr, sc)
    # candidate viewpoints: a lattice of reachable free cells plus the reachable frontier cells
    k = max(1, int(round(p.view_step_m / res)))
    lattice = np.zeros(data.shape, dtype=bool)
    lattice[(r0 % k) :: k, (c0 % k) :: k] = True
    near_unknown = ndimage.binary_dilation(unknown, _EIGHT)
    frontier = (data == FREE) & near_unknown
    reach = np.isfinite(travel) & (data == FREE)
    cand = np.argwhere(reach & (lattice | frontier))
    views: list[View] = []
    gains = score = np.zeros(len(cand))
    pen = np.zeros(len(cand), dtype=bool)
    # C order always (argwhere's is F, one candidate's is both): one compiled signature
    cells = np.ascontiguousarray(cand, dtype=np.int64)
    if len(cand):
        n_steps, min_steps, step = ray_steps(p, res)
        gains = view_gains(state, dud_bits, cells, p.rays, n_steps, min_steps, step)
        t = travel[cand[:, 0], cand[:, 1]]
        score = gains * np.exp(-p.decay_per_s * (t + p.look_s))
        cx = xs[cand[:, 1]]
        cy = ys[cand[:, 0]]
        for px, py, pr in penalised:
            pen |= np.hypot(cx - px, cy - py) < pr
        score = np.where(pen, 0.1 * score, score)
        order = np.argsort(-score)[:40]
        views = [
            View(float(cx[i]), float(cy[i]), int(gains[i]), float(t[i]), float(score[i]))
            for i in order
            if gains[i] > 0
        ]
    return ViewPlan(tuple(views), travel, parent, state, clearance, unk_m, dud_bits, r0, c0, res,
                    grid.origin_x_m, grid.origin_y_m, p.fast_m - p.fast_unknown_m, cost, cells,
                    gains, score, pen)  # fmt: skip
