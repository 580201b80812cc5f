"""Which view `nbv` drives to next, from a fresh plan: a pure function of the plan and the goal.

- a new goal (none held): the tour's first stop (`mazebot.explore.nbv_tour`: the best score,
  unless starting there costs a detour back), else the best-scored view;
- a goal bumped on the way (`retry`): kept while a route round the contact still reaches it
  with gain enough (corridors 4: a press five cells short of the goal sent the robot 130 s
  away and back), else given up (the caller penalises it) for the new goal;
- a goal held: scored afresh (it may have left the plan's best 40) and kept unless the new
  goal scores `switch_gain` times better. The tour is not asked here: its Dijkstras would
  rarely change a goal held and cost every re-plan.
"""

from __future__ import annotations

from dataclasses import dataclass

from mazebot.explore.config import NbvConfig
from mazebot.explore.nbv_plan import PlanParams, View, ViewPlan
from mazebot.explore.nbv_tour import tour_view


@dataclass(frozen=True, slots=True)
class GoalChoice:
    """The goal to drive to, and whether the bumped goal (`retry`) was given up."""

    view: View
    retry_failed: bool


def choose_goal(
    plan: ViewPlan,
    views: list[View],
    params: PlanParams,
    cfg: NbvConfig,
    held: View | None,
    retry: View | None,
) -> GoalChoice:
    """`views`: the plan's views with gain enough, best first (not empty); `held`: the goal
    being driven to (None when there is none); `retry`: a goal bumped on the way."""
    if retry is not None:
        again = plan.view_at(retry.x_m, retry.y_m, params)
        if again is not None and again.gain >= cfg.min_gain_cells:
            return GoalChoice(again, False)  # kept: no tour needed
    regions = cfg.tour_regions if held is None else 1
    best = tour_view(plan, cfg.min_gain_cells, regions, cfg.tour_sep_s, cfg.tour_regret_s)
    best = best or views[0]
    if retry is not None:
        return GoalChoice(best, True)
    if held is not None:
        now = plan.view_at(held.x_m, held.y_m, params)
        if (
            now is not None
            and now.gain >= cfg.min_gain_cells
            and best.score < cfg.switch_gain * now.score
        ):
            return GoalChoice(now, False)
    return GoalChoice(best, False)
