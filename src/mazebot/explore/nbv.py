"""`nbv`: next-best-view exploration — go where the most unknown is in sight per second of travel.

The default strategy. Each `replan_s` it asks `mazebot.explore.nbv_plan` for viewpoints scored by
the unknown cells in sight, discounted by the travel and look time to get them, where travel time comes from a costmap that
knows where the contest allows the top speed (the robot's edge more than 0.25 m plus a margin
from every known obstacle, remembered bump and unknown cell) and keeps routes in the middle of
passages. It

- starts with a full look around (the Kinect sees 60°);
- follows the route with pure pursuit, at the top speed only where its cell and the next
  `fast_ahead_m` of route are fast (the governor brakes for the rest); turns in place when the
  route lies more than `tight_turn_rad` (near walls) or 0.6 rad (in the open) off the heading;
- on arrival sweeps only the arc of directions in which unknown cells are in sight, turning the
  shorter way (fast in-place turns at `look_radps`);
- keeps its goal (scored afresh each plan, even when it left the best 40) unless another scores
  `switch_gain` times better;
- after a bump remembers the contact point as an obstacle, backs off and penalises the goal
  (once per press: a bumper still pressed after a back-off that moved the robot is stuck or
  beside a wall, and backing on drives blind, `_new_press`); a
  goal without progress for `progress_timeout_s` is penalised too. Penalised views score a tenth
  for `penalty_s`: tried again later, from elsewhere, never dropped while the robot still fits;
- when pinned (a second bump where the first one was: backing off went nowhere, the governor
  refusing motion both ways) turns to face away from everything near and drives out
  (`mazebot.explore.nbv_escape`);
- stops expecting cells that its looks promised and did not reveal (`mazebot.explore.nbv_looks`),
  and tries them once more before "done";
- lets the arc guard come as near as the planned route's own clearance, so that a gap the
  planner chose (0.42 m wide) is entered rather than refused at its mouth;
- says "done" when no reachable view would reveal `min_gain_cells` unknown cells, with the
  contacts forgotten (they are kept `contact_memory_s` anyway: a bump in a narrow gap must not
  close the way in), after one more full look confirmed it;
- steers clear of what it saw: no cutting round a wall end (`mazebot.explore.nbv_motion`), and
  every arc checked against the map, the contacts and the last scans beside the 60° view
  (`mazebot.explore.nbv_guard`).
"""

from __future__ import annotations

import math
from typing import Any, ClassVar

import numpy as np

from mazebot.explore import nbv_rays, nbv_tour
from mazebot.explore.base import StrategyOutput, route_telemetry
from mazebot.explore.bumps import BumpView
from mazebot.explore.config import NbvConfig
from mazebot.explore.nbv_escape import Escape, escape_move, plan_escape, surroundings
from mazebot.explore.nbv_goal import choose_goal
from mazebot.explore.nbv_guard import ArcGuard
from mazebot.explore.nbv_looks import LookLedger
from mazebot.explore.nbv_motion import clear_chord, sweep_angle
from mazebot.explore.nbv_plan import PlanParams, View, ViewPlan, plan_views
from mazebot.explore.nbv_refusals import RefusalLedger
from mazebot.mapping.grid import OccupancyGrid
from mazebot.msgs import Observation, Pose2D, Twist, wrap_angle
from mazebot.obstacle_memory import ObstacleMemory
from mazebot.safety_config import SafetyConfig
from mazebot.sections import LaserConfig, RobotConfig


