"""Scan matching of every particle against its own map (numba), gmapping-style.

A beam's endpoint is compared with the mean hit points of the occupied cells in the 3 × 3 cells
around it, skipping a cell whose neighbour one step back along the beam is occupied (the beam
would have passed through a wall: the far side of a wall never matches) and, with
`far_face_cos`, a cell whose hits came on average from beams pointing against this one (the mean
of their unit directions · this beam's < −far_face_cos): a thin wall's near face, mapped from
one corridor, does not pull a beam that ends on its far face, seen from the next corridor for
the first time, a wall's thickness off. With `d` the distance to the nearest such mean point:

* score      = Σ exp(−d² / 2σ_s²)               (what the hill climber maximises)
* likelihood = Σ −d² / 2σ_l²,  or `null_lik` for a beam without a match  (log, per beam)

With `point_to_line`, `d` is instead the distance to the line through the two nearest
mean points (a beam may slide along a wall, as in point-to-plane ICP).

`match_all` climbs from each particle's predicted pose in ±x, ±y, ±yaw steps, halving the steps
when no move improves, never leaving the particle's correction box. A climb that ends with a
poor score (below `rescue_score_frac` × beams: a fast turn, a gap in the scans) is repeated
from the best heading of a scan over the whole yaw box, and the better result kept. Then
(optionally) the new pose is drawn from the Gaussian fitted to the likelihood of a 3 × 3 × 3
lattice around the optimum times the motion prior (the improved proposal of Grisetti et al.
2007); the particle's log weight gains log Σ of that lattice. Particles are matched in
parallel threads (read-only maps; results do not depend on the thread count).

Arguments travel in named bundles, each built in one function: `TileMaps` (the pool's maps,
`TilePool.maps()`), `MatchScan` (`match_scan`: the laser mount and one scan's matching beams),
`MatchParams` (`match_params`), `ClimbSteps` (`climb_steps`) and, for `match_all`, the
per-particle `Hypotheses`. A kernel that works on one particle's map takes the bundle and the
row of its table.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numba as nb
import numpy as np

from mazebot.slam.beams import Beams
from mazebot.slam.config import FilterConfig
from mazebot.slam.tilemap import DIRX, DIRY, HITS, SUMX, SUMY, VISITS


class MatchScan(NamedTuple):
    """One scan as the matcher takes it: the laser mount in the base frame (x, y, yaw) and the
    matching beams' endpoints and one-cell-back points in the laser frame, m."""

    mount: np.ndarray
    match_x: np.ndarray
    match_y: np.ndarray
    free_x: np.ndarray
    free_y: np.ndarray


class MatchParams(NamedTuple):
    """How a pose is scored (see the module docstring)."""

    occ_threshold: float
    sigma_score_sq_m2: float
    sigma_lik_sq_m2: float
    null_lik: float
    yaw_starts: int  # the climber first tries ±1 … ±yaw_starts headings of yaw_start_step_rad
    yaw_start_step_rad: float
    point_to_line: bool
    far_face_cos: float  # > 1: off (see the module docstring)


class ClimbSteps(NamedTuple):
    """How the climber moves and what `match_all` does with its result."""

    lstep_m: float
    astep_rad: float
    levels: int  # halvings of the steps before the climb stops
    min_score: float  # below: matching failed, keep the odometry sample
    lattice_m: float
    lattice_rad: float
    likelihood_gain: float
    use_lattice: bool  # draw from the improved proposal (else keep the optimum)
    rescue_score_frac: float  # a climb scoring below frac × beams is retried ...
    rescue_yaw_step_rad: float  # ... from the best heading on a grid of this step
    box_steps: bool  # first steps at most half the correction box (per axis pair: x y, yaw)


class Hypotheses(NamedTuple):
    """Per particle (rows, shape (n, 3) each, x y yaw): where the climb starts, the odometry
    prediction (prior), the motion model's σ, standard normal draws for the proposal, the
    prior's weight inside the climb (odometry_weight / σ; 0: none) and the correction box."""

    start: np.ndarray
    prior: np.ndarray
    sigma: np.ndarray
    normals: np.ndarray
    isig: np.ndarray
    bound: np.ndarray


def match_scan(mount: np.ndarray, beams: Beams) -> MatchScan:
    return MatchScan(
        np.asarray(mount, dtype=np.float64), beams.match_x, beams.match_y, beams.free_x,
        beams.free_y,
    )  # fmt: skip


def match_params(cfg: FilterConfig) -> MatchParams:
    return MatchParams(
        float(cfg.occ_threshold), float(cfg.sigma_score_m**2), float(cfg.sigma_lik_m**2),
        float(cfg.null_lik), int(cfg.yaw_starts), float(cfg.yaw_start_step_rad),
        bool(cfg.point_to_line), 2.0 if cfg.far_face_cos is None else float(cfg.far_face_cos),
    )  # fmt: skip


