"""Next-best-view planning (pure) and the `nbv` strategy's behaviour."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mazebot.config import MazebotConfig
from mazebot.explore.nbv_looks import SECTORS, LookLedger
from mazebot.explore.nbv_motion import sweep_angle
from mazebot.explore.nbv_plan import PlanParams, View, plan_views
from mazebot.mapping.grid import OccupancyGrid
from mazebot.msgs import Observation, Odometry, Pose2D
from mazebot.plugins import make_strategy
from mazebot.runner import RunSpec, run_episode
from mazebot.world.model import Box, World

P = PlanParams(lethal_m=0.20, tight_m=0.23, tight_cost=4.0, fast_m=0.49, fast_unknown_m=0.49, comfort_m=0.5, comfort_penalty=4.0, fast_mps=0.25,
               slow_mps=0.1, view_range_m=4.0, min_range_m=0.45, view_step_m=0.2, rays=72,
               look_s=3.0, decay_per_s=0.05, blind_m=0.4)  # fmt: skip


def room(width_cells: int, open_right: bool = True) -> OccupancyGrid:
    """A known free corridor `width_cells` wide from x = −0.5 to 1.5 m, unknown beyond its
    right end when `open_right`, walls along both sides."""
    d = np.full((100, 100), -1, np.int8)
    lo, hi = 50 - width_cells // 2, 50 + width_cells - width_cells // 2
    d[lo:hi, 40:80] = 0
    d[lo - 1, 38:82] = 100
    d[hi, 38:82] = 100
    d[lo - 1 : hi + 1, 39] = 100
    if not open_right:
        d[lo - 1 : hi + 1, 80] = 100
    return OccupancyGrid(0.05, -2.5, -2.5, d)


def test_best_view_looks_into_the_unknown_end() -> None:
    plan = plan_views(room(20), Pose2D(0.0, 0.0, 0.0), P)
    assert plan.views and plan.views[0].x_m > 1.0
    path = plan.path_to(plan.views[0].x_m, plan.views[0].y_m)
    assert path and all(plan.obstacle_clearance_at(x, y) >= P.lethal_m for x, y in path)


def test_a_closed_known_room_offers_no_view() -> None:
    plan = plan_views(room(20, open_right=False), Pose2D(0.0, 0.0, 0.0), P)
    assert all(v.gain < 10 for v in plan.views)


def test_wide_passages_are_fast_narrow_ones_slow() -> None:
    wide = plan_views(room(24, open_right=False), Pose2D(0.0, 0.0, 0.0), P)
    narrow = plan_views(room(12, open_right=False), Pose2D(0.0, 0.0, 0.0), P)
    # 0.9 m along the middle: at 0.25 m/s where the edge clears everything by > 0.25 m + margin
    t_wide = wide.travel_s[wide._rc(0.9, 0.0)]
    t_narrow = narrow.travel_s[narrow._rc(0.9, 0.0)]
    assert t_wide < 0.9 / 0.25 * 1.2
    assert t_narrow > 0.9 / 0.1 * 0.95


def test_a_gap_narrower_than_the_robot_is_not_planned_through() -> None:
    g = room(20, open_right=False)
    d = g.data.copy()
    d[40:60, 60] = 100  # a wall across the corridor at x = 0.525 m with a 0.3 m opening
    d[47:53, 60] = 0
    plan = plan_views(OccupancyGrid(g.resolution_m, g.origin_x_m, g.origin_y_m, d),
                      Pose2D(0.0, 0.0, 0.0), P)  # fmt: skip
    assert not math.isfinite(plan.travel_s[plan._rc(1.0, 0.0)])


def test_sweep_turns_the_shorter_way_and_only_as_far_as_needed() -> None:
    gains = np.zeros(72)
    assert sweep_angle(gains, 0.0, 0.45) == 0.0
    gains[18] = 5  # unknown at +90°
    assert sweep_angle(gains, 0.0, 0.45) == pytest.approx(math.pi / 2 - 0.45, abs=1e-6)
    gains[:] = 0
    gains[54] = 5  # at −90°: turn right
    assert sweep_angle(gains, 0.0, 0.45) == pytest.approx(-(math.pi / 2 - 0.45), abs=1e-6)
    gains[2] = 5  # +10° is in view already; −90° still needs the right turn
    assert sweep_angle(gains, 0.0, 0.45) < 0


def _obs(t: float, bumpers: tuple[bool, bool, bool] = (False, False, False)) -> Observation:
    return Observation(t, Odometry(t, Pose2D()), None, False, bumpers, Pose2D())


def test_strategy_starts_with_a_look_and_backs_off_after_a_bump() -> None:
    s = make_strategy("nbv", MazebotConfig(), np.random.default_rng(0))
    out = s.step(_obs(0.0), room(20), 0.0)
    assert out.status == "scanning" and out.twist.angular_z > 0 and out.twist.linear_x == 0
    out = s.step(_obs(5.0, (False, True, False)), room(20), 5.0)
    assert out.status == "bumper" and out.twist.linear_x < 0
    assert out.telemetry["bumps"] == 3  # an arc over the centre bumper


def _obs_at(t: float, x: float, bumpers: tuple[bool, bool, bool]) -> Observation:
    return Observation(t, Odometry(t, Pose2D(x, 0.0, 0.0)), None, False, bumpers, Pose2D(x, 0.0))


def test_a_press_still_held_after_a_back_off_that_moved_is_not_backed_off_again() -> None:
    """A stuck bumper: backing off once moved the robot away, yet the bumper stays pressed;
    backing on would drive blind into whatever is behind. Released and pressed again, or
    held where the back-off began (pinned), it backs off again."""
    s = make_strategy("nbv", MazebotConfig(), np.random.default_rng(0))
    s.step(_obs(0.0), room(20), 0.0)
    held = (False, True, False)
    assert s.step(_obs_at(5.0, 0.0, held), room(20), 5.0).twist.linear_x < 0
    out = s.step(_obs_at(6.0, -0.1, held), room(20), 6.0)  # backed 0.1 m, still pressed
    assert out.status != "bumper" and out.twist.linear_x >= 0
    assert s.step(_obs_at(7.5, -0.1, held), room(20), 7.5).twist.linear_x >= 0
    s.step(_obs_at(8.0, -0.1, (False, False, False)), room(20), 8.0)  # released
    assert s.step(_obs_at(9.0, -0.1, held), room(20), 9.0).twist.linear_x < 0  # a new press


def test_a_press_held_where_the_back_off_began_backs_off_again() -> None:
    s = make_strategy("nbv", MazebotConfig(), np.random.default_rng(0))
    s.step(_obs(0.0), room(20), 0.0)
    held = (False, True, False)
    s.step(_obs_at(5.0, 0.0, held), room(20), 5.0)
    out = s.step(_obs_at(6.0, -0.01, held), room(20), 6.0)  # the back-off went nowhere
    assert out.status == "bumper"


def test_explores_a_small_maze_completely_and_says_done() -> None:
    world = World(3.0, 3.0, (Box(1.5, 1.5, 1.2, 0.3, 0.0),), Pose2D(0.5, 0.5, 0.0), "small")
    r = run_episode(RunSpec(world, strategy="nbv", mapper="truth", seed=1, time_s=300))
    assert r.end_reason == "done"
    assert r.measures["coverage"] >= 0.99
    assert r.measures["collisions"] == 0
    assert r.measures["violations"] == 0


def test_gain_cells_are_the_cells_the_gain_counts_and_dud_cells_count_nothing() -> None:
    g = room(20)
    plan = plan_views(g, Pose2D(0.0, 0.0, 0.0), P)
    best = plan.views[0]
    cells = plan.gain_cells(Pose2D(best.x_m, best.y_m, 0.0), P)
    assert len(cells) == best.gain == int(plan.ray_gains(Pose2D(best.x_m, best.y_m, 0.0), P).sum())
    held = plan.view_at(best.x_m, best.y_m, P)
    assert held is not None and held.gain == best.gain
    assert held.score == pytest.approx(best.score)
    # looks that did not reveal those cells from any side: no view promises them any more
    every_side = np.column_stack([cells, np.full(len(cells), float((1 << SECTORS) - 1))])
    dud = plan_views(g, Pose2D(0.0, 0.0, 0.0), P, dud=every_side)
    assert all(v.gain < best.gain for v in dud.views)


def test_cells_a_look_did_not_reveal_are_given_up_then_retried_once_before_done() -> None:
    """A look that revealed nothing of its promise: those cells stop attracting views; when
    nothing else is left they get one more chance, and a second failure is final."""
    g = room(20)
    plan = plan_views(g, Pose2D(0.0, 0.0, 0.0), P)
    cells = plan.gain_cells(Pose2D(plan.views[0].x_m, plan.views[0].y_m, 0.0), P)
    ledger = LookLedger(2, 0.1)
    ledger.promise(cells, (plan.views[0].x_m, plan.views[0].y_m))
    ledger.settle(g)  # the map did not change: nothing revealed
    assert len(ledger.dud) >= len(cells) and len(ledger.promised) == 0
    assert ledger.retry() and len(ledger.dud) == 0
    assert not ledger.retry()  # once per run
    ledger.promise(cells, (plan.views[0].x_m, plan.views[0].y_m))
    ledger.settle(g)
    assert len(ledger.dud) >= len(cells)


def test_a_look_that_revealed_most_of_its_promise_gives_up_nothing_at_once() -> None:
    g = room(20)
    plan = plan_views(g, Pose2D(0.0, 0.0, 0.0), P)
    cells = plan.gain_cells(Pose2D(plan.views[0].x_m, plan.views[0].y_m, 0.0), P)
    seen = g.data.copy()
    res = g.resolution_m
    for x, y in cells[: len(cells) // 2]:  # half of them revealed
        seen[int((y - g.origin_y_m) // res), int((x - g.origin_x_m) // res)] = 0
    ledger = LookLedger(2, 0.1)
    ledger.promise(cells, (plan.views[0].x_m, plan.views[0].y_m))
    ledger.settle(OccupancyGrid(res, g.origin_x_m, g.origin_y_m, seen))
    assert len(ledger.dud) == 0  # one failed look each: not yet given up


def test_cells_given_up_from_one_side_still_count_from_another() -> None:
    """Spiral 11: a look through a gap in the map's wall from the ring outside revealed
    nothing; the ring's cells must still draw the robot to views from inside the ring."""
    d = np.zeros((100, 100), np.int8)  # known free
    d[47:53, 47:53] = -1  # an unknown block of 6 x 6 cells round (0, 0)
    g = OccupancyGrid(0.05, -2.5, -2.5, d)
    west, east, north, near_west = (-1.0, 0.025), (1.0, 0.025), (0.025, 1.0), (-1.0, -0.55)
    before = plan_views(g, Pose2D(*west), P)
    cells = before.gain_cells(Pose2D(*west), P)
    assert len(cells) > 15
    ledger = LookLedger(2, 0.0)
    for _ in range(2):  # two looks from the west, nothing revealed
        ledger.promise(cells, west)
        ledger.settle(g)
    assert len(ledger.dud) == len(cells)
    after = plan_views(g, Pose2D(*west), P, dud=ledger.dud)

    def gain(plan, xy: tuple[float, float]) -> int:
        return int(plan.ray_gains(Pose2D(*xy), P).sum())

    given_up = {(round(x, 3), round(y, 3)) for x, y in cells}
    others = [c for c in before.gain_cells(Pose2D(*near_west), P)
              if (round(c[0], 3), round(c[1], 3)) not in given_up]  # fmt: skip
    assert gain(after, west) == 0  # the same side
    assert gain(after, near_west) == len(others) < gain(before, near_west)  # 29° off it
    for side in (east, north):  # other sides count as before
        assert gain(after, side) == gain(before, side) > 15
    one = LookLedger(2, 0.0)
    one.promise(cells, west)
    one.settle(g)
    assert len(one.dud) == 0  # one failed look is not yet given up


