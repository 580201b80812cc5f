"""Scan matching of every particle against its own map (numba), gmapping-style.

A beam's endpoint is compared with the mean hit points of the occupied cells in the 3 × 3 cells
around it, skipping a cell whose neighbour one step back along the beam is occupied (the beam
would have passed through a wall: the far side of a wall never matches). With `d` the distance
to the nearest such mean point:

* score      = Σ exp(−d² / 2σ_s²)               (what the hill climber maximises)
* likelihood = Σ −d² / 2σ_l²,  or `null_lik` for a beam without a match  (log, per beam)

With `point_to_line` (prm[6]), `d` is instead the distance to the line through the two nearest
mean points (a beam may slide along a wall, as in point-to-plane ICP).

`match_all` climbs from each particle's predicted pose in ±x, ±y, ±yaw steps, halving the steps
when no move improves, never leaving the particle's correction box. A climb that ends with a
poor score (below `rescue_score_frac` × beams: a fast turn, a gap in the scans) is repeated
from the best heading of a scan over the whole yaw box, and the better result kept. Then
(optionally) the new pose is drawn from the Gaussian fitted to the likelihood of a 3 × 3 × 3
lattice around the optimum times the motion prior (the improved proposal of Grisetti et al.
2007); the particle's log weight gains log Σ of that lattice. Particles are matched in
parallel threads (read-only maps; results do not depend on the thread count).
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np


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
def evaluate(
    table, cells, res, origin, tile, x, y, a, mount, bx, by, fx, fy, prm
):  # pragma: no cover
    """(score, log-likelihood, matched beams) of one pose; prm = occ, σ_s², σ_l², null_lik,
    yaw_starts, yaw_start_step_rad (for the climber), point_to_line (1 = on)."""
    occ, s2s, s2l, null_lik = prm[0], prm[1], prm[2], prm[3]
    line = prm[6]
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
                v = cells[t, iy, ix, 0]
                h = cells[t, iy, ix, 1]
                if v <= 0.0 or h <= occ * v:
                    continue
                ft = ht0 if same and fsame else _cell(table, cells, hx + dx, hy + dy, shift, side)
                if ft >= 0:
                    fiy = (hy + dy) & mask
                    fix = (hx + dx) & mask
                    fv = cells[ft, fiy, fix, 0]
                    if fv > 0.0 and cells[ft, fiy, fix, 1] > occ * fv:
                        continue
                mx = origin + (cx + 0.5) * res + cells[t, iy, ix, 2] / h
                my = origin + (cy + 0.5) * res + cells[t, iy, ix, 3] / h
                d2 = (ex - mx) * (ex - mx) + (ey - my) * (ey - my)
                if d2 < best:
                    best2, m2x, m2y = best, m1x, m1y
                    best, m1x, m1y = d2, mx, my
                elif d2 < best2:
                    best2, m2x, m2y = d2, mx, my
        if best < 1e17 and best2 < 1e17 and line > 0.5:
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
def _climb(
    table,
    cells,
    res,
    origin,
    tile,
    pose,
    mount,
    bx,
    by,
    fx,
    fy,
    prm,
    lstep,
    astep,
    levels,
    prior,
    isig,
    bound,
):  # pragma: no cover
    """Hill-climb score − ½ Σ ((pose − prior) · isig)² (isig = 0: no odometry prior), never
    leaving the box |pose − prior| ≤ bound (per axis; inf: no box)."""
    x, y, a = pose[0], pose[1], pose[2]
    best, _l, _n = evaluate(table, cells, res, origin, tile, x, y, a, mount, bx, by, fx, fy, prm)
    best -= _penalty(x, y, a, prior, isig)
    # a coarse search over the heading first: far beams only match near the right heading
    nstart = int(prm[4])
    a0 = a
    for k in range(-nstart, nstart + 1):
        if k == 0:
            continue
        ca = a0 + k * prm[5]
        if abs(ca - prior[2]) > bound[2]:
            continue
        sc, _l, _n = evaluate(table, cells, res, origin, tile, x, y, ca, mount, bx, by, fx, fy, prm)
        sc -= _penalty(x, y, ca, prior, isig)
        if sc > best:
            best = sc
            a = ca
    lvl = 0
    ls = lstep
    asz = astep
    while lvl < levels:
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
            sc, _l, _n = evaluate(
                table, cells, res, origin, tile, cx, cy, ca, mount, bx, by, fx, fy, prm
            )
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
def _heading_scan(
    table, cells, res, origin, tile, prior, mount, bx, by, fx, fy, prm, step, isig, bound
):  # pragma: no cover - numba
    """The best heading (by penalised score) on a grid of `step` over the yaw box, at the
    odometry prediction's position: a wide start for the climber after a poor match."""
    half = bound[2]
    k = int(half / step)
    best = -1e300
    best_a = prior[2]
    for i in range(-k, k + 1):
        ca = prior[2] + i * step
        sc, _l, _n = evaluate(
            table, cells, res, origin, tile, prior[0], prior[1], ca, mount, bx, by, fx, fy, prm
        )
        sc -= _penalty(prior[0], prior[1], ca, prior, isig)
        if sc > best:
            best = sc
            best_a = ca
    return best_a