def climb_steps(cfg: FilterConfig, n_beams: int, lattice: bool) -> ClimbSteps:
    """The climber's settings for a scan of `n_beams` matching beams."""
    return ClimbSteps(
        float(cfg.lstep_m), float(cfg.astep_rad), int(cfg.match_levels),
        float(cfg.min_score_frac * n_beams), float(cfg.lattice_m), float(cfg.lattice_rad),
        float(cfg.likelihood_gain), bool(lattice), float(cfg.rescue_score_frac),
        float(cfg.rescue_yaw_step_rad), bool(cfg.box_steps),
    )  # fmt: skip


@nb.njit(cache=True, inline="always")
def _cell(table, cells, gx, gy, shift, side):  # pragma: no cover - numba
    if gx < 0 or gy < 0:
        return -1
    tx = gx >> shift
    ty = gy >> shift
    if tx >= side or ty >= side:
        return -1
    return table[ty, tx]


@nb.njit(cache=True)
def evaluate(maps, row, x, y, a, scan, prm):  # pragma: no cover - numba
    """(score, log-likelihood, matched beams) of pose (x, y, a) on the map of table `row`."""
    table, cells = maps.tables[row], maps.cells
    res, origin, tile = maps.res_m, maps.origin_m, maps.tile_cells
    mount, bx, by, fx, fy = scan.mount, scan.match_x, scan.match_y, scan.free_x, scan.free_y
    occ, null_lik = prm.occ_threshold, prm.null_lik
    s2s, s2l = prm.sigma_score_sq_m2, prm.sigma_lik_sq_m2
    side = table.shape[0]
    shift = 0
    while (1 << shift) < tile:
        shift += 1
    mask = tile - 1
    c = math.cos(a)
    s = math.sin(a)
    lx = x + c * mount[0] - s * mount[1]
    ly = y + s * mount[0] + c * mount[1]
    cl = math.cos(a + mount[2])
    sl = math.sin(a + mount[2])
    inv = 1.0 / res
    score = 0.0
    lik = 0.0
    n = 0
    for b in range(bx.shape[0]):
        ex = lx + cl * bx[b] - sl * by[b]
        ey = ly + sl * bx[b] + cl * by[b]
        px = lx + cl * fx[b] - sl * fy[b]
        py = ly + sl * fx[b] + cl * fy[b]
        gx = int(math.floor((ex - origin) * inv))
        gy = int(math.floor((ey - origin) * inv))
        ux = ex - lx
        uy = ey - ly
        un = math.hypot(ux, uy)
        if un > 0.0:
            ux /= un
            uy /= un
        hx = int(math.floor((px - origin) * inv))
        hy = int(math.floor((py - origin) * inv))
        best = 1e18
        best2 = 1e18
        m1x = m1y = m2x = m2y = 0.0
        # the 3 × 3 window usually lies in one tile: look the tile up once
        t0 = _cell(table, cells, gx - 1, gy - 1, shift, side)
        same = t0 >= 0 and t0 == _cell(table, cells, gx + 1, gy + 1, shift, side)
        if same:
            ht0 = _cell(table, cells, hx - 1, hy - 1, shift, side)
            fsame = ht0 == _cell(table, cells, hx + 1, hy + 1, shift, side)
        for dy in range(-1, 2):
            cy = gy + dy
            for dx in range(-1, 2):
                cx = gx + dx
                if same:
                    t = t0
                else:
                    t = _cell(table, cells, cx, cy, shift, side)
                    if t < 0:
                        continue
                iy = cy & mask
                ix = cx & mask
                v = cells[t, iy, ix, VISITS]
                h = cells[t, iy, ix, HITS]
                if v <= 0.0 or h <= occ * v:
                    continue
                ft = ht0 if same and fsame else _cell(table, cells, hx + dx, hy + dy, shift, side)
                if ft >= 0:
                    fiy = (hy + dy) & mask
                    fix = (hx + dx) & mask
                    fv = cells[ft, fiy, fix, VISITS]
                    if fv > 0.0 and cells[ft, fiy, fix, HITS] > occ * fv:
                        continue
                if (
                    cells[t, iy, ix, DIRX] * ux + cells[t, iy, ix, DIRY] * uy
                    < -prm.far_face_cos * h
                ):
                    continue  # its hits came from the other side: the far face of a wall
                mx = origin + (cx + 0.5) * res + cells[t, iy, ix, SUMX] / h
                my = origin + (cy + 0.5) * res + cells[t, iy, ix, SUMY] / h
                d2 = (ex - mx) * (ex - mx) + (ey - my) * (ey - my)
                if d2 < best:
                    best2, m2x, m2y = best, m1x, m1y
                    best, m1x, m1y = d2, mx, my
                elif d2 < best2:
                    best2, m2x, m2y = d2, mx, my
        if best < 1e17 and best2 < 1e17 and prm.point_to_line:
            # point-to-line: the distance to the wall through the two nearest mean points
            ux = m2x - m1x
            uy = m2y - m1y
            ll = ux * ux + uy * uy
            if ll > 1e-8:
                cr = (ex - m1x) * uy - (ey - m1y) * ux
                best = min(best, cr * cr / ll)
        if best < 1e17:
            score += math.exp(-0.5 * best / s2s)
            lik -= 0.5 * best / s2l
            n += 1
        else:
            lik += null_lik
    return score, lik, n