def test_unseen_unknown_cells_are_not_passable_even_in_the_blind_ring() -> None:
    data = np.zeros((60, 60), np.int8)
    data[:, 33:] = -1  # unknown from 0.15 m to the right of the robot
    grid = OccupancyGrid(0.05, -1.5, -1.5, data)
    near = plan_views(grid, Pose2D(), P)  # the blind ring is passable (never seeable)
    rc = near._rc(0.33, 0.01)
    assert rc is not None and np.isfinite(near.travel_s[rc])
    unseen = np.array([[0.325 + 0.05 * i, 0.025 * j] for i in range(3) for j in range(-9, 10)])
    plan = plan_views(grid, Pose2D(), P, unseen=unseen)
    assert not np.isfinite(plan.travel_s[rc])


def test_routes_keep_the_arc_guards_distance_from_unseen_cells() -> None:
    # known free all round; one unseen cell at (0.425, 0.025): a route cell 0.21 m from it is
    # passable by the lethal distance (0.20 m) but not by the guard's (radius + half a
    # diagonal + 1 cm = 0.2234 m) — planning by the guard's number means the guard never
    # refuses a route the planner chose (dense 15 turned in place for 350 s between the two)
    grid = OccupancyGrid(0.05, -1.5, -1.5, np.zeros((60, 60), np.int8))
    unseen = np.array([[0.425, 0.025]])
    keep = 0.178 + 0.05 * math.sqrt(0.5) + 0.01
    lethal_only = plan_views(grid, Pose2D(), P, unseen=unseen)
    guarded = plan_views(grid, Pose2D(), P, unseen=unseen, unseen_m=keep)
    rc = lethal_only._rc(0.215, 0.025)  # the cell centred 0.21 m from the unseen one
    assert rc is not None
    assert np.isfinite(lethal_only.travel_s[rc]) and not np.isfinite(guarded.travel_s[rc])
    far = guarded._rc(0.175, 0.025)  # 0.25 m off: passable both ways
    assert far is not None and np.isfinite(guarded.travel_s[far])
    # where the robot already stands nearer than the guard's distance, cells at least as far
    # as its own stay passable: the way out is a route
    here = Pose2D(0.21, 0.03)  # its cell (0.225, 0.025) is 0.20 m from the unseen one
    out = plan_views(grid, here, P, unseen=unseen, unseen_m=keep)
    away = out._rc(0.075, 0.025)  # 0.35 m off
    assert away is not None and np.isfinite(out.travel_s[away])


