"""`explore_lite` (also `frontier`): go to the best reachable frontier, look, repeat.

The explore_lite-style reference policy (the default before `nbv`), kept unchanged so that the
benchmarks show where next-best-view exploration stands against it.

Beyond the report (which compared wall following against frontier search and chose a grid):
this strategy plans on the map the mapper builds. It

- starts with a 360° look (the Kinect sees only 60° ahead);
- re-plans every `replan_s` (and whenever the path runs into a lethal cell): frontier search
  (`mazebot.explore.frontier_search`), score = path cost − `size_gain` × frontier size +
  `turn_cost` × heading change, goals that failed recently are blacklisted;
- follows the path with pure pursuit (`lookahead_m`), turning in place when the path lies
  behind; the safety governor sets the speed near walls;
- on arrival turns to look at the unknown the frontier borders;
- after a bump backs off, blacklists the goal and re-plans; a remembered contact point that a
  later scan sees through (a return well beyond it, as after a stuck bumper) is forgotten; a
  goal with no progress for
  `progress_timeout_s` is blacklisted too;
- when every frontier left has failed, forgets the failures and tries again (`retries` times);
- reports "done" when a full look around finds no frontier left to try.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from mazebot.explore.base import Observation, StrategyOutput, route_telemetry
from mazebot.explore.bumps import BumpView
from mazebot.explore.config import FrontierConfig
from mazebot.explore.frontier_search import Frontier, SearchResult, search
from mazebot.explore.pursuit import pursue
from mazebot.mapping.grid import OccupancyGrid
from mazebot.msgs import Twist, wrap_angle
from mazebot.obstacle_memory import ObstacleMemory
from mazebot.sections import RobotConfig


@dataclass(frozen=True, slots=True)
class _Goal:
    x_m: float
    y_m: float
    look_yaw_rad: float


class FrontierExplorer:
    name: ClassVar[str] = "frontier"

    def __init__(
        self, config: FrontierConfig, robot: RobotConfig, rng: np.random.Generator
    ) -> None:
        self.cfg = config
        # bumps remembered as obstacles (the one memory's bump layer), for good
        self.contacts = BumpView(robot.radius_m, seen_through=False)
        self.reset(rng)

    def use_memory(self, memory: ObstacleMemory) -> None:
        """The Brain's obstacle memory for the bumps (`mazebot.explore.base.UsesMemory`)."""
        self.contacts.use_memory(memory)

    def reset(self, rng: np.random.Generator) -> None:
        self.rng = rng
        self.mode = "look"
        self.look_left_rad = 2 * math.pi
        self.look_last_yaw: float | None = None
        self.goal: _Goal | None = None
        self.path: list[tuple[float, float]] = []
        self.result: SearchResult | None = None
        self.next_plan_s = 0.0
        self.blacklist: list[tuple[float, float, float]] = []  # x, y, until
        self.backup_until_s = -1.0
        self.best_dist_m = math.inf
        self.progress_t_s = 0.0
        self.final_look_done = False
        self.contacts.reset()
        self.retries_left = self.cfg.retries

    # -- the state machine ---------------------------------------------------------------
    def step(self, obs: Observation, grid: OccupancyGrid, t_s: float) -> StrategyOutput:
        c = self.cfg
        self.contacts.observe(obs, t_s)  # seen-through contacts forgotten (`mazebot.contacts`)
        if any(obs.bumpers) and t_s >= self.backup_until_s:
            self.backup_until_s = t_s + c.backup_s
            self._fail_goal(t_s)
        if t_s < self.backup_until_s:
            return self._out(Twist(-0.1, 0.0), "bumper")
        if self.mode == "look":
            twist = self._look(obs)
            if twist is not None:
                return self._out(twist, "scanning")
            self.mode = "plan"
            self.next_plan_s = t_s
        if t_s >= self.next_plan_s or self.mode == "plan" or self._path_blocked():
            self._plan(obs, grid, t_s)
            if self.mode == "done":
                return self._out(Twist(), "done")
            if self.mode == "look":
                return self._out(self._look(obs) or Twist(), "scanning")
        if self.mode == "arrive":
            assert self.goal is not None
            err = wrap_angle(self.goal.look_yaw_rad - obs.pose.yaw_rad)
            if abs(err) < 0.15:
                # looked: a frontier still there now cannot be seen from here; don't come back
                self._fail_goal(t_s)
                return self._out(Twist(), "exploring")
            return self._out(Twist(0.0, math.copysign(c.turn_radps * 0.8, err)), "exploring")
        return self._out(self._follow(obs, t_s), "exploring")

    def _look(self, obs: Observation) -> Twist | None:
        yaw = obs.pose.yaw_rad
        if self.look_last_yaw is not None:
            self.look_left_rad -= abs(wrap_angle(yaw - self.look_last_yaw))
        self.look_last_yaw = yaw
        if self.look_left_rad <= 0:
            self.look_last_yaw = None
            return None
        return Twist(0.0, self.cfg.look_radps)

    def _start_look(self) -> None:
        self.mode, self.look_left_rad, self.look_last_yaw = "look", 2 * math.pi, None

    def _plan(self, obs: Observation, grid: OccupancyGrid, t_s: float) -> None:
        c = self.cfg
        self.next_plan_s = t_s + c.replan_s
        self.blacklist = [b for b in self.blacklist if b[2] > t_s]
        res = search(grid, obs.pose, inflation_m=c.inflation_m, comfort_m=c.comfort_m,
                     wall_penalty=c.wall_penalty, unknown_ok_m=c.unknown_ok_m,
                     min_cells=c.min_frontier_cells, extra_obstacles=self.contacts.points())  # fmt: skip
        self.result = res
        best, best_score = None, math.inf
        for f in res.frontiers:
            if self._blacklisted(f.goal_x_m, f.goal_y_m):
                continue
            turn = abs(wrap_angle(math.atan2(f.goal_y_m - obs.pose.y_m, f.goal_x_m - obs.pose.x_m)
                                  - obs.pose.yaw_rad))  # fmt: skip
            score = f.path_cost_m - c.size_gain * f.size_m + c.turn_cost_m * turn
            if score < best_score:
                best, best_score = f, score
        if best is None:
            if res.frontiers and self.retries_left > 0:
                # every frontier left has failed: forget the failures and try them again
                self.retries_left -= 1
                self.blacklist = []
                self.next_plan_s = t_s
                return
            if not self.final_look_done:
                self.final_look_done = True
                self._start_look()
            else:
                self.mode = "done"
            return
        self.final_look_done = False
        self._set_goal(best, res, t_s)

    def _set_goal(self, f: Frontier, res: SearchResult, t_s: float) -> None:
        new = (
            self.goal is None
            or math.hypot(f.goal_x_m - self.goal.x_m, f.goal_y_m - self.goal.y_m) > 0.3
        )
        self.goal = _Goal(f.goal_x_m, f.goal_y_m, f.look_yaw_rad)
        self.path = res.path_to(f.goal_x_m, f.goal_y_m)
        if self.mode != "arrive":
            self.mode = "go"
        if new:
            self.best_dist_m, self.progress_t_s = math.inf, t_s

    def _follow(self, obs: Observation, t_s: float) -> Twist:
        c, p = self.cfg, obs.pose
        if self.goal is None or not self.path:
            self.mode = "plan"
            return Twist()
        d_goal = math.hypot(self.goal.x_m - p.x_m, self.goal.y_m - p.y_m)
        if d_goal < c.goal_tolerance_m:
            self.mode = "arrive"
            return Twist()
        if d_goal < self.best_dist_m - 0.1:
            self.best_dist_m, self.progress_t_s = d_goal, t_s
        elif t_s - self.progress_t_s > c.progress_timeout_s:
            self._fail_goal(t_s)
            return Twist()
        return pursue(self.path, p, d_goal, lookahead_m=c.lookahead_m, speed_mps=c.speed_mps,
                      turn_radps=c.turn_radps)  # fmt: skip

    def _path_blocked(self) -> bool:
        if self.result is None or not self.path or self.mode != "go":
            return False
        return any(self.result.is_lethal(x, y) for x, y in self.path[2:12])

    def _blacklisted(self, x: float, y: float) -> bool:
        r = self.cfg.blacklist_radius_m
        return any(math.hypot(x - bx, y - by) < r for bx, by, _ in self.blacklist)

    def _fail_goal(self, t_s: float) -> None:
        if self.goal is not None:
            self.blacklist.append((self.goal.x_m, self.goal.y_m, t_s + self.cfg.blacklist_s))
        self.goal, self.path, self.mode = None, [], "plan"
        self.next_plan_s = t_s

    def _out(self, twist: Twist, status: str) -> StrategyOutput:
        res = self.result
        goal = None if self.goal is None else (self.goal.x_m, self.goal.y_m)
        telemetry: dict[str, Any] = {
            **route_telemetry(self.mode, goal, self.path),
            "frontiers": [] if res is None else [
                [round(f.centroid_x_m, 3), round(f.centroid_y_m, 3), round(f.size_m, 2)]
                for f in res.frontiers
            ],
            "blacklisted": len(self.blacklist),
        }  # fmt: skip
        return StrategyOutput(twist, status, telemetry)  # type: ignore[arg-type]