@nb.njit(cache=True, inline="always")
def neighbour(m, x, y, a, ls, asz):  # pragma: no cover - numba
    """The m-th (0–5) of a hill climber's six moves from (x, y, a): ±ls in x, y, ±asz in yaw."""
    if m == 0:
        return x + ls, y, a
    if m == 1:
        return x - ls, y, a
    if m == 2:
        return x, y + ls, a
    if m == 3:
        return x, y - ls, a
    if m == 4:
        return x, y, a + asz
    return x, y, a - asz


@nb.njit(cache=True, inline="always")
def _penalty(x, y, a, prior, isig):  # pragma: no cover - numba
    ex = (x - prior[0]) * isig[0]
    ey = (y - prior[1]) * isig[1]
    ea = (a - prior[2]) * isig[2]
    return 0.5 * (ex * ex + ey * ey + ea * ea)


@nb.njit(cache=True)
def _climb(maps, row, pose, scan, prm, steps, prior, isig, bound):  # pragma: no cover - numba
    """Hill-climb score − ½ Σ ((pose − prior) · isig)² (isig = 0: no odometry prior) on the
    map of table `row`, never leaving the box |pose − prior| ≤ bound (per axis; inf: no box)."""
    x, y, a = pose[0], pose[1], pose[2]
    best, _l, _n = evaluate(maps, row, x, y, a, scan, prm)
    best -= _penalty(x, y, a, prior, isig)
    # a coarse search over the heading first: far beams only match near the right heading
    nstart = prm.yaw_starts
    a0 = a
    for k in range(-nstart, nstart + 1):
        if k == 0:
            continue
        ca = a0 + k * prm.yaw_start_step_rad
        if abs(ca - prior[2]) > bound[2]:
            continue
        sc, _l, _n = evaluate(maps, row, x, y, ca, scan, prm)
        sc -= _penalty(x, y, ca, prior, isig)
        if sc > best:
            best = sc
            a = ca
    lvl = 0
    ls = steps.lstep_m
    asz = steps.astep_rad
    if steps.box_steps:  # a step beyond the box is never taken: start inside it
        ls = min(ls, 0.5 * min(bound[0], bound[1]))
        asz = min(asz, 0.5 * bound[2])
    while lvl < steps.levels:
        bs = best
        bx_, by_, ba_ = x, y, a
        for m in range(6):
            cx, cy, ca = neighbour(m, x, y, a, ls, asz)
            if (
                abs(cx - prior[0]) > bound[0]
                or abs(cy - prior[1]) > bound[1]
                or abs(ca - prior[2]) > bound[2]
            ):
                continue
            sc, _l, _n = evaluate(maps, row, cx, cy, ca, scan, prm)
            sc -= _penalty(cx, cy, ca, prior, isig)
            if sc > bs:
                bs = sc
                bx_, by_, ba_ = cx, cy, ca
        if bs > best:
            best = bs
            x, y, a = bx_, by_, ba_
        else:
            ls *= 0.5
            asz *= 0.5
            lvl += 1
    return x, y, a, best


@nb.njit(cache=True)
def _heading_scan(maps, row, prior, scan, prm, step, isig, bound):  # pragma: no cover - numba
    """The best heading (by penalised score) on a grid of `step` over the yaw box, at the
    odometry prediction's position: a wide start for the climber after a poor match."""
    half = bound[2]
    k = int(half / step)
    best = -1e300
    best_a = prior[2]
    for i in range(-k, k + 1):
        ca = prior[2] + i * step
        sc, _l, _n = evaluate(maps, row, prior[0], prior[1], ca, scan, prm)
        sc -= _penalty(prior[0], prior[1], ca, prior, isig)
        if sc > best:
            best = sc
            best_a = ca
    return best_a


