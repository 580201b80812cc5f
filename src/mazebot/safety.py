"""The safety governor: the last word between every strategy and the robot.

Called once per tick with the observation, the map and the strategy's desired twist, it returns
the twist to send and why. Guarantees, in priority order:

1. ``time_limit`` — at ``contest.time_limit_s`` and after, the robot is stopped.
2. ``odom_jump`` — odometry that is not finite, or that moved more than ``safety.odom_jump_m``
   in one tick, stops the robot for ``safety.odom_jump_hold_s`` (then resumes on valid input).
3. ``stale_scan`` — no scan for ``safety.scan_timeout_s`` (or none yet) stops the robot until
   one arrives.
4. ``bumper`` — while any bumper is pressed nothing drives forward (the bumpers cover only the
   front half, ±90°, so every pressed bumper lies ahead of the forward direction), and the
   speed is held to the near limit. Its name wins over the two below, its limits apply with them.
5. ``nan_scan`` — a scan without a single finite beam means "everything ahead is closer than
   range_min" (or the sensor is broken): forward motion is refused at once, turning in place
   and reversing at the near speed stay allowed so the robot can get away from a wall it is
   facing; if it lasts ``safety.nan_scan_stop_s`` the robot stops entirely.
6. the contest speed rule — always |v| ≤ max_speed; |v| ≤ near_speed when the robot's edge may
   be within ``near_distance_m`` + ``near_margin_m`` of a remembered obstacle *by the time a
   slow-down takes hold*: the clearance is taken at the centre and at points ahead along the
   direction of travel, up to ``horizon_ticks`` of travel at max speed plus the braking distance
   at the base's deceleration. Remembered obstacles are (a) the current scan (NaN beams count
   as obstacles at range_min), (b) the map's occupied cells, and unknown cells when
   ``unknown_is_obstacle`` (on by default: a strategy that turns and drives into space the 60°
   sensor never saw would otherwise break the rule; strategies that plan, as `nbv`, keep
   their fast routes away from unknown cells anyway) and (c) the scan returns of the last ``memory_s`` seconds kept
   in the odometry frame (walls beside the robot with only seconds of drift). Reversing is
   always at the near speed: nothing behind is ever in view (``limited``).

The limits commanded sit ``speed_margin_frac`` under the rule's. No clock, no I/O.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from mazebot.mapping.grid import OCCUPIED, UNKNOWN, OccupancyGrid
from mazebot.msgs import Observation, Pose2D, Twist
from mazebot.safety_config import SafetyConfig
from mazebot.scan_memory import ScanMemory
from mazebot.sections import ContestConfig, LaserConfig, RobotConfig, SimConfig


@dataclass(frozen=True, slots=True)
class GovernorSections:
    """The config sections the governor reads (it is handed these, not the whole tree)."""

    safety: SafetyConfig
    contest: ContestConfig
    robot: RobotConfig
    laser: LaserConfig
    sim: SimConfig


@dataclass(frozen=True, slots=True)
class GovernorOutput:
    twist: Twist
    state: str
    reason: str
    telemetry: dict[str, Any] = field(default_factory=dict)


def scan_clearance_m(
    obs: Observation, config: GovernorSections, ahead_m: tuple[float, ...] = (0.0,)
) -> float:
    """Edge-to-obstacle distance seen in the current scan (inf without a scan or a return),
    the smallest over the robot's centre moved `ahead_m` along its heading."""
    scan = obs.scan
    if scan is None or len(scan.ranges) == 0:
        return math.inf
    r = np.asarray(scan.ranges, dtype=np.float64)
    a = scan.angles_rad
    use = np.isfinite(r) & (r >= scan.range_min) & (r <= scan.range_max)
    close = np.isnan(r) | (r < scan.range_min)
    rr = np.where(use, r, scan.range_min)
    pick = use | close if config.safety.nan_beam_is_near else use
    if not np.any(pick):
        return math.inf
    mx = config.laser.mount_x_m
    px, py = mx + rr[pick] * np.cos(a[pick]), rr[pick] * np.sin(a[pick])
    d = min(float(np.min(np.hypot(px - s, py))) for s in ahead_m)
    return d - config.robot.radius_m


def scan_points_odom(obs: Observation, config: GovernorSections, stride: int) -> np.ndarray:
    """Every `stride`-th beam endpoint of the current scan in the odometry frame (NaN or
    too-close beams at range_min, as `scan_clearance_m` counts them), shape (n, 2)."""
    scan = obs.scan
    if scan is None or len(scan.ranges) == 0:
        return np.zeros((0, 2))
    r = np.asarray(scan.ranges, dtype=np.float64)[::stride]
    a = scan.angles_rad[::stride]
    use = np.isfinite(r) & (r >= scan.range_min) & (r <= scan.range_max)
    close = np.isnan(r) | (r < scan.range_min)
    pick = use | close if config.safety.nan_beam_is_near else use
    rr = np.where(use, r, scan.range_min)[pick]
    a = a[pick]
    p = obs.odom.pose
    mx = config.laser.mount_x_m
    bx, by = mx + rr * np.cos(a), rr * np.sin(a)
    c, s = math.cos(p.yaw_rad), math.sin(p.yaw_rad)
    return np.column_stack((p.x_m + c * bx - s * by, p.y_m + s * bx + c * by))


