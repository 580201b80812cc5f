"""The goal choice (`mazebot.explore.nbv_goal`): a goal held is kept unless another scores
`switch_gain` times better; a goal bumped on the way is kept while a route reaches it."""

from __future__ import annotations

import numpy as np

from mazebot.explore.config import NbvConfig
from mazebot.explore.nbv_goal import choose_goal
from mazebot.explore.nbv_plan import PlanParams, View, plan_views
from mazebot.mapping.grid import OccupancyGrid
from mazebot.msgs import Pose2D

CFG = NbvConfig()
P = PlanParams.of(CFG, 0.20, 0.45)


def _corridor() -> OccupancyGrid:
    """A known corridor from x = −0.5 to 1.5 m, unknown beyond its right end."""
    d = np.full((100, 100), -1, np.int8)
    d[45:55, 40:80] = 0
    d[44, 38:82] = d[55, 38:82] = 100
    d[44:56, 39] = 100
    return OccupancyGrid(0.05, -2.5, -2.5, d)


def _plan():
    plan = plan_views(_corridor(), Pose2D(0.0, 0.0, 0.0), P)
    views = [v for v in plan.views if v.gain >= CFG.min_gain_cells]
    assert views
    return plan, views


def test_a_new_goal_is_the_best_view_and_a_held_goal_is_kept_unless_beaten() -> None:
    plan, views = _plan()
    new = choose_goal(plan, views, P, CFG, None, None)
    assert not new.retry_failed and new.view.gain >= CFG.min_gain_cells
    second = views[1]  # held: kept, though the best scores more (less than switch_gain times)
    assert second.score < new.view.score < CFG.switch_gain * second.score
    kept = choose_goal(plan, views, P, CFG, second, None)
    assert (kept.view.x_m, kept.view.y_m) == (second.x_m, second.y_m)
    weakest = views[-1]  # held: given up for the best, which scores switch_gain times more
    assert new.view.score >= CFG.switch_gain * weakest.score
    beaten = choose_goal(plan, views, P, CFG, weakest, None)
    assert (beaten.view.x_m, beaten.view.y_m) == (new.view.x_m, new.view.y_m)


def test_a_bumped_goal_is_kept_while_reachable_and_given_up_when_not() -> None:
    plan, views = _plan()
    reachable = views[-1]
    again = choose_goal(plan, views, P, CFG, None, reachable)
    assert not again.retry_failed
    assert (again.view.x_m, again.view.y_m) == (reachable.x_m, reachable.y_m)
    walled_off = View(0.5, 2.0, 500, 10.0, 100.0)  # in unknown space no route reaches
    lost = choose_goal(plan, views, P, CFG, None, walled_off)
    assert lost.retry_failed and (lost.view.x_m, lost.view.y_m) != (0.5, 2.0)
