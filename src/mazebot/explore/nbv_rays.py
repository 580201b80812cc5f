"""The rays `nbv` counts information gain with: compiled kernels on the planner's cell states.

From a cell, `rays` directions evenly spaced from world angle 0 march in steps of `step`
cells (the cell entered at step s is the one holding the point s·step from the start cell's
centre, the same offsets from every start cell: one table per call). A ray stops at an
occupied cell (state 1), leaves the crop, or steps diagonally between two occupied cells that
touch only at a corner; it counts each unknown cell (state 2) once per start cell, from
`min_steps` on (the sensor's minimum range), unless that cell's `dud_bits` hold the ray's
sector (of `SECTORS`: the side from which looks at it failed). Pure, no allocation per
candidate: a start cell's counted cells carry its tag in one shared array.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from mazebot.explore.nbv_looks import SECTORS


@numba.njit(cache=True)
def _table(
    rays: int, n_steps: int, step: float, min_steps: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:  # pragma: no cover
    """Each ray's distinct cells in order: (row offsets, column offsets, counts — whether a
    step from `min_steps` on lies in the cell) of shape (rays, n_steps), the number of cells
    per ray, and each ray's sector bit. Steps are half a cell or less: consecutive steps in
    one cell are one entry, so a ray reads each cell once."""
    dro = np.zeros((rays, n_steps), dtype=np.int64)
    dco = np.zeros((rays, n_steps), dtype=np.int64)
    counts = np.zeros((rays, n_steps), dtype=np.bool_)
    n = np.zeros(rays, dtype=np.int64)
    bits = np.empty(rays, dtype=np.int64)
    for k in range(rays):
        a = k * 2.0 * math.pi / rays
        bits[k] = np.int64(1) << np.int64(min(int(k * SECTORS / rays), SECTORS - 1))
        dx, dy = math.cos(a) * step, math.sin(a) * step
        m = 0
        for s in range(1, n_steps):
            r = int(math.floor(0.5 + dy * s))
            c = int(math.floor(0.5 + dx * s))
            if m == 0 or r != dro[k, m - 1] or c != dco[k, m - 1]:
                dro[k, m], dco[k, m] = r, c
                m += 1
            if s >= min_steps:
                counts[k, m - 1] = True
        n[k] = m
    return dro, dco, counts, n, bits


@numba.njit(cache=True)
def _cast(
    state: np.ndarray, dud_bits: np.ndarray, r0: int, c0: int, table: tuple, tag: np.ndarray,
    t: int, out: np.ndarray,
) -> None:  # pragma: no cover - compiled  # fmt: skip
    """Adds each ray's newly counted cells to `out[k]`; marks them `t` in `tag`."""
    dro, dco, counts, n, bits = table
    h, w = state.shape
    for k in range(dro.shape[0]):
        bit = bits[k]
        pr, pc = r0, c0
        for i in range(n[k]):
            r = r0 + dro[k, i]
            c = c0 + dco[k, i]
            if r < 0 or r >= h or c < 0 or c >= w:
                break
            v = state[r, c]
            if v == 1:
                break
            # a diagonal step between two blocking cells: a thin wall drawn corner to corner
            if r != pr and c != pc and state[pr, c] == 1 and state[r, pc] == 1:
                break
            pr, pc = r, c
            if v == 2 and counts[k, i] and tag[r, c] != t and not dud_bits[r, c] & bit:
                tag[r, c] = t
                out[k] += 1.0


@numba.njit(cache=True)
def ray_cast(
    state: np.ndarray, dud_bits: np.ndarray, r0: int, c0: int, rays: int, n_steps: int,
    min_steps: int, step: float,
) -> tuple[np.ndarray, np.ndarray]:  # pragma: no cover - compiled  # fmt: skip
    """From cell (r0, c0): the per-ray gains (world angle k·2π/rays) and the counted cells (a
    boolean mask of `state`'s shape)."""
    tag = np.zeros(state.shape, np.int32)
    out = np.zeros(rays)
    _cast(state, dud_bits, r0, c0, _table(rays, n_steps, step, min_steps), tag, 1, out)
    return out, tag == 1


@numba.njit(cache=True)
def view_gains(
    state: np.ndarray,
    dud_bits: np.ndarray,
    cand: np.ndarray,
    rays: int,
    n_steps: int,
    min_steps: int,
    step: float,
) -> np.ndarray:  # pragma: no cover - compiled
    """Total gain of each candidate cell (rows of `cand`: row, column)."""
    table = _table(rays, n_steps, step, min_steps)
    tag = np.zeros(state.shape, np.int32)
    per_ray = np.zeros(rays)
    out = np.zeros(cand.shape[0])
    for i in range(cand.shape[0]):
        per_ray[:] = 0.0
        _cast(state, dud_bits, cand[i, 0], cand[i, 1], table, tag, i + 1, per_ray)
        out[i] = per_ray.sum()
    return out


def compile_ahead() -> None:
    """Compile the kernels now (or load them from numba's cache), with the argument types the
    planner passes: called when the strategy is made, so that no step of a run pays for it
    (the first arrival at a view calls `ray_cast`; on a cold cache a compile is tenths of a
    second)."""
    state, dud = np.zeros((2, 2), np.int8), np.zeros((2, 2), np.int64)
    view_gains(state, dud, np.zeros((1, 2), np.int64), 8, 4, 1, 0.5)
    ray_cast(state, dud, 0, 0, 8, 4, 1, 0.5)