@nb.njit(cache=True, parallel=True)
def match_all(
    tables,
    cells,
    res,
    origin,
    tile,
    predicted,
    prior,
    mount,
    bx,
    by,
    fx,
    fy,
    prm,
    steps,
    sigma,
    normals,
    isig,
    bound,
):  # pragma: no cover - numba
    """Match every particle; returns (poses (N,3), log-weight increments (N,), scores (N,)).

    steps = lstep_m, astep_rad, levels, min_score, lattice_m, lattice_rad, gain, use_lattice,
    rescue_score_frac, rescue_yaw_step_rad (a poor match, score < frac × beams, is tried again
    from the best heading of a scan over the whole yaw box);
    prior (N,3) is each particle's odometry prediction and sigma (N,3) its motion-model σ
    (x, y, yaw), the Gaussian prior of the lattice; isig (N,3) = odometry_weight / σ weighs the
    same prior inside the climb (0: none) and bound (N,3) boxes it in (max_correction_sigma × σ); normals (N,3) are standard normal draws for the proposal.
    """
    n = predicted.shape[0]
    out = np.empty((n, 3))
    dlogw = np.empty(n)
    scores = np.empty(n)
    lstep, astep, levels, min_score = steps[0], steps[1], int(steps[2]), steps[3]
    dl, da, gain, use_lattice = steps[4], steps[5], steps[6], steps[7]
    rescue_frac, rescue_step = steps[8], steps[9]
    for p in nb.prange(n):  # particles are independent: one per thread
        table = tables[p]
        x, y, a, sc = _climb(
            table,
            cells,
            res,
            origin,
            tile,
            predicted[p],
            mount,
            bx,
            by,
            fx,
            fy,
            prm,
            lstep,
            astep,
            levels,
            prior[p],
            isig[p],
            bound[p],
        )
        if sc < rescue_frac * bx.shape[0]:  # poor match (a fast turn, a gap): widen the search
            start = np.empty(3)
            start[0], start[1] = prior[p, 0], prior[p, 1]
            start[2] = _heading_scan(
                table, cells, res, origin, tile, prior[p], mount, bx, by, fx, fy, prm,
                rescue_step, isig[p], bound[p],
            )  # fmt: skip
            x2, y2, a2, sc2 = _climb(
                table, cells, res, origin, tile, start, mount, bx, by, fx, fy, prm, lstep,
                astep, levels, prior[p], isig[p], bound[p],
            )  # fmt: skip
            if sc2 > sc:
                x, y, a, sc = x2, y2, a2, sc2
        scores[p] = sc
        if sc < min_score:  # matching failed: keep the odometry sample
            x, y, a = predicted[p, 0], predicted[p, 1], predicted[p, 2]
            _s, lk, _n = evaluate(
                table, cells, res, origin, tile, x, y, a, mount, bx, by, fx, fy, prm
            )
            out[p, 0], out[p, 1], out[p, 2] = x, y, a
            dlogw[p] = gain * lk
            continue
        if use_lattice < 0.5:
            _s, lk, _n = evaluate(
                table, cells, res, origin, tile, x, y, a, mount, bx, by, fx, fy, prm
            )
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
                    _s, lk, _n = evaluate(
                        table, cells, res, origin, tile, px, py, pa, mount, bx, by, fx, fy, prm
                    )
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
        z = normals[p]
        out[p, 0] = mu[0] + l00 * z[0]
        out[p, 1] = mu[1] + l10 * z[0] + l11 * z[1]
        out[p, 2] = mu[2] + l20 * z[0] + l21 * z[1] + l22 * z[2]
    return out, dlogw, scores


@nb.njit(cache=True)
def refine(
    table,
    cells,
    res,
    origin,
    tile,
    pose,
    mount,
    bx,
    by,
    fx,
    fy,
    prm,
    lstep,
    astep,
    levels,
    min_score,
    isig,
):  # pragma: no cover
    """Match one scan against one (final) map from `pose`, penalised by ½ Σ ((· − pose) ·
    isig)² (isig = 0: pure matching); returns the pose and whether the match was good enough
    (score ≥ min_score) to replace it."""
    x, y, a, sc = _climb(
        table, cells, res, origin, tile, pose, mount, bx, by, fx, fy, prm, lstep, astep, levels,
        pose, isig, np.full(3, np.inf),
    )  # fmt: skip
    out = np.empty(3)
    ok = sc >= min_score
    if ok:
        out[0], out[1], out[2] = x, y, a
    else:
        out[0], out[1], out[2] = pose[0], pose[1], pose[2]
    return out, ok
