"""Branch-and-bound correlative scan matching against a likelihood field (numba).

The field is a uint8 grid (255 = on a wall, falling off as exp(−d²/2σ²) with the distance d
to the nearest occupied cell). `precompute` stacks it into `levels` grids where level h holds
the maximum of the field over the 2^h × 2^h cells whose lower-left corner is that cell, so the
sum over a scan's points at level h bounds from above the score of every translation in the
2^h × 2^h block of offsets that starts there.

`search` finds the pose, on the grid of one cell × `angle_step` over a window around a start
pose, that maximises the sum of field values under the scan's points — exactly, as an exhaustive
search would (ties aside), but pruning every block whose bound cannot beat the best score found
so far or the minimum score asked for (depth-first, best child first, as in Hess et al. 2016).
It returns the best pose and its score (mean field value per point, 0…1), or a score of −1 when
nothing reaches the minimum. `runner_up` repeats the search with a square around the best
translation left out: how well the best pose is told apart from the rest of the window.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from mazebot.slam.matcher import neighbour


def likelihood_field(occupied: np.ndarray, res_m: float, sigma_m: float) -> np.ndarray:
    """uint8 field of an occupied mask (rows = y): 255 · exp(−d² / 2σ²), d to the nearest
    occupied cell centre (m), cut to 0 beyond 3σ."""
    r = max(1, int(math.ceil(3.0 * sigma_m / res_m)))
    k = np.arange(-r, r + 1) * res_m
    kern = np.round(255.0 * np.exp(-0.5 * (k[:, None] ** 2 + k[None, :] ** 2) / sigma_m**2))
    ys, xs = np.nonzero(occupied)
    return _stamp(occupied.shape[0], occupied.shape[1], ys, xs, kern.astype(np.uint8))


@nb.njit(cache=True)
def _stamp(h, w, ys, xs, kern):  # pragma: no cover - numba
    out = np.zeros((h, w), dtype=np.uint8)
    r = kern.shape[0] // 2
    for i in range(ys.shape[0]):
        for dy in range(-r, r + 1):
            y = ys[i] + dy
            if y < 0 or y >= h:
                continue
            for dx in range(-r, r + 1):
                x = xs[i] + dx
                if 0 <= x < w:
                    v = kern[dy + r, dx + r]
                    if v > out[y, x]:
                        out[y, x] = v
    return out


def precompute(field: np.ndarray, levels: int) -> np.ndarray:
    """(levels, H, W) uint8: level h = max over the 2^h × 2^h block starting at each cell."""
    h, w = field.shape
    out = np.zeros((levels, h, w), dtype=np.uint8)
    out[0] = field
    for lv in range(1, levels):
        s = 1 << (lv - 1)
        prev = out[lv - 1]
        m = prev.copy()
        m[:, : w - s] = np.maximum(m[:, : w - s], prev[:, s:])
        m2 = m.copy()
        m2[: h - s] = np.maximum(m2[: h - s], m[s:])
        out[lv] = m2
    return out


@nb.njit(cache=True, inline="always")
def _score(stack, lv, ix, iy, j, u, v):  # pragma: no cover - numba
    h = stack.shape[1]
    w = stack.shape[2]
    s = 0
    for p in range(ix.shape[1]):
        cx = ix[j, p] + u
        cy = iy[j, p] + v
        if 0 <= cx < w and 0 <= cy < h:
            s += stack[lv, cy, cx]
    return s


@nb.njit(cache=True)
def search(
    stack,
    origin_x,
    origin_y,
    res,
    start,
    qx,
    qy,
    window_cells,
    window_rad,
    angle_step,
    min_score,
    ex_u=0,
    ex_v=0,
    ex_cells=-1,
):  # pragma: no cover - numba
    """Best (x, y, yaw) and its mean score for base-frame points (qx, qy) around `start`;
    the field's cell (0, 0) has its lower-left corner at (origin_x, origin_y). With
    `ex_cells` ≥ 0, translations within `ex_cells` (each axis) of the offset (ex_u, ex_v)
    cells from `start` are left out (the runner-up search of `ambiguity`)."""
    levels = stack.shape[0]
    n = qx.shape[0]
    na = 2 * int(window_rad / angle_step) + 1
    k0 = na // 2
    ix = np.empty((na, n), dtype=np.int64)
    iy = np.empty((na, n), dtype=np.int64)
    for j in range(na):
        a = start[2] + (j - k0) * angle_step
        c = math.cos(a)
        s = math.sin(a)
        for p in range(n):
            ix[j, p] = int(math.floor((start[0] + c * qx[p] - s * qy[p] - origin_x) / res))
            iy[j, p] = int(math.floor((start[1] + s * qx[p] + c * qy[p] - origin_y) / res))
    w = window_cells
    top = levels - 1
    step = 1 << top
    per = (2 * w) // step + 1
    cap = na * per * per + 8 * levels + 8
    sl = np.empty(cap, dtype=np.int64)
    sj = np.empty(cap, dtype=np.int64)
    su = np.empty(cap, dtype=np.int64)
    sv = np.empty(cap, dtype=np.int64)
    ss = np.empty(cap, dtype=np.int64)
    best = int(math.ceil(min_score * 255.0 * n)) - 1
    # top-level blocks, pushed in ascending score order so the best pops first
    m = 0
    for j in range(na):
        for a in range(per):
            for b in range(per):
                u = -w + a * step
                v = -w + b * step
                sc = _score(stack, top, ix, iy, j, u, v)
                if sc > best:
                    sl[m], sj[m], su[m], sv[m], ss[m] = top, j, u, v, sc
                    m += 1
    order = np.argsort(ss[:m], kind="mergesort")
    sl[:m], sj[:m], su[:m], sv[:m], ss[:m] = sl[order], sj[order], su[order], sv[order], ss[order]
    bj = -1
    bu = 0
    bv = 0
    cl = np.empty(4, dtype=np.int64)
    cu = np.empty(4, dtype=np.int64)
    cv = np.empty(4, dtype=np.int64)
    cs = np.empty(4, dtype=np.int64)
    while m > 0:
        m -= 1
        lv, j, u, v, sc = sl[m], sj[m], su[m], sv[m], ss[m]
        if sc <= best:
            continue
        if lv == 0:
            if ex_cells < 0 or abs(u - ex_u) > ex_cells or abs(v - ex_v) > ex_cells:
                best, bj, bu, bv = sc, j, u, v
            continue
        if (
            ex_cells >= 0
            and u >= ex_u - ex_cells
            and v >= ex_v - ex_cells
            and u + (1 << lv) - 1 <= ex_u + ex_cells
            and v + (1 << lv) - 1 <= ex_v + ex_cells
        ):
            continue  # the whole block is left out
        half = 1 << (lv - 1)
        k = 0
        for du in range(2):
            for dv in range(2):
                uu = u + du * half
                vv = v + dv * half
                if uu > w or vv > w:
                    continue
                c = _score(stack, lv - 1, ix, iy, j, uu, vv)
                if c > best:
                    cl[k], cu[k], cv[k], cs[k] = lv - 1, uu, vv, c
                    k += 1
        # push ascending: best child on top
        for _i in range(k):
            lo = 0
            for q in range(1, k):
                if cs[q] < cs[lo]:
                    lo = q
            sl[m], sj[m], su[m], sv[m], ss[m] = cl[lo], j, cu[lo], cv[lo], cs[lo]
            m += 1
            cs[lo] = 1 << 62
    out = np.empty(3)
    if bj < 0:
        out[0], out[1], out[2] = start[0], start[1], start[2]
        return out, -1.0
    out[0] = start[0] + bu * res
    out[1] = start[1] + bv * res
    out[2] = start[2] + (bj - k0) * angle_step
    return out, best / (255.0 * n)


def runner_up(
    stack: np.ndarray,
    origin: tuple[float, float],
    res: float,
    start: np.ndarray,
    qx: np.ndarray,
    qy: np.ndarray,
    window_cells: int,
    window_rad: float,
    angle_step: float,
    best_pose: np.ndarray,
    best_score: float,
    ratio: float,
    exclude_m: float,
) -> float:
    """The best score of the same search (`search`'s arguments) over the translations further
    than `exclude_m` (each axis) from `best_pose`, when it reaches `ratio` × `best_score`; else
    −1. A runner-up that close to the best is an ambiguous match: a corridor's walls fit
    anywhere along it, a row of equal doors at each door."""
    ex = int(round(exclude_m / res))
    u = int(round((best_pose[0] - start[0]) / res))
    v = int(round((best_pose[1] - start[1]) / res))
    _pose, score = search(
        stack, origin[0], origin[1], res, start, qx, qy, window_cells, window_rad, angle_step,
        ratio * best_score, u, v, ex,
    )  # fmt: skip
    return float(score)


@nb.njit(cache=True, inline="always")
def _bilinear_sum(field, origin_x, origin_y, res, x, y, a, qx, qy):  # pragma: no cover - numba
    h, w = field.shape
    c = math.cos(a)
    s = math.sin(a)
    tot = 0.0
    for p in range(qx.shape[0]):
        # cell centres carry the values: shift by half a cell
        fx = (x + c * qx[p] - s * qy[p] - origin_x) / res - 0.5
        fy = (y + s * qx[p] + c * qy[p] - origin_y) / res - 0.5
        ix = int(math.floor(fx))
        iy = int(math.floor(fy))
        if ix < 0 or iy < 0 or ix + 1 >= w or iy + 1 >= h:
            continue
        tx = fx - ix
        ty = fy - iy
        tot += (1 - ty) * ((1 - tx) * field[iy, ix] + tx * field[iy, ix + 1]) + ty * (
            (1 - tx) * field[iy + 1, ix] + tx * field[iy + 1, ix + 1]
        )
    return tot


@nb.njit(cache=True)
def polish(field, origin_x, origin_y, res, pose, qx, qy, step_m, step_rad, levels):
    """Hill-climb the bilinear field sum from `pose` in ±x, ±y, ±yaw steps, halving them
    `levels` times: sub-cell precision after `search`. Returns the pose and its mean score."""
    x, y, a = pose[0], pose[1], pose[2]
    best = _bilinear_sum(field, origin_x, origin_y, res, x, y, a, qx, qy)
    ls, rs = step_m, step_rad
    lv = 0
    while lv < levels:
        moved = False
        for m in range(6):
            cx, cy, ca = neighbour(m, x, y, a, ls, rs)
            sc = _bilinear_sum(field, origin_x, origin_y, res, cx, cy, ca, qx, qy)
            if sc > best:
                best, x, y, a = sc, cx, cy, ca
                moved = True
        if not moved:
            ls *= 0.5
            rs *= 0.5
            lv += 1
    out = np.empty(3)
    out[0], out[1], out[2] = x, y, a
    return out, best / (255.0 * max(1, qx.shape[0]))