def test_the_view_kernel_gets_c_ordered_cells_with_many_candidates_or_one(monkeypatch) -> None:
    """argwhere's cells are F-ordered, one cell's are C- and F-ordered: passed on as they come,
    numba would compile the kernel a second time in the middle of a run."""
    import mazebot.explore.nbv_plan as nbv_plan

    got: list[np.ndarray] = []
    kernel = nbv_plan.view_gains

    def spy(state, dud_bits, cells, *rest):
        assert dud_bits.dtype == np.int64 and dud_bits.flags.c_contiguous
        got.append(cells)
        return kernel(state, dud_bits, cells, *rest)

    monkeypatch.setattr(nbv_plan, "view_gains", spy)
    plan_views(room(20), Pose2D(0.0, 0.0, 0.0), P)
    one = np.full((100, 100), -1, np.int8)
    one[50, 50] = 0  # the robot's own cell is the one candidate
    plan_views(OccupancyGrid(0.05, -2.5, -2.5, one), Pose2D(0.025, 0.025, 0.0), P)
    assert len(got) == 2 and len(got[0]) > 1 and len(got[1]) == 1
    assert all(c.flags.c_contiguous and c.dtype == np.int64 for c in got)


def test_a_look_short_of_its_view_promises_the_views_cells_so_it_is_not_chosen_forever() -> None:
    """Random 45: the robot came within `goal_tolerance_m` of a view behind a box corner it
    could not pass, looked from where it stood (which saw none of the view's cells) and,
    since that look promised nothing, picked the same view again: 9 arrivals in 90 s. The
    look now promises the view's cells too; two such looks give them up from that side (the
    old look gave up only its own cells: the view still promised 118)."""
    s = make_strategy("nbv", MazebotConfig(), np.random.default_rng(0))
    g = room(20)
    plan = plan_views(g, Pose2D(0.0, 0.0, 0.0), s.params)
    view = plan.views[0]
    here = Pose2D(view.x_m - 0.14, view.y_m, 0.0)  # within the tolerance, short of the view
    seen_here = {tuple(c) for c in plan.gain_cells(here, s.params).round(3)}
    only_there = [
        c for c in plan.gain_cells(Pose2D(view.x_m, view.y_m, 0.0), s.params)
        if tuple(c.round(3)) not in seen_here
    ]  # fmt: skip
    assert len(only_there) >= 5
    obs = Observation(9.0, Odometry(9.0, here), None, False, (False,) * 3, here)
    for _ in range(2):  # two arrivals, nothing revealed
        s._arrive(obs, g, plan, view, 9.0)
        s.looks.settle(g)
    after = plan_views(g, Pose2D(0.0, 0.0, 0.0), s.params, dud=s.looks.dud)
    held = after.view_at(view.x_m, view.y_m, s.params)
    assert held is not None and held.gain < s.cfg.min_gain_cells  # not worth going to