def map_clearance_m(
    pose: Pose2D,
    grid: OccupancyGrid,
    config: GovernorSections,
    reach_m: float,
    ahead_m: tuple[float, ...] = (0.0,),
) -> float:
    """Edge distance to the nearest occupied (or unknown, if so configured) map cell within
    ``reach_m`` of the centre, the smallest over the centre moved ``ahead_m`` along the heading;
    inf when there is none. Unknown cells under the footprint are ignored (the robot stands
    there); occupied ones are not."""
    res = grid.resolution_m
    cells = grid.window(pose.x_m, pose.y_m, reach_m)
    if cells is None:
        return -math.inf if config.safety.unknown_is_obstacle else math.inf
    win = grid.data[cells]
    ys = grid.origin_y_m + (np.arange(cells[0].start, cells[0].stop) + 0.5) * res
    xs = grid.origin_x_m + (np.arange(cells[1].start, cells[1].stop) + 0.5) * res
    dist = np.hypot(xs[None, :] - pose.x_m, ys[:, None] - pose.y_m)
    radius = config.robot.radius_m
    mask = win >= OCCUPIED // 2
    if config.safety.unknown_is_obstacle:
        mask |= (win == UNKNOWN) & (dist >= radius)
    mask &= dist <= reach_m
    if not np.any(mask):
        return math.inf
    gx, gy = (
        np.broadcast_to(xs[None, :], win.shape)[mask],
        np.broadcast_to(ys[:, None], win.shape)[mask],
    )
    c, sn = math.cos(pose.yaw_rad), math.sin(pose.yaw_rad)
    best = min(
        float(np.min(np.hypot(gx - (pose.x_m + s * c), gy - (pose.y_m + s * sn)))) for s in ahead_m
    )
    return best - res * math.sqrt(0.5) - radius


