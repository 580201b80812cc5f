"""Which region of views to go to first: the best score, unless that order costs a detour back.

Scoring each view by gain · exp(−decay · travel) alone is greedy: a dead end beside the robot
loses to a larger view further on, and once the robot has gone on, going back costs the way
round. As FUEL's global tour does for frontier clusters, `tour_first`

1. picks up to `k` region representatives, best score first, each at least `sep_s` of travel
   from every one picked before (one Dijkstra per representative on the plan's costmap, stopped once the ones before
   it are settled);
2. solves the open travelling-salesman path from the robot through all of them exactly
   (k ≤ 7, Held–Karp), once for each first stop;
3. keeps the best-scored representative (greedy's choice) unless starting there makes the
   shortest path through all of them at least `regret_s` longer than the best start.

Only the regret decides: a tour followed everywhere stops at every small region on the way,
which the sensor sweeps anyway while driving past (23 sweep runs, eleventh session: median
t95 / bound 8.2 -> 9.3). What it cannot see is the maze beyond the map: spiral 11 leaves the
corridor between its two innermost rings at 20 s for the way out, and comes back for it only
at the end, 135 s of travel round the outer rings, out of time at coverage 0.93 — but at 20 s
the regions in the map put the regret of that choice at 1.8 s. Every representative has the
gain a goal needs, so each is a place the exploration goes before "done". Pure; the path
search is compiled (numba).
"""

from __future__ import annotations

import numba
import numpy as np

from mazebot.explore.dijkstra import dijkstra_within
from mazebot.explore.nbv_plan import View, ViewPlan


def representatives(
    rc: np.ndarray,
    order: np.ndarray,
    cost: np.ndarray,
    start_s: np.ndarray,
    k: int,
    sep_s: float,
) -> tuple[list[int], np.ndarray]:
    """Candidate indices (into `rc`, taken in `order`) of up to `k` representatives, and the
    travel times between them (symmetric: a step costs the mean of its two cells either way).

    Each representative's Dijkstra stops at `sep_s`, or at its travel from the robot plus the
    farthest earlier one's (`start_s`, per candidate): no earlier one is farther than that."""
    picked: list[int] = []
    between = np.zeros((k, k))
    near = np.full(len(rc), np.inf)
    for _ in range(k):
        free = order[near[order] >= sep_s]
        if not len(free):
            break
        i = int(free[0])
        reach = max([start_s[j] for j in picked], default=0.0) + start_s[i]
        field, _ = dijkstra_within(cost, int(rc[i, 0]), int(rc[i, 1]), max(sep_s, reach))
        n = len(picked)
        for m, j in enumerate(picked):
            between[n, m] = between[m, n] = field[rc[j, 0], rc[j, 1]]
        picked.append(i)
        near = np.minimum(near, field[rc[:, 0], rc[:, 1]])
    n = len(picked)
    return picked, between[:n, :n]


@numba.njit(cache=True)
def best_path_by_first(
    start_s: np.ndarray, between_s: np.ndarray
) -> np.ndarray:  # pragma: no cover
    """For each node, the least total travel start_s[first] + Σ between_s[a, b] of an open
    path through all nodes that starts there: Held–Karp's subset recursion once per first node
    (n ≤ 7: 2ⁿ · n² steps each), each path's sum taken in its own order, first stop first."""
    n = len(start_s)
    full = (1 << n) - 1
    best = np.full(n, np.inf)
    f = np.empty((1 << n, n))  # f[mask, last]: least travel through `mask`, ending at `last`
    for first in range(n):
        f[:, :] = np.inf
        f[1 << first, first] = start_s[first]
        for mask in range(1 << n):
            if not mask & (1 << first):
                continue
            for last in range(n):
                here = f[mask, last]
                if not mask & (1 << last) or here == np.inf:
                    continue
                for nxt in range(n):
                    if mask & (1 << nxt):
                        continue
                    m2 = mask | (1 << nxt)
                    total = here + between_s[last, nxt]
                    if total < f[m2, nxt]:
                        f[m2, nxt] = total
        for last in range(n):
            best[first] = min(best[first], f[full, last])
    return best


def compile_ahead() -> None:
    """Compile `best_path_by_first` now (or load it from numba's cache): called when the
    strategy is made. It is first called when a new goal has two regions to order, which may
    be minutes into a run: there a cold cache's compile stalled a step 0.3 s (the sweep on
    `9e8d46b`, the first run of each worker process)."""
    best_path_by_first(np.zeros(2), np.zeros((2, 2)))


def tour_first(
    travel_s: np.ndarray,
    cost: np.ndarray,
    rc: np.ndarray,
    score: np.ndarray,
    eligible: np.ndarray,
    k: int,
    sep_s: float,
    regret_s: float,
) -> int | None:
    """Index into `rc` of the view to go to first, or None when no candidate is eligible.

    `travel_s`: the travel field from the robot; `cost`: the costmap it was computed on; `rc`:
    candidate cells (n, 2); `score`: their scores; `eligible`: which have gain enough."""
    order = np.flatnonzero(eligible)
    if not len(order):
        return None
    order = order[np.argsort(-score[order], kind="stable")]
    if k <= 1:
        return int(order[0])
    start_s = travel_s[rc[:, 0], rc[:, 1]]
    picked, between = representatives(rc, order, cost, start_s, k, sep_s)
    if len(picked) == 1:
        return picked[0]
    start = start_s[picked]
    between = np.where(np.isfinite(between), between, 1e6)
    by_first = best_path_by_first(start, between)
    best = int(np.argmin(by_first))
    return picked[best] if by_first[0] - by_first[best] >= regret_s else picked[0]


def tour_view(
    plan: ViewPlan, min_gain: int, regions: int, sep_s: float, regret_s: float
) -> View | None:
    """The view `tour_first` goes to first among the plan's candidates with at least
    `min_gain`, outside penalised areas (None: there is none)."""
    if plan.cand is None or plan.cost is None or plan.cand_gain is None:
        return None
    assert plan.cand_score is not None and plan.cand_penalised is not None
    eligible = (plan.cand_gain >= min_gain) & ~plan.cand_penalised
    i = tour_first(
        plan.travel_s, plan.cost, plan.cand, plan.cand_score, eligible, regions, sep_s, regret_s
    )
    return None if i is None else _view(plan, i)


def _view(plan: ViewPlan, i: int) -> View:
    assert plan.cand is not None and plan.cand_gain is not None and plan.cand_score is not None
    r, c = int(plan.cand[i, 0]), int(plan.cand[i, 1])
    x, y = plan.cell_xy(r, c)
    return View(x, y, int(plan.cand_gain[i]), float(plan.travel_s[r, c]), float(plan.cand_score[i]))
