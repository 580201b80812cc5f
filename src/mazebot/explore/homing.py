"""Return home: drive back to the start pose (the map frame's origin) once exploration is done.

What explore_lite users ask for as "return to the initial pose"; the ROS explorer's
`~return_home` option. It is stepped like a strategy (`step(obs, grid, t_s)`), so the brain runs
it under the same safety governor. Pure: no clock, no I/O. It plans on the map with the
frontier search's costmap and Dijkstra (`frontier_search.search`, the `frontier` section's
inflation and wall penalty), aiming at the start or, when the start itself is not reachable
(inside the inflation), at the reachable cell nearest it; follows the path by pure pursuit;
re-plans every `replan_s`; backs off after a bump; and on arrival turns to the start heading.

Status: "exploring" while under way (its telemetry's mode says "return_home"), "done" at home —
or when no path is left after `attempts` plans in a row, with mode "unreachable".
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from mazebot.explore.base import Observation, StrategyOutput
from mazebot.explore.config import FrontierConfig
from mazebot.explore.frontier_search import search
from mazebot.explore.pursuit import pursue
from mazebot.mapping.grid import OccupancyGrid
from mazebot.msgs import Pose2D, Twist, wrap_angle


class ReturnHome:
    name = "return_home"

    def __init__(
        self,
        config: FrontierConfig,
        home: Pose2D = Pose2D(),  # a frozen dataclass: safe as a default
        tolerance_m: float = 0.15,
        attempts: int = 10,
    ) -> None:
        self.cfg, self.home, self.tolerance_m, self.attempts = config, home, tolerance_m, attempts
        self.path: list[tuple[float, float]] = []
        self.goal: tuple[float, float] | None = None
        self.next_plan_s = -math.inf
        self.backup_until_s = -math.inf
        self.failures = 0
        self.mode = "go"

    def _plan(self, obs: Observation, grid: OccupancyGrid) -> None:
        c = self.cfg
        res = search(grid, obs.pose, inflation_m=c.inflation_m, comfort_m=c.comfort_m,
                     wall_penalty=c.wall_penalty, unknown_ok_m=c.unknown_ok_m)  # fmt: skip
        hx, hy = self.home.x_m, self.home.y_m
        path = res.path_to(hx, hy)
        if not path:  # the start is inside the inflation: the reachable cell nearest it
            rows, cols = np.nonzero(np.isfinite(res.dist))
            if len(rows):
                xy = np.array(
                    [res.cell_xy(int(r), int(c_)) for r, c_ in zip(rows, cols, strict=True)]
                )
                best = xy[int(np.argmin(np.hypot(xy[:, 0] - hx, xy[:, 1] - hy)))]
                path = res.path_to(float(best[0]), float(best[1]))
        self.path = path
        self.goal = path[-1] if path else None
        self.failures = 0 if path else self.failures + 1

    def step(self, obs: Observation, grid: OccupancyGrid, t_s: float) -> StrategyOutput:
        c, p = self.cfg, obs.pose
        if any(obs.bumpers) and t_s >= self.backup_until_s:
            self.backup_until_s, self.next_plan_s = t_s + c.backup_s, t_s + c.backup_s
        if t_s < self.backup_until_s:
            return self._out(Twist(-0.1, 0.0), "bumper")
        d_home = math.hypot(self.home.x_m - p.x_m, self.home.y_m - p.y_m)
        near_goal = self.goal is not None and (
            math.hypot(self.goal[0] - p.x_m, self.goal[1] - p.y_m) < self.tolerance_m
        )  # the goal is the start, or as near it as the map lets the robot go
        if self.mode == "go" and (d_home < self.tolerance_m or near_goal):
            self.mode = "turn"
        if self.mode == "turn":
            err = wrap_angle(self.home.yaw_rad - p.yaw_rad)
            if abs(err) < 0.1:
                self.mode = "home"
                return self._out(Twist(), "done")
            return self._out(Twist(0.0, math.copysign(c.turn_radps * 0.8, err)), "exploring")
        if self.mode == "home":
            return self._out(Twist(), "done")
        if t_s >= self.next_plan_s or not self.path:
            self.next_plan_s = t_s + c.replan_s
            self._plan(obs, grid)
            if not self.path:
                if self.failures >= self.attempts:
                    self.mode = "unreachable"
                    return self._out(Twist(), "done")
                return self._out(Twist(0.0, c.look_radps), "searching")  # look for a way
        assert self.goal is not None
        d_goal = math.hypot(self.goal[0] - p.x_m, self.goal[1] - p.y_m)
        twist = pursue(self.path, p, d_goal, lookahead_m=c.lookahead_m, speed_mps=c.speed_mps,
                       turn_radps=c.turn_radps)  # fmt: skip
        return self._out(twist, "exploring")

    def _out(self, twist: Twist, status: str) -> StrategyOutput:
        telemetry: dict[str, Any] = {
            "mode": "return_home" if self.mode == "go" else self.mode,
            "goal": None if self.goal is None else [round(v, 3) for v in self.goal],
            "path": [[round(x, 3), round(y, 3)] for x, y in self.path[::3]],
            "frontiers": [],
        }
        return StrategyOutput(twist, status, telemetry)  # type: ignore[arg-type]
