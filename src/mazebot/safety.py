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
   slow-down takes hold*: the clearance is taken along the arc the commanded twist drives, up
   to ``horizon_ticks`` of travel at max speed plus the braking distance at the base's
   deceleration. Remembered obstacles come from the one obstacle memory
   (`mazebot.obstacle_memory`): (a) the current scan (NaN beams count as obstacles at
   range_min), (b) the map's occupied cells, and its unknown cells when
   ``unknown_is_obstacle`` — except those a beam crossed, or the robot's disc covered, in the
   last ``seen_s`` seconds (`mazebot.seen_memory`: nothing stands there), so what may hide
   is what the 60° sensor never had in view: the flanks after a turn, the start before a look
   around — (c) the scan returns of the last ``memory_s`` seconds kept in the odometry frame
   (walls beside the robot with only seconds of drift) and (d) the contacts, where a bumper
   closed. A map wall that neither the scan nor a remembered return confirms (none lies as near
   as it, give or take ``unconfirmed_margin_m``) is kept ``unconfirmed_margin_m`` further off
   again: it was drawn when last seen, with the mapper's pose error of that time, and a wall
   beside the robot is often one it last saw minutes ago. Reversing is always at the near
   speed: nothing behind is ever in view (``limited``).
7. ``blocked`` — motion whose stopping distance (``horizon_ticks`` at the commanded speed plus
   braking to a stop) along the commanded arc would bring the edge within
   ``contact_margin_m`` of a remembered obstacle (the current scan, the contacts and scan
   returns of the last ``contact_memory_s``; see docs/benchmarks.md for what a shorter memory
   here trades: fewer false blocks from drift, more bumps), or the centre within
   ``map_pass_m`` of an occupied map cell's centre — the one passability that the planners
   route by (`mazebot.obstacle_memory.map_pass_margin_m`; `nbv`'s lethal distance is this
   number), so that a gap they plan through is never refused by the map,
   and nearer than it is now (by 5 mm), is refused; turning in place is allowed (the disc sweeps nothing).
   The contacts are where a bumper closed (`mazebot.obstacle_memory`), counted from the edge
   that pressed (a contact point lies `CONTACT_OUT_M` outside it): the pose that pressed is
   refused coming back, not only what lies beyond it. Forward motion blocked
   names the bumper that would close (``blocked_bumper`` in the telemetry: left for a tight
   left arc, right for a tight right one, else centre); the Brain shows it pressed to the
   strategy on the next tick, so that a strategy's own bump handling (back off, turn, remember
   the contact) runs a few centimetres before the contact instead of at it. A strategy that
   navigates by its bumpers (``navigates_by_bumpers``: ``grid``, the report's algorithm) runs
   without this rule, so that it stays the report's: with it, ``grid`` met the fake presses
   in corners over and over (random mazes 1–2, ``odom``: coverage 0.92/0.91 → 0.61/0.70).

The limits commanded sit ``speed_margin_frac`` under the rule's. No clock, no I/O.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from mazebot.contacts import CONTACT_OUT_M
from mazebot.mapping.grid import OccupancyGrid
from mazebot.msgs import Observation, Pose2D, Twist
from mazebot.obstacle_memory import (
    GridQuery,
    LayerDistances,
    Motion,
    ObstacleMemory,
    ScanGeometry,
    map_pass_margin_m,
)
from mazebot.safety_config import SafetyConfig
from mazebot.sections import ContestConfig, LaserConfig, RobotConfig, SimConfig
from mazebot.seen_memory import SeenMemory

ARC_SEGMENTS = 4  # the look-ahead arc as a polyline of this many segments
CURV_MAX = 20.0  # the tightest look-ahead arc, 1/m (a 5 cm radius: nearly in place)
BLOCK_TOLERANCE_M = 0.005  # "nearer than now": by more than this (the map's cells are coarse)
BLOCK_SIDE_CURV = 3.0  # a blocked arc this tight (1/m, turning left > 0) is the side bumper's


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


class Governor:
    """Filters the desired twist each tick; see the module docstring for the rules."""

    def __init__(self, config: GovernorSections, *, blocking: bool = True) -> None:
        """`blocking=False` turns rule 7 (``blocked``) off: for a strategy that navigates by
        its bumpers (``grid``, the report's algorithm), which the rule would otherwise change."""
        self.config = config
        self.blocking = blocking
        self.memory = self._new_memory()  # the run's one obstacle memory (kept by `reset`)
        self.reset()

    def reset(self) -> None:
        """Forget the run so far; the obstacle memory is cleared in place (strategies hold it)."""
        self._last_odom: Pose2D | None = None
        self._jump_until_s = -math.inf
        self._last_scan_arrival_s: float | None = None
        self._nan_since_s: float | None = None
        self.memory.reset()

    def _new_memory(self) -> ObstacleMemory:
        c = self.config
        la, sc = c.laser, c.safety
        geometry = ScanGeometry(
            la.angle_min_rad, la.angle_increment_rad, la.range_min_m, la.range_max_m,
            la.mount_x_m, sc.nan_beam_is_near,
        )  # fmt: skip
        # the scan's beam layout comes with each scan; the laser section's is the default
        seen = SeenMemory(
            sc.seen_s, sc.seen_size_m, sc.seen_resolution_m, sc.seen_reach_m, sc.memory_stride
        )
        return ObstacleMemory(
            c.robot.radius_m, geometry, sc.memory_s, sc.memory_stride, seen,
            clear_margin_m=sc.memory_clear_margin_m, clear_width_m=sc.memory_clear_width_m,
        )  # fmt: skip

    # -- helpers -------------------------------------------------------------------------
    def _distances(
        self, obs: Observation, grid: OccupancyGrid, length_m: float, curvature: float,
        t_s: float, beyond_m: float, memory_s: float | None = None,
    ) -> LayerDistances:  # fmt: skip
        """The least centre distance per layer along `length_m` of travel (map layer: cells
        within `beyond_m` + the robot's radius of the centre)."""
        c = self.config
        p, q = obs.pose, obs.odom.pose
        n = ARC_SEGMENTS
        query = GridQuery(
            beyond_m + c.robot.radius_m + grid.resolution_m, c.robot.radius_m,
            c.safety.unknown_is_obstacle,
        )  # fmt: skip
        return self.memory.nearest_obstacle_along(
            Motion(p.x_m, p.y_m, p.yaw_rad, length_m, curvature, n),
            Motion(q.x_m, q.y_m, q.yaw_rad, length_m, curvature, n),
            grid, query, t_s, memory_s,
        )  # fmt: skip

    def _solid_along(
        self, obs: Observation, grid: OccupancyGrid, v: float, curv: float, t_s: float
    ) -> tuple[float, float]:
        """(along, here): the least room left over the stopping distance of speed `v`, and
        where it stands — the edge's distance to the current scan, the contacts and the scan
        returns of the last ``contact_memory_s`` less ``contact_margin_m`` (a contact counted from
        the edge that pressed, `CONTACT_OUT_M` inside its point), and the centre's
        distance to an occupied map cell's centre less ``map_pass_m`` (the planners' own
        passability: `map_pass_margin_m`); negative: too near."""
        c = self.config
        stop = c.safety.horizon_ticks * abs(v) * c.sim.dt_s
        stop += v * v / (2.0 * c.robot.accel_linear_mps2)
        r = c.robot.radius_m
        out = []
        for length in (math.copysign(stop, v), 0.0):
            d = self._distances(
                obs, grid, length, curv, t_s, stop + c.safety.contact_margin_m,
                c.safety.contact_memory_s,
            )  # fmt: skip
            # a contact point lies CONTACT_OUT_M outside the edge that pressed: measured from
            # the edge itself, so the pose that pressed is refused, not only what lies beyond it
            touched = d.contacts_m - CONTACT_OUT_M
            points = min(d.scan_m, d.memory_m, touched) - r - c.safety.contact_margin_m
            out.append(min(points, map_pass_margin_m(d.map_occupied_m, grid, c.safety.map_pass_m)))
        return out[0], out[1]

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
        w_want = float(desired.angular_z) if math.isfinite(desired.angular_z) else 0.0
        # along the arc it drives (yaw per metre of travel; in place: straight ahead)
        curv = 0.0 if abs(v_want) < 1e-3 else max(-CURV_MAX, min(CURV_MAX, w_want / v_want))
        r = cfg.robot.radius_m
        self.memory.observe(
            obs.odom.pose, obs.scan, obs.scan_is_new, obs.bumpers, t_s, obs.pose, obs.scan_pose
        )
        d = self._distances(obs, grid, sign * look, curv, t_s, need + look)
        d_scan, d_mem = d.scan_m - r, min(d.memory_m, d.contacts_m) - r
        d_map, d_unk = d.map_occupied_m - r, d.map_unknown_m - r
        clearance = min(d_scan, d_map, d_mem, d_unk)
        # a map wall no current or recent return lies as near as is only as well placed as the
        # mapper's pose was when it was drawn, perhaps minutes of drift ago: more margin
        extra = sc.unconfirmed_margin_m
        unconfirmed = min(d_scan, d_mem) > d_map + extra
        need_map = need + extra if unconfirmed else need
        # the Kinect sees nothing behind: reversing is always at the near speed
        near = clearance <= need or d_map <= need_map or v_want < 0
        k = 1.0 - sc.speed_margin_frac
        cap = (con.near_speed_mps if near else con.max_speed_mps) * k
        tele.update(
            clearance_scan_m=_j(d_scan),
            clearance_map_m=_j(d_map),
            clearance_unknown_m=_j(d_unk),
            clearance_memory_m=_j(d_mem),
            clearance_m=_j(clearance),
            slow_below_m=need,
            map_unconfirmed=bool(unconfirmed),
            near=bool(near),
        )

        v = float(desired.linear_x) if math.isfinite(desired.linear_x) else 0.0
        w = float(desired.angular_z) if math.isfinite(desired.angular_z) else 0.0
        state, reason = "ok", ""
        if abs(v) > cap:
            state = "limited"
            if clearance <= need:
                reason = f"near an obstacle (clearance {clearance:.2f} m ≤ {need:.2f} m)"
            elif d_map <= need_map:
                reason = (
                    f"near a wall only the map remembers (clearance {d_map:.2f} m ≤ "
                    f"{need_map:.2f} m)"
                )
            elif near:
                reason = "reversing: the sensor sees nothing behind"
            else:
                reason = "above the contest speed limit"
        v = max(-cap, min(cap, v))
        # never drive into a remembered obstacle: motion whose stopping distance would bring
        # the edge within contact_margin_m of a return or contact, or the centre within
        # map_pass_m of an occupied cell's centre, and nearer than now, is refused
        if self.blocking and v != 0.0 and min(d_scan, d_map, d_mem) < sc.contact_margin_m + look:
            along, here = self._solid_along(obs, grid, v, curv, t_s)
            if along < 0.0 and along < here - BLOCK_TOLERANCE_M:
                # the side it would touch, for the strategy's bump handling (`blocked_bumper`)
                side = 0 if curv > BLOCK_SIDE_CURV else 2 if curv < -BLOCK_SIDE_CURV else 1
                tele["blocked_bumper"] = side if v > 0 else None
                v = 0.0
                state = "blocked"
                reason = (
                    f"a remembered obstacle {-along:.3f} m too near on the way: "
                    "no motion toward it, turning allowed"
                )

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