class Governor:
    """Filters the desired twist each tick; see the module docstring for the rules."""

    def __init__(self, config: GovernorSections) -> None:
        self.config = config
        self.reset()

    def reset(self) -> None:
        self._last_odom: Pose2D | None = None
        self._jump_until_s = -math.inf
        self._last_scan_arrival_s: float | None = None
        self._nan_since_s: float | None = None
        self._memory = ScanMemory(self.config.safety.memory_s)

    _ahead_m: tuple[float, ...] = (0.0,)

    def _memory_clearance_m(self, obs: Observation, t_s: float) -> float:
        """Edge distance to the scan returns of the last ``memory_s`` seconds, kept in the
        odometry frame: walls beside the robot that it saw coming, with only seconds of
        odometry drift (the map may hold them far off after a long drift)."""
        sc = self.config.safety
        if sc.memory_s <= 0:
            return math.inf
        if obs.scan is not None and obs.scan_is_new:
            self._memory.add(t_s, scan_points_odom(obs, self.config, sc.memory_stride))
        p = obs.odom.pose
        c, sn = math.cos(p.yaw_rad), math.sin(p.yaw_rad)
        d = min(self._memory.nearest_m(p.x_m + s * c, p.y_m + s * sn, t_s) for s in self._ahead_m)
        return d - self.config.robot.radius_m

    # -- helpers -------------------------------------------------------------------------
    def _braking_m(self, v0: float) -> float:
        c = self.config
        near = c.contest.near_speed_mps
        if v0 <= near:
            return 0.0
        return (v0 * v0 - near * near) / (2.0 * c.robot.accel_linear_mps2)

    def _stop(self, state: str, reason: str, tele: dict[str, Any]) -> GovernorOutput:
        tele.update(cap_mps=0.0, state=state, reason=reason)
        return GovernorOutput(Twist(), state, reason, tele)

    # -- the tick ------------------------------------------------------------------------
    def step(
        self, obs: Observation, grid: OccupancyGrid, desired: Twist, t_s: float
    ) -> GovernorOutput:
        cfg = self.config
        sc, con = cfg.safety, cfg.contest
        tele: dict[str, Any] = {}
        if obs.scan is not None and (obs.scan_is_new or self._last_scan_arrival_s is None):
            self._last_scan_arrival_s = t_s

        # 1. time limit
        if t_s >= con.time_limit_s - 1e-9:
            return self._stop("time_limit", f"time limit {con.time_limit_s:g} s reached", tele)

        # 2. odometry sanity
        p = obs.odom.pose
        if not all(math.isfinite(v) for v in (p.x_m, p.y_m, p.yaw_rad)):
            self._jump_until_s = t_s + sc.odom_jump_hold_s
            return self._stop("odom_jump", "odometry is not finite", tele)
        if self._last_odom is not None:
            step_m = math.hypot(p.x_m - self._last_odom.x_m, p.y_m - self._last_odom.y_m)
            tele["odom_step_m"] = step_m
            if step_m > sc.odom_jump_m:
                self._jump_until_s = t_s + sc.odom_jump_hold_s
                self._last_odom = p
                return self._stop("odom_jump", f"odometry jumped {step_m:.2f} m in one tick", tele)
        self._last_odom = p
        if t_s < self._jump_until_s:
            return self._stop("odom_jump", "holding after an odometry jump", tele)

        # 3. stale scan
        if obs.scan is None or self._last_scan_arrival_s is None:
            return self._stop("stale_scan", "no scan yet", tele)
        age = t_s - self._last_scan_arrival_s
        tele["scan_age_s"] = age
        if age > sc.scan_timeout_s + 1e-9:
            return self._stop("stale_scan", f"no scan for {age:.2f} s", tele)

        # 5. all-NaN scan (the full stop after nan_scan_stop_s; the forward refusal below)
        ranges = np.asarray(obs.scan.ranges, dtype=np.float64)
        all_nan = len(ranges) == 0 or not np.any(np.isfinite(ranges))
        if all_nan:
            if self._nan_since_s is None:
                self._nan_since_s = t_s
            if t_s - self._nan_since_s >= sc.nan_scan_stop_s:
                return self._stop(
                    "nan_scan", f"no finite beam for {t_s - self._nan_since_s:.1f} s", tele
                )
        else:
            self._nan_since_s = None

        # 6. the speed rule (computed first; states below override its name). The robot may be
        # at up to max speed by the next tick, so the horizon and braking use that bound.
        vmax = con.max_speed_mps
        need = con.near_distance_m + sc.near_margin_m
        v_want = float(desired.linear_x) if math.isfinite(desired.linear_x) else 0.0
        # where the centre may be by the time a slow-down takes hold: this tick and the next
        # `horizon_ticks` at up to max speed plus the braking distance, along the way it drives
        look = sc.horizon_ticks * vmax * cfg.sim.dt_s + self._braking_m(vmax)
        sign = -1.0 if v_want < 0 else 1.0
        self._ahead_m = tuple(sign * look * f for f in (0.0, 0.5, 1.0))
        d_scan = scan_clearance_m(obs, cfg, self._ahead_m)
        reach = need + look + cfg.robot.radius_m + grid.resolution_m
        d_map = map_clearance_m(obs.pose, grid, cfg, reach, self._ahead_m)
        d_mem = self._memory_clearance_m(obs, t_s)
        clearance = min(d_scan, d_map, d_mem)
        # the Kinect sees nothing behind: reversing is always at the near speed
        near = clearance <= need or v_want < 0
        k = 1.0 - sc.speed_margin_frac
        cap = (con.near_speed_mps if near else con.max_speed_mps) * k
        tele.update(
            clearance_scan_m=_j(d_scan),
            clearance_map_m=_j(d_map),
            clearance_memory_m=_j(d_mem),
            clearance_m=_j(clearance),
            slow_below_m=need,
            near=bool(near),
        )

        v = float(desired.linear_x) if math.isfinite(desired.linear_x) else 0.0
        w = float(desired.angular_z) if math.isfinite(desired.angular_z) else 0.0
        state, reason = "ok", ""
        if abs(v) > cap:
            state = "limited"
            if clearance <= need:
                reason = f"near an obstacle (clearance {clearance:.2f} m ≤ {need:.2f} m)"
            elif near:
                reason = "reversing: the sensor sees nothing behind"
            else:
                reason = "above the contest speed limit"
        v = max(-cap, min(cap, v))

        if all_nan:
            cap = min(cap, con.near_speed_mps * k)
            v = max(-cap, min(0.0, v))
            state, reason = "nan_scan", "no finite beam: forward refused, turning allowed"
        # 4. bumpers (above the speed rule and the NaN rule)
        if any(obs.bumpers):
            cap = min(cap, con.near_speed_mps * k)
            v = max(-cap, min(0.0, v))
            names = [n for n, b in zip(("left", "center", "right"), obs.bumpers, strict=True) if b]
            state, reason = "bumper", f"bumper pressed ({', '.join(names)}): no forward motion"

        out = Twist(v, w)
        tele.update(cap_mps=cap, state=state, reason=reason)
        return GovernorOutput(out, state, reason, tele)


def _j(x: float) -> float | None:
    """JSON-safe float (None for ±inf/NaN)."""
    return float(x) if math.isfinite(x) else None