def test_top_speed_needs_only_the_route_just_ahead_in_the_fast_zone() -> None:
    """The top speed is asked for where the robot and the next `fast_ahead_m` (0.15 m) of
    route lie in the fast zone; a wall end 0.40 m beside the route 0.75 m ahead is the
    governor's to brake for (with 0.5 m of route checked, as before, it drove 0.1 m/s here:
    random 3 drove a third of the route the rule allowed fast that slowly)."""
    s = make_strategy("nbv", MazebotConfig(), np.random.default_rng(0))
    d = np.zeros((100, 100), np.int8)  # known free, 5 m square, centre (0, 0)
    d[0, :] = d[-1, :] = d[:, 0] = d[:, -1] = 100
    d[58:70, 65] = 100  # x = 0.75 m, y = 0.40-1.0 m: a wall end beside the route ahead
    g = OccupancyGrid(0.05, -2.5, -2.5, d)
    pose = Pose2D(0.025, 0.025, 0.0)
    plan = plan_views(g, pose, s.params)
    assert plan.clearance_at(0.525, 0.025) < s.cfg.fast_m <= plan.clearance_at(0.225, 0.025)
    s.mode, s.plan = "go", plan
    s.goal = View(1.525, 0.025, 100, 10.0, 50.0)
    s.path = [(0.025 + 0.05 * i, 0.025) for i in range(31)]
    s.best_dist_m, s.progress_t_s = 10.0, 9.0
    obs = Observation(10.0, Odometry(10.0, pose), None, False, (False,) * 3, pose)
    twist = s._follow(obs, g, 10.0)
    assert twist.linear_x == pytest.approx(s.cfg.fast_mps)
    slow = make_strategy("nbv", MazebotConfig.model_validate(
        {"strategies": {"nbv": {"fast_ahead_m": 0.5}}}), np.random.default_rng(0))  # fmt: skip
    slow.mode, slow.plan, slow.goal, slow.path = "go", plan, s.goal, s.path
    slow.best_dist_m, slow.progress_t_s = 10.0, 9.0
    assert slow._follow(obs, g, 10.0).linear_x == pytest.approx(slow.cfg.slow_mps)


