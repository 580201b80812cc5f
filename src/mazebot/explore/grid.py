"""`grid`: the report's hybrid reactive/deliberative explorer (team 27, §2, §3.2, appendix A).

One `step` is one pass of the report's 10 Hz main loop: the callbacks (odometry → perception
grid update, laser → windows and speed step, bumpers), then `handleScan`; while a scan runs
nothing else acts; otherwise `handleBumper`, `handleExploration`, `handle_wall_avoidance` in
that order, each leaving the robot's (linear, angular) for the next. docs/strategies.md lists
every rule, the choice made where the report's text and code disagree, and its location here.

The strategy uses odometry only (as the report; `pose_source: map` uses the mapper's pose) and
never the occupancy map. Its telemetry is the report's monitor: the perception grid, the eight
neighbour values, the mode and the state table (posX, posY, yaw, grid_x, …).
"""

from __future__ import annotations

import math
from typing import Any, ClassVar

import numpy as np

from mazebot.angles import wrap_positive
from mazebot.explore.base import Observation, Status, StrategyOutput
from mazebot.explore.config import GridConfig
from mazebot.explore.grid_maneuvers import (
    NONE,
    finite_or,
    laser_windows,
    maneuver_twist,
    pick_maneuver,
    speed_step,
)
from mazebot.explore.perception_grid import BLOCKED, UNEXPLORED, PerceptionGrid, grid_direction
from mazebot.mapping.grid import OccupancyGrid
from mazebot.msgs import Twist
from mazebot.sections import ContestConfig