@nb.njit(cache=True, parallel=True)
def match_all(maps, hyp, scan, prm, steps):  # pragma: no cover - numba
    """Match particle p (0 … n − 1) on the map of table p from hyp.start[p]; returns (poses
    (n,3), log-weight increments (n,), scores (n,)).

    A poor match (score < rescue_score_frac × beams) is tried again from the best heading of a
    scan over the whole yaw box. hyp.prior is each particle's odometry prediction and
    hyp.sigma its motion-model σ, the Gaussian prior of the lattice; hyp.isig weighs the same
    prior inside the climb and hyp.bound boxes it in; hyp.normals are the proposal's draws.
    """
    n = hyp.start.shape[0]
    out = np.empty((n, 3))
    dlogw = np.empty(n)
    scores = np.empty(n)
    dl, da, gain = steps.lattice_m, steps.lattice_rad, steps.likelihood_gain
    prior, sigma = hyp.prior, hyp.sigma
    for p in nb.prange(n):  # particles are independent: one per thread
        x, y, a, sc = _climb(maps, p, hyp.start[p], scan, prm, steps, prior[p], hyp.isig[p],
                             hyp.bound[p])  # fmt: skip
        if sc < steps.rescue_score_frac * scan.match_x.shape[0]:
            # poor match (a fast turn, a gap): widen the search
            start = np.empty(3)
            start[0], start[1] = prior[p, 0], prior[p, 1]
            start[2] = _heading_scan(maps, p, prior[p], scan, prm, steps.rescue_yaw_step_rad,
                                     hyp.isig[p], hyp.bound[p])  # fmt: skip
            x2, y2, a2, sc2 = _climb(maps, p, start, scan, prm, steps, prior[p], hyp.isig[p],
                                     hyp.bound[p])  # fmt: skip
            if sc2 > sc:
                x, y, a, sc = x2, y2, a2, sc2
        scores[p] = sc
        if sc < steps.min_score:  # matching failed: keep the odometry sample
            x, y, a = hyp.start[p, 0], hyp.start[p, 1], hyp.start[p, 2]
            _s, lk, _n = evaluate(maps, p, x, y, a, scan, prm)
            out[p, 0], out[p, 1], out[p, 2] = x, y, a
            dlogw[p] = gain * lk
            continue
        if not steps.use_lattice:
            _s, lk, _n = evaluate(maps, p, x, y, a, scan, prm)
            out[p, 0], out[p, 1], out[p, 2] = x, y, a
            dlogw[p] = gain * lk
            continue
        # improved proposal: Gaussian fitted on a lattice around the optimum
        lw = np.empty(27)
        pts = np.empty((27, 3))
        k = 0
        for i in range(-1, 2):
            for j in range(-1, 2):
                for q in range(-1, 2):
                    px = x + i * dl
                    py = y + j * dl
                    pa = a + q * da
                    _s, lk, _n = evaluate(maps, p, px, py, pa, scan, prm)
                    ex = (px - prior[p, 0]) / sigma[p, 0]
                    ey = (py - prior[p, 1]) / sigma[p, 1]
                    ea = (pa - prior[p, 2]) / sigma[p, 2]
                    lw[k] = lk - 0.5 * (ex * ex + ey * ey + ea * ea)
                    pts[k, 0], pts[k, 1], pts[k, 2] = px, py, pa
                    k += 1
        m = lw.max()
        w = np.exp(lw - m)
        tot = w.sum()
        dlogw[p] = gain * (m + math.log(tot))
        w /= tot
        mu = np.zeros(3)
        for k in range(27):
            mu += w[k] * pts[k]
        cov = np.zeros((3, 3))
        for k in range(27):
            d = pts[k] - mu
            cov += w[k] * np.outer(d, d)
        for i in range(3):
            cov[i, i] += 1e-10
        # 3 × 3 Cholesky
        l00 = math.sqrt(cov[0, 0])
        l10 = cov[1, 0] / l00
        l20 = cov[2, 0] / l00
        l11 = math.sqrt(max(cov[1, 1] - l10 * l10, 1e-12))
        l21 = (cov[2, 1] - l20 * l10) / l11
        l22 = math.sqrt(max(cov[2, 2] - l20 * l20 - l21 * l21, 1e-12))
        z = hyp.normals[p]
        out[p, 0] = mu[0] + l00 * z[0]
        out[p, 1] = mu[1] + l10 * z[0] + l11 * z[1]
        out[p, 2] = mu[2] + l20 * z[0] + l21 * z[1] + l22 * z[2]
    return out, dlogw, scores


@nb.njit(cache=True)
def refine(maps, row, pose, scan, prm, steps, isig):  # pragma: no cover - numba
    """Match one scan against the map of table `row` from `pose`, penalised by ½ Σ ((· − pose)
    · isig)² (isig = 0: pure matching); returns the pose and whether the match was good enough
    (score ≥ steps.min_score) to replace it."""
    x, y, a, sc = _climb(maps, row, pose, scan, prm, steps, pose, isig, np.full(3, np.inf))
    out = np.empty(3)
    ok = sc >= steps.min_score
    if ok:
        out[0], out[1], out[2] = x, y, a
    else:
        out[0], out[1], out[2] = pose[0], pose[1], pose[2]
    return out, ok
