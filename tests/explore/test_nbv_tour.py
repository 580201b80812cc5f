"""The goal's tour (`mazebot.explore.nbv_tour`): the first stop of the shortest path through
the regions left, not the best score alone."""

from __future__ import annotations

import numpy as np
import pytest

from mazebot.explore.nbv_plan import PlanParams, plan_views
from mazebot.explore.nbv_tour import best_path_by_first, tour_first, tour_view
from mazebot.mapping.grid import OccupancyGrid
from mazebot.msgs import Pose2D

P = PlanParams(lethal_m=0.20, tight_m=0.23, tight_cost=4.0, fast_m=0.49, fast_unknown_m=0.49,
               comfort_m=0.42, comfort_penalty=1.5, fast_mps=0.25, slow_mps=0.1,
               view_range_m=4.0, min_range_m=0.45, view_step_m=0.2, rays=72, look_s=3.0,
               decay_per_s=0.05, blind_m=0.4)  # fmt: skip


def _line(xs: list[float]) -> tuple[np.ndarray, np.ndarray]:
    """Start and between travel times for nodes on a line, the robot at 0."""
    x = np.array(xs)
    return np.abs(x), np.abs(x[:, None] - x[None, :])


def test_the_shortest_path_through_all_starts_at_the_dead_end_not_the_nearest_stop() -> None:
    start, between = _line([-1.0, 0.8, 2.0, 3.0])  # the dead end is node 0
    by_first = best_path_by_first(start, between)
    # dead end first: 1 + 1.8 + 1.2 + 1; nearest first, best after it: 0.8 + 1.8 + 3 + 1
    assert by_first[:2] == pytest.approx([5.0, 6.6])
    assert int(np.argmin(by_first)) == 0


def test_the_best_score_goes_first_unless_it_costs_the_regret_or_more() -> None:
    # one row of cells, 1 s each; the robot at column 50; candidates at 40 (a dead end
    # behind it), 58, 70 and 80; the view at 58 scores best
    cost = np.ones((1, 100))
    travel = np.abs(np.arange(100.0) - 50.0)[None, :]
    rc = np.array([[0, 40], [0, 58], [0, 70], [0, 80]], dtype=np.int64)
    score = np.array([1.0, 4.0, 3.0, 2.0])
    ok = np.ones(4, bool)
    # 58 first costs 66 s through all (58, 40, 70, 80), 40 first 50 s: a regret of 16 s
    assert tour_first(travel, cost, rc, score, ok, 6, 5.0, 10.0) == 0
    assert tour_first(travel, cost, rc, score, ok, 6, 5.0, 20.0) == 1
    assert tour_first(travel, cost, rc, score, ok, 1, 5.0, 0.0) == 1  # one region: greedy
    assert tour_first(travel, cost, rc, score, np.zeros(4, bool), 6, 5.0, 0.0) is None
    # all within 30 s of the best: one region, its best-scored view
    assert tour_first(travel, cost, rc, score, ok, 6, 31.0, 0.0) == 1


def corridor() -> OccupancyGrid:
    """A known corridor 0.6 m wide from x = −3 to +1 m, open to a large unknown room at its
    left end; at its right end a gap in its lower wall leads round the corner into a small
    walled pocket, unknown."""
    d = np.full((120, 160), -1, np.int8)  # 0.05 m cells, origin (−5, −3)
    d[54:66, 40:120] = 0  # y −0.3 … 0.3, x −3 … 1
    d[53, 40:121] = 100
    d[66, 40:121] = 100
    d[53:67, 120] = 100
    d[53, 112:118] = -1  # the gap, x 0.6 … 0.9
    d[39:54, 109] = 100  # the pocket's walls, x 0.45 … 1.0, y −1.05 … −0.35
    d[39:54, 120] = 100
    d[39, 109:121] = 100
    return OccupancyGrid(0.05, -5.0, -3.0, d)


def test_the_tour_takes_the_pocket_at_hand_before_the_larger_room_further_off() -> None:
    plan = plan_views(corridor(), Pose2D(-1.0, 0.0, 0.0), P)  # 2 m from either
    greedy = plan.views[0]
    assert greedy.x_m < -2.0  # the room's views score best
    # (a gain of 40 at least: the views from where the robot stands see a little of the room)
    first = tour_view(plan, 40, 6, 10.0, 0.0)
    assert first is not None and first.x_m > 0.4 and first.gain >= 40  # the pocket's
    assert tour_view(plan, 40, 6, 10.0, 1e3) == greedy  # a detour that small: the best score
    assert tour_view(plan, 40, 1, 10.0, 0.0) == greedy  # one region: the best score


def test_the_strategy_asks_the_tour_only_for_a_new_goal(monkeypatch) -> None:
    """Six Dijkstras a second cost the step budget (the sweep on 9a620fa: 2.4 ms a step
    against 1.5, worst 63 ms); a goal held is kept unless another scores 1.3× better, so the
    tour is asked for a new goal only."""
    import mazebot.explore.nbv_goal as nbv_goal
    from mazebot.runner import RunSpec, run_episode
    from mazebot.world.model import Box, World

    asked: list[int] = []
    real = nbv_goal.tour_view

    def spy(plan, min_gain, regions, sep_s, regret_s):
        asked.append(regions)
        return real(plan, min_gain, regions, sep_s, regret_s)

    monkeypatch.setattr(nbv_goal, "tour_view", spy)
    world = World(3.0, 3.0, (Box(1.5, 1.5, 1.2, 0.3, 0.0),), Pose2D(0.5, 0.5, 0.0), "small")
    run_episode(RunSpec(world, strategy="nbv", mapper="truth", seed=1, time_s=60))
    assert 6 in asked and 1 in asked  # new goals, and goals held
    assert asked.count(6) < asked.count(1)


def test_the_path_search_finds_the_least_open_path_of_every_order() -> None:
    """Held–Karp against every permutation: seeded cases, ties (rounded times) and an
    unreachable pair included."""
    import itertools

    rng = np.random.default_rng(7)
    for case in range(60):
        n = int(rng.integers(1, 8))
        xy = rng.uniform(0.0, 60.0, (n, 2))
        between = np.hypot(xy[:, None, 0] - xy[None, :, 0], xy[:, None, 1] - xy[None, :, 1])
        start = rng.uniform(5.0, 60.0, n)
        if case % 3 == 0:
            between, start = np.round(between), np.round(start)
        if case % 7 == 0 and n > 2:
            between[0, 1] = between[1, 0] = 1e6
        want = np.full(n, np.inf)
        for perm in itertools.permutations(range(n)):
            total = start[perm[0]] + sum(between[a, b] for a, b in itertools.pairwise(perm))
            want[perm[0]] = min(want[perm[0]], total)
        np.testing.assert_allclose(best_path_by_first(start, between), want, rtol=1e-12)
