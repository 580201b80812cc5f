"""Strategy parameters, one typed section per strategy (owned by mazebot.explore).

`GridConfig` defaults are the report's numbers (team 27, §3.1.2.1, §3.2.2 and appendix A);
docs/strategies.md lists each with its source.
"""

from __future__ import annotations

import math
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field


class WanderConfig(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)

    speed_mps: float = Field(0.2, gt=0, description="cruise speed, m/s")
    turn_rate_radps: float = Field(0.8, gt=0, description="turning rate when blocked, rad/s")
    clearance_m: float = Field(0.6, gt=0, description="front range under which it turns, m")
    contact_memory_s: float = Field(
        10.0,
        ge=0,
        description="contacts this recent (the obstacle memory's) in the way of the next "
        "clearance_m straight ahead make it turn too, s (0: the bumpers alone)",
    )


class GridConfig(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)

    grid_size: int = Field(20, ge=3, description="perception grid side, cells (Grid_Size)")
    cell_m: float = Field(0.5, gt=0, description="perception cell side, m (10 m / 20)")
    pose_source: Literal["odom", "map"] = Field(
        "odom", description="odom: the report's odometry; map: the mapper's pose"
    )
    min_dist_m: float = Field(0.7, gt=0, description="front blocked under this, m (min_dist)")
    front_half_angle_deg: float = Field(12.5, gt=0, description="front window ±, deg (25°)")
    side_inner_deg: float = Field(17.5, ge=0, description="side windows start, deg")
    side_outer_deg: float = Field(30.0, gt=0, description="side windows end, deg")
    lin_fast_mps: float = Field(0.2, gt=0, description="default_lin in the open, m/s")
    lin_mid_mps: float = Field(0.15, gt=0, description="default_lin when all-min < mid, m/s")
    lin_slow_mps: float = Field(0.1, gt=0, description="default_lin when all-min < slow, m/s")
    mid_below_m: float = Field(0.8, gt=0, description="all-min distance for the mid speed, m")
    slow_below_m: float = Field(0.55, gt=0, description="all-min distance for the slow speed, m")
    bumper_lin_mps: float = Field(0.15, gt=0, description="speed of bumper maneuvers, m/s")
    turn_radps: float = Field(math.pi / 3, gt=0, description="search rotation (default_ang)")
    scan_radps: float = Field(math.pi / 6, gt=0, description="360° scan rotation (scan_ang)")
    avoid_radps: float = Field(math.pi / 12, ge=0, description="wall-avoidance correction")
    avoid_both_factor: float = Field(
        1.7, gt=0, description="no correction when both sides < factor × min_dist"
    )
    revisit_go: int = Field(3, ge=1, description="go on in a cell visited this often")
    flip_visits: int = Field(4, ge=2, description="a cell reaching this flips the rotation")
    max_visits: int = Field(7, ge=2, description="visit counter cap (grey 128+20k ≤ 255)")
    stuck_s: float = Field(20.0, gt=0, description="in one cell this long → neighbours blocked")
    first_scan_s: float = Field(150.0, ge=0, description="no 360° scan before, s")
    scan_every_s: float = Field(150.0, gt=0, description="a scan at least this often, s")
    scan_spacing_m: float = Field(1.8, gt=0, description="a scan when this far from all, m")
    center_back_s: float = Field(2.0, gt=0, description="centre bump: back up, s")
    side_back_s: float = Field(1.5, gt=0, description="side bump: back up, s")
    side_turn_s: float = Field(0.5, ge=0, description="side bump: backward turn away, s")
    side_forward_s: float = Field(1.0, ge=0, description="side bump: forward, s")