class NbvExplorer:
    name: ClassVar[str] = "nbv"

    def __init__(
        self,
        config: NbvConfig,
        robot: RobotConfig,
        laser: LaserConfig,
        rng: np.random.Generator,
        pass_m: float = SafetyConfig().map_pass_m,
    ) -> None:
        """`pass_m`: the map's one passability (`safety.map_pass_m`: the governor refuses
        motion nearer to an occupied cell's centre): cells nearer are never planned through."""
        self.cfg = c = config
        self.lethal_m = pass_m
        self.laser = laser
        # bumps as obstacles for a while: a gap must not close for good, nor long for a refusal
        self.contacts = BumpView(
            robot.radius_m, c.contact_memory_s, shown_max_age_s=c.blocked_memory_s
        )
        self.looks = LookLedger(config.dud_looks, config.dud_reveal_frac)
        self.refusals = RefusalLedger(
            robot.radius_m, config.refusal_same_m, config.refusal_apart_s,
            config.refusal_hold_s, config.refusal_window_m, config.refusal_changed_cells,
        )  # fmt: skip
        self.guard = ArcGuard(
            laser, config.guard_memory_s, 4, robot.radius_m + config.guard_edge_m,
            robot.radius_m, robot.radius_m + config.guard_map_edge_m, config.guard_unseen_edge_m,
        )  # fmt: skip
        nbv_rays.compile_ahead()  # no step of the run compiles a kernel
        nbv_tour.compile_ahead()
        self.reset(rng)

    def use_memory(self, memory: ObstacleMemory) -> None:
        """The Brain's obstacle memory for the arc guard and the bumps
        (`mazebot.explore.base.UsesMemory`)."""
        self.guard.use_memory(memory)
        self.contacts.use_memory(memory)

    def reset(self, rng: np.random.Generator) -> None:
        c = self.cfg
        self.params = PlanParams.of(c, self.lethal_m, self.laser.range_min_m)
        self.rng = rng
        self.mode = "look"
        self.turn_left_rad = 2 * math.pi
        self.turn_dir = 1.0
        self.last_yaw: float | None = None
        self.goal: View | None = None
        self.path: list[tuple[float, float]] = []
        self.plan: ViewPlan | None = None
        self.next_plan_s = 0.0
        self.penalised: list[tuple[float, float, float, float]] = []  # x, y, radius, until
        self.contacts.reset()
        self.refusals.reset()
        self.guard.reset()
        self.retry: View | None = None  # a goal bumped on the way: re-planned round, kept
        self.goal_bumps = 0  # bumps on the way to the goal held
        self.backup_until_s = -1.0
        self.last_bump: tuple[float, float, float] | None = None  # t, x, y of the last bump
        self.held_from: tuple[float, float] | None = None  # x, y of a back-off still pressed
        self.escape: Escape | None = None
        self.best_dist_m = math.inf  # least remaining travel to the goal so far, s
        self.progress_t_s = 0.0
        self.looks.reset()
        self.dropped = ""  # why the last goal was given up (telemetry)
        self.confirmed = False  # a full look found nothing more to see

    # -- the state machine ---------------------------------------------------------------
    def step(self, obs: Observation, grid: OccupancyGrid, t_s: float) -> StrategyOutput:
        c = self.cfg
        self.guard.observe(obs, t_s)
        self.contacts.observe(obs, t_s)
        if not any(obs.bumpers):
            self.held_from = None
        elif t_s >= self.backup_until_s and self._new_press(obs):
            self.held_from = (obs.pose.x_m, obs.pose.y_m)
            self.backup_until_s = t_s + c.backup_s
            self.refusals.press(obs.pose, obs.bumpers, grid, t_s)
            self._bumped(t_s)
            if self._pinned(obs, t_s):
                self.backup_until_s = t_s
                self._start_escape(obs, grid, t_s)
        if self.escape is not None:
            twist = self._escaping(obs, grid, t_s)
            if twist is not None:
                return self._out(twist, "bumper")
        if t_s < self.backup_until_s:
            return self._out(Twist(-c.slow_mps, 0.0), "bumper")
        if self.mode == "look":
            twist = self._turning(obs)
            if twist is not None:
                return self._out(twist, "scanning")
            self.mode, self.next_plan_s = "plan", t_s
            self.looks.settle(grid)
        if t_s >= self.next_plan_s or self.mode == "plan":
            self._replan(obs, grid, t_s)
            if self.mode == "done":
                return self._out(Twist(), "done")
            if self.mode == "look":
                return self._out(self._turning(obs) or Twist(), "scanning")
        return self._out(self._follow(obs, grid, t_s), "exploring")

    def _turning(self, obs: Observation) -> Twist | None:
        yaw = obs.pose.yaw_rad
        if self.last_yaw is not None:
            self.turn_left_rad -= abs(wrap_angle(yaw - self.last_yaw))
        self.last_yaw = yaw
        if self.turn_left_rad <= 0.02:
            self.last_yaw = None
            return None
        rate = min(self.cfg.look_radps, max(0.4, 2.0 * self.turn_left_rad))
        return Twist(0.0, self.turn_dir * rate)

    def _start_turn(self, angle_rad: float) -> None:
        self.mode, self.last_yaw = "look", None
        self.turn_left_rad, self.turn_dir = abs(angle_rad), (1.0 if angle_rad >= 0 else -1.0)

    def _replan(self, obs: Observation, grid: OccupancyGrid, t_s: float) -> None:
        c = self.cfg
        self.next_plan_s = t_s + c.replan_s
        self.penalised = [q for q in self.penalised if q[3] > t_s]
        pen = tuple((x, y, r) for x, y, r, _ in self.penalised)
        bumps = self.contacts.points() + self.refusals.points(grid, t_s)
        reach = c.blind_m + self.lethal_m  # the cells that bear on the blind ring's passability
        unseen = self.guard.unseen_near(grid, obs.pose, obs.odom.pose, reach)
        keep = self.guard.unseen_keep_m(grid.resolution_m)
        plan = plan_views(grid, obs.pose, self.params, bumps, pen, self.looks.dud, unseen, keep)
        self.plan = plan
        views = [v for v in plan.views if v.gain >= c.min_gain_cells]
        if not views and bumps:
            # nothing left but perhaps behind a contact: forget the contacts and look again
            self.contacts.forget(t_s)
            self.refusals.reset()
            plan = plan_views(grid, obs.pose, self.params, (), pen, self.looks.dud, unseen, keep)
            self.plan = plan
            views = [v for v in plan.views if v.gain >= c.min_gain_cells]
        if not views and self.looks.retry():
            # before "done": one more try at the cells the looks gave up on
            plan = plan_views(
                grid, obs.pose, self.params, self.contacts.points(), pen, None, unseen, keep
            )
            self.plan = plan
            views = [v for v in plan.views if v.gain >= c.min_gain_cells]
        if not views:
            self.goal, self.path = None, []
            if self.confirmed:
                self.mode = "done"
            else:
                self.confirmed = True
                self._start_turn(2 * math.pi)
            return
        self.confirmed = False
        # a new goal, or the goal bumped on the way or held (`mazebot.explore.nbv_goal`)
        retry, self.retry = self.retry, None
        choice = choose_goal(
            plan, views, self.params, c, self.goal if self.mode == "go" else None, retry
        )
        if choice.retry_failed and retry is not None:
            self._penalise(retry, t_s)  # no route round the contact reaches it
        best = choice.view
        p = obs.pose
        if math.hypot(best.x_m - p.x_m, best.y_m - p.y_m) < c.goal_tolerance_m:
            self._arrive(obs, grid, plan, best, t_s)
            return
        new = (
            self.goal is None
            or math.hypot(best.x_m - self.goal.x_m, best.y_m - self.goal.y_m) > 0.15
        )
        if new and self.goal is not None and self.mode == "go":
            self.dropped = "switched"
        self.goal, self.mode = best, "go"
        self.path = plan.path_to(best.x_m, best.y_m)
        if new:
            self.best_dist_m, self.progress_t_s = math.inf, t_s
            self.goal_bumps = 0 if retry is None else self.goal_bumps

    def _arrive(
        self, obs: Observation, grid: OccupancyGrid, plan: ViewPlan, view: View, t_s: float
    ) -> None:
        """At a viewpoint: sweep the directions with unknown in sight, then don't pick it again
        soon (what it still shows cannot be seen from exactly here). The look promises the
        view's cells as well as the pose's: arrived within `goal_tolerance_m` but short of the
        view, behind a corner that refuses the robot, a look that saw none of them counted
        nothing, and the view was chosen again and again (random 45: 9 arrivals in 90 s)."""
        c, p = self.cfg, obs.pose
        gains, here = plan.rays_from(p, self.params)
        angle = sweep_angle(gains, p.yaw_rad, c.fov_half_rad)
        # the view's cells too: short of it behind a corner, it must not be chosen forever
        there = plan.gain_cells(Pose2D(view.x_m, view.y_m, 0.0), self.params)
        self.looks.promise(np.unique(np.concatenate([here, there]), axis=0), (p.x_m, p.y_m))
        self.penalised.append((view.x_m, view.y_m, c.penalty_radius_m, t_s + c.penalty_s))
        self.goal, self.path = None, []
        if abs(angle) > 0.05:
            self._start_turn(angle)
            return
        self.looks.settle(grid)
        if self._pinned(obs, t_s):
            # arriving again where it stands, with nothing to turn to: the views it can reach
            # are only its own cells (walled in by contacts): forget them and drive out
            self.contacts.forget(t_s)
            self._start_escape(obs, grid, t_s)
        else:
            self.mode = "plan"

    def _follow(self, obs: Observation, grid: OccupancyGrid, t_s: float) -> Twist:
        c, p = self.cfg, obs.pose
        if self.goal is None or not self.path or self.plan is None:
            self.mode = "plan"
            return Twist()
        d_goal = math.hypot(self.goal.x_m - p.x_m, self.goal.y_m - p.y_m)
        # progress = the route's remaining travel time shrinking (a detour may lead away first)
        left_s = self.goal.travel_s
        if left_s < self.best_dist_m - 0.5:
            self.best_dist_m, self.progress_t_s = left_s, t_s
        elif t_s - self.progress_t_s > c.progress_timeout_s:
            self._fail_goal(t_s, "no progress")
            return Twist()
        if d_goal < c.goal_tolerance_m:
            self.mode, self.next_plan_s = "plan", t_s
            return Twist()
        pts = np.asarray(self.path)
        d = np.hypot(pts[:, 0] - p.x_m, pts[:, 1] - p.y_m)
        k = int(np.argmin(d))
        # follow the route closely where it squeezes between obstacles
        plan = self.plan
        c_now = plan.obstacle_clearance_at(p.x_m, p.y_m)
        tight = c_now < c.comfort_m
        ahead = np.flatnonzero(d[k:] >= (0.2 if tight else c.lookahead_m))
        j = k + int(ahead[0]) if len(ahead) else len(pts) - 1
        tx, ty = pts[clear_chord(plan, p.x_m, p.y_m, pts, k, j, c_now, self.lethal_m)]
        err = wrap_angle(math.atan2(ty - p.y_m, tx - p.x_m) - p.yaw_rad)
        if abs(err) > (c.tight_turn_rad if tight else 0.6):
            return Twist(0.0, math.copysign(c.turn_radps, err))
        # top speed only where the robot and the next `fast_ahead_m` of route are fast
        seg = pts[k : k + int(c.fast_ahead_m / plan.res_m) + 1]
        fast = plan.clearance_at(p.x_m, p.y_m) >= c.fast_m - 0.03 and all(
            plan.clearance_at(x, y) >= c.fast_m for x, y in seg
        )
        v = (c.fast_mps if fast and d_goal > 0.4 else c.slow_mps) * max(0.0, math.cos(err))
        w = float(np.clip(2.5 * err, -c.turn_radps, c.turn_radps))
        # never drive into remembered geometry (the map, the contacts, the last scans beside
        # the view: the map may lag or be off): the nearest clear arc, or a turn on the spot
        route = min(plan.obstacle_clearance_at(x, y) for x, y in pts[k : j + 1])
        twist = self.guard.steer(
            obs, grid, self.contacts.array(), Twist(v, w), 0.5, c.turn_radps, err, route
        )
        if self.guard.look_rad is not None:
            # refused by never-seen cells beside the view: a whole turn to face them, then on
            self._start_turn(self.guard.look_rad)
        return twist

    def _new_press(self, obs: Observation) -> bool:
        """Whether a press calls for a back-off: the bumpers were released since the last one
        began, or are still pressed where it began (backing off went nowhere: `_pinned`). A
        press held while the back-off moved the robot is a stuck bumper or a wall alongside, not
        backed off again: backing on drives blind (stuck-bumper random 4, seed 1: 0.5 m back
        into a wall, main c5bf574)."""
        if self.held_from is None:
            return True
        p = obs.pose
        return (
            math.hypot(p.x_m - self.held_from[0], p.y_m - self.held_from[1]) < self.cfg.pin_move_m
        )

    # -- pinned: every motion but turning refused, backing off goes nowhere --------------
    def _pinned(self, obs: Observation, t_s: float) -> bool:
        """A bump soon after the last one, where the robot stood then: backing off did not
        move it (the governor refuses motion toward remembered geometry both ways)."""
        p, last = obs.pose, self.last_bump
        self.last_bump = (t_s, p.x_m, p.y_m)
        if last is None:
            return False
        return (
            t_s - last[0] < self.cfg.pin_window_s
            and math.hypot(p.x_m - last[1], p.y_m - last[2]) < self.cfg.pin_move_m
        )

    def _start_escape(self, obs: Observation, grid: OccupancyGrid, t_s: float) -> None:
        """Face away from everything near (map cells, contacts, remembered returns), then drive
        out `escape_m` (`mazebot.explore.nbv_escape`)."""
        c, p = self.cfg, obs.pose
        near = self.guard.returns_near(obs.odom.pose, c.escape_reach_m)
        pts = surroundings(grid, p, obs.odom.pose, self.contacts.array(), near, c.escape_reach_m)
        self.escape = plan_escape(
            pts, p, obs.bumpers, self.contacts.radius_m, c.escape_reach_m, c.turn_radps,
            t_s + c.escape_s,
        )  # fmt: skip
        self.goal, self.path, self.mode = None, [], "plan"

    def _escaping(self, obs: Observation, grid: OccupancyGrid, t_s: float) -> Twist | None:
        c = self.cfg
        assert self.escape is not None
        step = escape_move(self.escape, obs.pose, t_s, c.escape_m)
        if step.move == "over":
            self.escape, self.next_plan_s = None, t_s
            return None
        if step.move == "turn":
            return Twist(0.0, c.turn_radps * step.way)
        err = step.err_rad
        return self.guard.steer(
            obs, grid, self.contacts.array(), Twist(c.slow_mps, 1.5 * err), 0.5, c.turn_radps, err
        )

    def _bumped(self, t_s: float) -> None:
        """A bump on the way: re-plan round the contact and keep the goal if a route reaches
        it (`_replan`); the second bump on the way to the same goal penalises it."""
        self.goal_bumps += 1
        if self.goal is not None and self.goal_bumps < 2:
            self.dropped, self.retry = "bump: re-planned round", self.goal
            self.goal, self.path, self.mode = None, [], "plan"
            self.next_plan_s = t_s
        else:
            self._fail_goal(t_s, "bump")

    def _penalise(self, view: View, t_s: float) -> None:
        c = self.cfg
        self.penalised.append((view.x_m, view.y_m, c.penalty_radius_m, t_s + c.penalty_s))

    def _fail_goal(self, t_s: float, why: str) -> None:
        self.dropped = why
        if self.goal is not None:
            self._penalise(self.goal, t_s)
        self.goal, self.path, self.mode = None, [], "plan"
        self.next_plan_s = t_s

    def _out(self, twist: Twist, status: str) -> StrategyOutput:
        plan = self.plan
        goal = None if self.goal is None else (self.goal.x_m, self.goal.y_m)
        telemetry: dict[str, Any] = {
            **route_telemetry(self.mode, goal, self.path),
            "frontiers": [] if plan is None else [
                [round(v.x_m, 3), round(v.y_m, 3), round(v.gain * plan.res_m, 2)]
                for v in plan.views[:10]
            ],
            "penalised": len(self.penalised),
            "dropped": self.dropped,
            "bumps": len(self.contacts),
            "dud": len(self.looks.dud),
        }  # fmt: skip
        return StrategyOutput(twist, status, telemetry)  # type: ignore[arg-type]