class GridExplorer:
    name: ClassVar[str] = "grid"
    # the report's algorithm finds its way by its bumpers: the governor's `blocked` rule is off
    navigates_by_bumpers: ClassVar[bool] = True

    def __init__(
        self, config: GridConfig, contest: ContestConfig, rng: np.random.Generator
    ) -> None:
        self.cfg = config
        self.time_limit_s = float(contest.time_limit_s)
        self.reset(rng)

    # -- state -------------------------------------------------------------------------
    def reset(self, rng: np.random.Generator) -> None:
        c = self.cfg
        self.pg = PerceptionGrid(c.grid_size, c.cell_m, c.max_visits)
        self.now_s = 0.0
        self.linear = 0.0
        self.angular = 0.0
        self.pos_x = self.pos_y = self.yaw = 0.0
        self.prev_yaw: float | None = None
        self.gx = self.gy = c.grid_size // 2
        self.prev_cell: tuple[int, int] | None = None
        self.grid_dir = 0
        self.all_known = False
        self.last_new_cell_s = 0.0
        # laser (0 = "too close to measure" until the first scan: never drive blind)
        self.front_m = self.left_m = self.right_m = self.all_min_m = 0.0
        self.default_lin = c.lin_slow_mps
        self.bumpers = (False, False, False)
        # bumper maneuver
        self.maneuver = NONE
        self.maneuver_t0_s = 0.0
        # exploration / search
        self.searching = False
        self.search_start_dir = 0
        self.search_last_dir = 0
        self.search_turned_rad = 0.0
        self.full_search = False
        self.rotation_direction = 1  # +1 = right (clockwise), the report's default
        self.default_rotation_direction = 1
        self.flips = 0
        self.stuck_events = 0
        # 360° scans
        self.scanning = False
        self.scan_last_dir = 0
        self.scan_turned_rad = 0.0
        self.scan_open = [False] * 8
        self.scan_locations: list[tuple[float, float]] = []
        self.last_scan_s = 0.0
        self.last_event = ""

    # -- callbacks ---------------------------------------------------------------------
    def _odom(self, obs: Observation) -> float:
        """odomCallback + updateGrid; returns the yaw turned since the last tick."""
        c = self.cfg
        pose = obs.odom.pose if c.pose_source == "odom" else obs.pose
        self.pos_x, self.pos_y = pose.x_m, pose.y_m
        self.yaw = wrap_positive(pose.yaw_rad)
        dyaw = 0.0
        if self.prev_yaw is not None:
            dyaw = abs(math.remainder(self.yaw - self.prev_yaw, 2.0 * math.pi))
        self.prev_yaw = self.yaw
        self.gx, self.gy = self.pg.cell_of(self.pos_x, self.pos_y)
        self.grid_dir = grid_direction(self.yaw)
        entered = self.prev_cell is not None and self.prev_cell != (self.gx, self.gy)
        if self.prev_cell is None or entered:
            self.last_new_cell_s = self.now_s
            self.full_search = False
        count = self.pg.visit(self.gx, self.gy, entered)
        if count is not None and count >= c.flip_visits:
            self.default_rotation_direction = -self.default_rotation_direction
            self.flips += 1
            self.last_event = f"cell visited {count}×: rotation flipped"
        if self.now_s - self.last_new_cell_s > c.stuck_s:
            for d in range(8):
                self.pg.assign_blocked(self.gx, self.gy, d)
            self.last_new_cell_s = self.now_s
            self.stuck_events += 1
            self.last_event = f"{c.stuck_s:g} s in one cell: neighbours blocked"
        self.all_known = self.pg.all_known(self.gx, self.gy)
        self.prev_cell = (self.gx, self.gy)
        return dyaw

    def _laser(self, obs: Observation) -> None:
        if obs.scan is not None:
            w = laser_windows(obs.scan, self.cfg)
            self.front_m, self.left_m, self.right_m, self.all_min_m = (
                w.front_m,
                w.left_m,
                w.right_m,
                w.all_m,
            )
        self.default_lin = speed_step(self.all_min_m, self.cfg)
        if self.maneuver != NONE:
            self.default_lin = self.cfg.bumper_lin_mps

    # -- handlers ----------------------------------------------------------------------
    def _handle_scan(self, dyaw: float) -> None:
        c = self.cfg
        if not self.scanning and not self.searching and self.maneuver == NONE:
            nearest = min(
                (math.hypot(self.pos_x - x, self.pos_y - y) for x, y in self.scan_locations),
                default=math.inf,
            )
            due = nearest >= c.scan_spacing_m or self.now_s - self.last_scan_s >= c.scan_every_s
            if self.now_s >= c.first_scan_s and due:
                self.scanning = True
                self.scan_locations.append((self.pos_x, self.pos_y))
                self.last_scan_s = self.now_s
                self.scan_last_dir = self.grid_dir
                self.scan_turned_rad = 0.0
                self.scan_open = [False] * 8
                self.last_event = "360° scan started"
                dyaw = 0.0
        if not self.scanning:
            return
        self.linear, self.angular = 0.0, c.scan_radps
        if self.front_m > c.min_dist_m:
            self.scan_open[self.grid_dir] = True
        if self.grid_dir != self.scan_last_dir:
            left_dir = self.scan_last_dir
            if not self.scan_open[left_dir]:
                self.pg.assign_blocked(self.gx, self.gy, left_dir)
            self.scan_last_dir = self.grid_dir
        self.scan_turned_rad += dyaw
        if self.scan_turned_rad >= 2.0 * math.pi:
            self.scanning = False
            self.angular = 0.0
            self.last_event = "360° scan done"

    def _handle_bumper(self) -> None:
        if any(self.bumpers) and self.maneuver == NONE:
            self.maneuver = pick_maneuver(self.bumpers)
            self.maneuver_t0_s = self.now_s
            self.searching = False
            self.full_search = False
            self.last_event = f"bumper maneuver {self.maneuver}"
        if self.maneuver == NONE:
            return
        tw = maneuver_twist(self.maneuver, self.now_s - self.maneuver_t0_s, self.cfg)
        if tw is None:
            self.maneuver = NONE
            return
        self.linear, self.angular = tw

    def _start_search(self) -> None:
        self.searching = True
        self.search_start_dir = self.search_last_dir = self.grid_dir
        self.search_turned_rad = 0.0
        unknown = self.pg.unexplored_dirs(self.gx, self.gy)
        self.rotation_direction = self.default_rotation_direction
        if len(unknown) == 1:
            diff = (unknown[0] - self.grid_dir) % 8
            if diff in (1, 2, 3):
                self.rotation_direction = -1  # left (counter-clockwise) is shorter
            elif diff in (5, 6, 7):
                self.rotation_direction = 1

    def _handle_exploration(self, dyaw: float) -> None:
        c = self.cfg
        if self.maneuver != NONE:
            return
        if self.searching:
            if self.grid_dir != self.search_last_dir:
                # a direction passed over during the search was not taken: blocked
                if self.search_last_dir != self.search_start_dir:
                    self.pg.assign_blocked(self.gx, self.gy, self.search_last_dir)
                self.search_last_dir = self.grid_dir
            self.search_turned_rad += dyaw
            if self.search_turned_rad >= 2.0 * math.pi and not self.full_search:
                self.full_search = True
                self.last_event = "full search: first available direction"
        here = self.pg.value(self.gx, self.gy)
        front_clear = self.front_m > c.min_dist_m
        facing_unexplored = self.pg.is_unexplored(self.gx, self.gy, self.grid_dir)
        go = front_clear and (
            facing_unexplored or self.all_known or here >= c.revisit_go or self.full_search
        )
        if go:
            self.searching = False
            self.linear, self.angular = self.default_lin, 0.0
            return
        self.linear = 0.0
        if not self.searching:
            self._start_search()
        self.angular = -self.rotation_direction * c.turn_radps

    def _handle_wall_avoidance(self) -> None:
        c = self.cfg
        if self.maneuver != NONE:
            return
        both = c.avoid_both_factor * c.min_dist_m
        if self.left_m < both and self.right_m < both:
            return
        if self.left_m < c.min_dist_m:
            self.angular -= c.avoid_radps
        elif self.right_m < c.min_dist_m:
            self.angular += c.avoid_radps

    # -- the loop pass -----------------------------------------------------------------
    def step(self, obs: Observation, grid: OccupancyGrid, t_s: float) -> StrategyOutput:
        self.now_s = t_s  # robot time since the start (the report's millisecondsElapsed)
        self.bumpers = obs.bumpers
        dyaw = self._odom(obs)
        self._laser(obs)
        if t_s >= self.time_limit_s:
            self.linear = self.angular = 0.0
            return StrategyOutput(Twist(), "done", self._telemetry("done"))
        self._handle_scan(dyaw)
        if not self.scanning:
            self._handle_bumper()
            self._handle_exploration(dyaw)
            self._handle_wall_avoidance()
        mode: Status
        if self.scanning:
            mode = "scanning"
        elif self.maneuver != NONE:
            mode = "bumper"
        elif self.searching:
            mode = "searching"
        else:
            mode = "exploring"
        return StrategyOutput(Twist(self.linear, self.angular), mode, self._telemetry(mode))

    def _telemetry(self, mode: str) -> dict[str, Any]:
        return {
            "perception_grid": self.pg.to_list(),
            "perception_grid_version": self.pg.version,
            "perception_grid_layout": "[grid_x][grid_y]; x = start heading; -1 unexplored, "
            "-2 blocked, k >= 1 visits",
            "perception_codes": {"unexplored": UNEXPLORED, "blocked": BLOCKED},
            "robot_cell": [self.gx, self.gy],
            "direction": self.grid_dir,
            "neighbour_scores": self.pg.neighbour_values(self.gx, self.gy),
            "mode": mode,
            "posX": self.pos_x,
            "posY": self.pos_y,
            "yaw": self.yaw,
            "grid_x": self.gx,
            "grid_y": self.gy,
            "grid_dir": self.grid_dir,
            "Grid_size": self.cfg.grid_size,
            "linear": self.linear,
            "angular": self.angular,
            "minLaserDist": finite_or(self.front_m),
            "LeftLaserDist": finite_or(self.left_m),
            "RightLaserDist": finite_or(self.right_m),
            "all_min": finite_or(self.all_min_m),
            "desiredAngle": 2 * self.cfg.front_half_angle_deg,
            "default_lin": self.default_lin,
            "any_bumper_pressed": any(self.bumpers),
            "bumpers": [self.bumpers[2], self.bumpers[1], self.bumpers[0]],
            "bumper_maneuver": self.maneuver,
            "searching": self.searching,
            "full_search": self.full_search,
            "scanning": self.scanning,
            "all_known": self.all_known,
            "rotation_direction": self.rotation_direction,
            "default_rotation_direction": self.default_rotation_direction,
            "rotation_flips": self.flips,
            "stuck_timer_s": self.now_s - self.last_new_cell_s,
            "stuck_events": self.stuck_events,
            "scans": len(self.scan_locations),
            "lastScanTime": self.last_scan_s,
            "millisecondsElapsed": int(round(self.now_s * 1000)),
            "event": self.last_event,
        }