class WallConfig(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)

    target_m: float = Field(0.5, gt=0, description="centre-to-wall distance kept on the right, m")
    speed_mps: float = Field(0.2, gt=0, description="cruise speed (the governor slows it), m/s")
    turn_radps: float = Field(0.8, gt=0, description="turning rate in place, rad/s")
    k_dist: float = Field(2.0, ge=0, description="yaw rate per metre of distance error")
    k_bearing: float = Field(1.2, ge=0, description="yaw rate per radian of bearing error")
    max_radps: float = Field(0.9, gt=0, description="left yaw-rate limit while following, rad/s")
    max_right_radps: float = Field(
        0.45, gt=0, description="right yaw-rate limit while following (no tight spins), rad/s"
    )
    front_stop_m: float = Field(0.55, gt=0, description="corridor length that must be clear, m")
    side_margin_m: float = Field(0.02, ge=0, description="corridor half-width beyond radius, m")
    lookahead_s: float = Field(1.0, gt=0, description="heading wanted = yaw rate × this, s")
    lost_m: float = Field(1.0, gt=0, description="no wall on the right within this: lost, m")
    search_radius_m: float = Field(0.6, gt=0, description="arc radius when looking for a wall")
    progress_m: float = Field(0.3, gt=0, description="progress test: move this far…")
    progress_window_s: float = Field(10.0, gt=0, description="…within this long, else escape")
    escape_s: float = Field(4.0, gt=0, description="escape: longest turn towards open space, s")
    leave_m: float = Field(0.8, gt=0, description="escape: then go straight this far, m")
    bump_back_s: float = Field(1.0, ge=0, description="after a bump: back off this long, s")
    bump_turn_s: float = Field(1.0, ge=0, description="…then turn left this long, s")
    bump_memory_s: float = Field(120.0, ge=0, description="contact points kept as obstacles, s")
    loop_s: float = Field(90.0, gt=0, description="back where it was this long ago: leave wall")


class FrontierConfig(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)

    speed_mps: float = Field(0.25, gt=0, description="cruise speed asked for (governor caps), m/s")
    turn_radps: float = Field(1.0, gt=0, description="turn-in-place rate, rad/s")
    look_radps: float = Field(0.8, gt=0, description="rotation rate of a 360° look, rad/s")
    inflation_m: float = Field(0.19, gt=0, description="lethal distance centre→obstacle, m")
    comfort_m: float = Field(0.45, gt=0, description="paths prefer this clearance, m")
    wall_penalty: float = Field(8.0, ge=0, description="extra cost per metre near walls")
    unknown_ok_m: float = Field(0.55, ge=0, description="unknown space passable this near, m")
    min_frontier_cells: int = Field(3, ge=1, description="smaller frontiers are ignored")
    size_gain: float = Field(0.3, ge=0, description="cost bonus per metre of frontier")
    turn_cost_m: float = Field(0.3, ge=0, description="cost per radian of heading change, m")
    replan_s: float = Field(1.0, gt=0, description="re-plan period, s")
    lookahead_m: float = Field(0.25, gt=0, description="pure-pursuit lookahead, m")
    goal_tolerance_m: float = Field(0.2, gt=0, description="goal reached within, m")
    progress_timeout_s: float = Field(12.0, gt=0, description="no progress → blacklist, s")
    blacklist_radius_m: float = Field(0.4, gt=0, description="blacklisted area radius, m")
    blacklist_s: float = Field(90.0, gt=0, description="how long a goal stays blacklisted, s")
    backup_s: float = Field(1.0, gt=0, description="backing off after a bump, s")
    retries: int = Field(3, ge=0, description="times all failed frontiers are tried again")