def test_near_walls_a_moderate_heading_error_is_steered_out_while_rolling() -> None:
    """In a 0.6 m corridor (a squeeze: under `comfort_m`) a heading error of 0.5 rad is
    steered out while driving; above `tight_turn_rad` (0.6) it turns on the spot. At 0.35
    rad, as before, every such bend stopped the robot to turn (random 5: 61 turns on the spot
    while following routes, 48 of them under 30°, 0.8 s each)."""
    g = room(12)
    pose = Pose2D(0.0, 0.0, -0.5)
    obs = Observation(10.0, Odometry(10.0, pose), None, False, (False,) * 3, pose)
    path = [(0.05 * i, 0.0) for i in range(29)]
    outs = []
    for turn_rad in (None, 0.35):
        over = {} if turn_rad is None else {"tight_turn_rad": turn_rad}
        cfg = MazebotConfig.model_validate({"strategies": {"nbv": over}})
        s = make_strategy("nbv", cfg, np.random.default_rng(0))
        plan = plan_views(g, pose, s.params)
        assert plan.obstacle_clearance_at(0.0, 0.0) < s.cfg.comfort_m
        s.mode, s.plan, s.goal, s.path = "go", plan, View(1.4, 0.0, 100, 14.0, 50.0), path
        s.best_dist_m, s.progress_t_s = 14.0, 9.0
        outs.append(s._follow(obs, g, 10.0))
    assert outs[0].linear_x > 0.05 and outs[0].angular_z > 0.5
    assert outs[1].linear_x == 0.0 and outs[1].angular_z > 0