class NbvConfig(BaseModel):
    """`nbv`: next-best-view exploration (information discounted by the time to get it)."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    fast_mps: float = Field(0.25, gt=0, description="speed asked for where the rule allows, m/s")
    slow_mps: float = Field(0.10, gt=0, description="speed asked for near obstacles, m/s")
    turn_radps: float = Field(1.2, gt=0, description="turn-in-place rate, rad/s")
    look_radps: float = Field(1.2, gt=0, description="rotation rate of a look around, rad/s")
    tight_m: float = Field(0.23, gt=0, description="below this a cell is a squeeze, m")
    tight_cost: float = Field(4.0, ge=1, description="cost factor of a squeeze (only way in)")
    fast_m: float = Field(0.49, gt=0, description="centre clearance (known) for the top speed, m")
    fast_unknown_m: float = Field(
        0.49, gt=0, description="centre clearance from unknown cells for the top speed, m"
    )
    fast_ahead_m: float = Field(
        0.15,
        ge=0,
        description="route ahead that must lie in the fast zone for the top speed, m (what "
        "comes nearer is the governor's: it brakes along the arc it drives)",
    )
    comfort_m: float = Field(0.42, gt=0, description="routes prefer this centre clearance, m")
    comfort_penalty: float = Field(1.5, ge=0, description="extra cost fraction at the lethal edge")
    view_range_m: float = Field(4.0, gt=0, description="range counted for information gain, m")
    view_step_m: float = Field(0.2, gt=0, description="lattice of candidate viewpoints, m")
    rays: int = Field(72, ge=8, description="rays per candidate viewpoint")
    min_gain_cells: int = Field(10, ge=1, description="a view must reveal this many cells")
    look_s: float = Field(3.0, ge=0, description="time a look at the goal takes, s (scoring)")
    decay_per_s: float = Field(
        0.04, ge=0, description="utility = gain · exp(−decay · time to get there and look), 1/s"
    )
    blind_m: float = Field(0.40, ge=0, description="unknown this near the robot is passable, m")
    replan_s: float = Field(1.0, gt=0, description="re-plan period, s")
    switch_gain: float = Field(1.3, ge=1, description="a new goal must score this much better")
    tour_regions: int = Field(
        6, ge=1, le=7, description="regions the goal's tour orders (1: always the best score)"
    )
    tour_sep_s: float = Field(10.0, gt=0, description="… each this much travel from the rest, s")
    tour_regret_s: float = Field(
        30.0, ge=0, description="… the best score goes first unless it costs this much more, s"
    )
    lookahead_m: float = Field(0.35, gt=0, description="pure-pursuit lookahead, m")
    tight_turn_rad: float = Field(
        0.6, gt=0, description="near obstacles: heading error above which it turns on the spot"
    )
    contact_memory_s: float = Field(
        60.0, gt=0, description="a bump's contact points are planned round this long, s"
    )
    blocked_memory_s: float = Field(
        15.0,
        gt=0,
        description="… a press only shown (the governor's `blocked`: nothing touched) this "
        "long, s (a gap it refused once is tried again soon; twice: `refusal_hold_s`)",
    )
    guard_memory_s: float = Field(
        20.0, ge=0, description="scan returns kept for steering clear beside the view, s"
    )
    guard_edge_m: float = Field(
        0.04, ge=0, description="the arc keeps the edge this far from remembered returns, m"
    )
    guard_map_edge_m: float = Field(
        0.005, ge=0, description="… and from occupied map cells (less half their diagonal), m"
    )
    guard_unseen_edge_m: float = Field(
        0.01,
        ge=0,
        description="… and from unknown cells no beam crossed lately (less half their diagonal), m",
    )
    goal_tolerance_m: float = Field(0.15, gt=0, description="goal reached within, m")
    progress_timeout_s: float = Field(10.0, gt=0, description="no progress → goal penalised, s")
    penalty_radius_m: float = Field(0.3, gt=0, description="penalised area around a failed goal")
    refusal_hold_s: float = Field(
        240.0,
        ge=0,
        description="a place that refused twice is planned round this long (at most), s",
    )
    refusal_same_m: float = Field(
        0.15, gt=0, description="… 'the same place': a press this near an earlier one, m"
    )
    refusal_apart_s: float = Field(
        5.0, ge=0, description="… 'another attempt': more than this after the earlier press, s"
    )
    refusal_window_m: float = Field(
        0.6, gt=0, description="… held until the map changes in a square of this side, m"
    )
    refusal_changed_cells: int = Field(
        6, ge=1, description="… by this many cells turning known or changing class"
    )
    penalty_s: float = Field(40.0, gt=0, description="how long a failed goal scores a tenth, s")
    backup_s: float = Field(1.0, gt=0, description="backing off after a bump, s")
    pin_window_s: float = Field(
        3.0, gt=0, description="a bump this soon after the last, where it was, means pinned, s"
    )
    pin_move_m: float = Field(0.04, gt=0, description="… 'where it was': moved less than, m")
    escape_reach_m: float = Field(
        0.45, gt=0, description="pinned: face away from what is this near the centre, m"
    )
    escape_m: float = Field(0.12, gt=0, description="… then drive out this far, m")
    escape_s: float = Field(5.0, gt=0, description="… giving up on the escape after, s")
    dud_looks: int = Field(
        2, ge=1, description="looks that failed to reveal a cell before it adds no gain"
    )
    dud_reveal_frac: float = Field(
        0.0,
        ge=0,
        le=1,
        description="a look revealing less of its promise: its cells go at once (0: never)",
    )
    fov_half_rad: float = Field(0.45, gt=0, description="half the view counted covered, rad")


class StrategiesConfig(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)

    wander: WanderConfig = WanderConfig()
    grid: GridConfig = GridConfig()
    wall: WallConfig = WallConfig()
    frontier: FrontierConfig = FrontierConfig()
    nbv: NbvConfig = NbvConfig()
