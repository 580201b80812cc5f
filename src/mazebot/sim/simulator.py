"""The TurtleBot 2 simulator: a Gymnasium-style seeded `reset()` / `step(cmd)` loop.

Guarantees:
- Robot time only: each `step` advances `config.sim.dt_s`; nothing reads a wall clock.
- Determinism: the same world, config and generator seed give identical steps.
- Kinematics: differential drive, accelerations limited to the smoother's 1.0 m/s² and
  2.0 rad/s², the base stops when no command arrived for `cmd_timeout_s` (step(None) = no command).
- Contacts: the footprint disc never enters an obstacle; a move into one slides along the
  surface or stops at it, and the bumper covering the contact angle (LEFT (30°, 90°],
  CENTER [−30°, 30°], RIGHT [−90°, −30°); nothing behind) emits PRESSED, then RELEASED.
- The true pose is kept apart (`SimStep.true_pose`) for the measures; strategies never see it.
- Ground-truth speed-rule check at every physics sub-step (`SimStep.violation`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from mazebot.config import MazebotConfig
from mazebot.errors import WorldError
from mazebot.msgs import BumperEvent, LaserScan, Odometry, Pose2D, Twist, wrap_angle
from mazebot.sim.geometry import WorldGeometry
from mazebot.sim.laser import Laser
from mazebot.sim.odometry import OdometryModel
from mazebot.world.model import World

CONTACT_TOLERANCE_M = 2e-3
_BUMPER_LIMITS_RAD = (math.radians(30.0), math.radians(90.0))


@dataclass(frozen=True, slots=True)
class SimStep:
    t_s: float
    odom: Odometry
    scan: LaserScan | None  # a new scan this step, else None
    bumper_events: tuple[BumperEvent, ...]
    bumpers: tuple[bool, bool, bool]  # left, center, right pressed now
    true_pose: Pose2D  # world frame
    true_velocity: Twist  # average over the step
    contact: bool
    min_edge_m: float  # smallest true edge-to-obstacle distance during the step
    max_speed_mps: float  # largest true speed during the step
    violation: bool  # the contest speed rule broken during the step
    penetration_m: float  # deepest overlap of footprint and obstacle (0 in a correct sim)


def bumper_for_angle(angle_rad: float) -> int | None:
    """The bumper covering a contact at `angle_rad` from the heading, or None (behind)."""
    a = wrap_angle(angle_rad)
    lo, hi = _BUMPER_LIMITS_RAD
    if -lo <= a <= lo:
        return BumperEvent.CENTER
    if lo < a <= hi:
        return BumperEvent.LEFT
    if -hi <= a < -lo:
        return BumperEvent.RIGHT
    return None


class Simulator:
    def __init__(self, world: World, config: MazebotConfig, rng: np.random.Generator) -> None:
        if world.start is None:
            raise WorldError(f"{world.name}: world has no start pose; add 'start:' or pass --start")
        self.world = world
        self.config = config
        self.rng = rng
        self.geometry = WorldGeometry.from_world(world)
        self.laser = Laser(config.laser, self.geometry)
        self.odometry = OdometryModel(config.odometry, rng)
        self.reset()

    # -- Gymnasium-style API -------------------------------------------------------------
    def reset(self) -> SimStep:
        assert self.world.start is not None
        self.t_s = 0.0
        self.pose = self.world.start
        self.v_mps = 0.0
        self.w_radps = 0.0
        self.cmd = Twist()
        self.last_cmd_t_s = -math.inf
        self.bumpers = (False, False, False)
        self.next_scan_t_s = 0.0
        self.odometry.reset()
        self._tick = 0
        d = self.geometry.distance(self.pose.x_m, self.pose.y_m)
        return self._observe(
            (), self.pose, Twist(), False, d - self.config.robot.radius_m, 0.0, False, 0.0
        )

    def step(self, cmd: Twist | None) -> SimStep:
        cfg, rob = self.config, self.config.robot
        if cmd is not None:
            self.cmd, self.last_cmd_t_s = cmd, self.t_s
        fresh = self.t_s - self.last_cmd_t_s < rob.cmd_timeout_s - 1e-9
        target_v = (
            float(np.clip(self.cmd.linear_x, -rob.max_linear_mps, rob.max_linear_mps))
            if fresh
            else 0.0
        )
        target_w = (
            float(np.clip(self.cmd.angular_z, -rob.max_angular_radps, rob.max_angular_radps))
            if fresh
            else 0.0
        )
        n = cfg.sim.substeps
        h = cfg.sim.dt_s / n
        start = self.pose
        half_b = 0.5 * rob.wheel_separation_m
        scale = cfg.odometry.right_wheel_scale
        min_edge, max_speed, violation, depth, contact = math.inf, 0.0, False, 0.0, False
        bearing = 0.0
        for _ in range(n):
            self.v_mps += float(
                np.clip(
                    target_v - self.v_mps, -rob.accel_linear_mps2 * h, rob.accel_linear_mps2 * h
                )
            )
            self.w_radps += float(
                np.clip(
                    target_w - self.w_radps,
                    -rob.accel_angular_radps2 * h,
                    rob.accel_angular_radps2 * h,
                )
            )
            left = (self.v_mps - self.w_radps * half_b) * h
            right = (self.v_mps + self.w_radps * half_b) * h
            true_right = right * scale
            ds = 0.5 * (left + true_right)
            dyaw = (true_right - left) / rob.wheel_separation_m
            before = self.pose
            self.pose = self._move(before, ds, dyaw)
            self.odometry.update(left, right, self.pose.yaw_rad - before.yaw_rad, h)
            d, bearing = self.geometry.nearest(self.pose.x_m, self.pose.y_m)
            edge = d - rob.radius_m
            depth = max(depth, -edge)
            contact = edge <= CONTACT_TOLERANCE_M
            speed = math.hypot(self.pose.x_m - before.x_m, self.pose.y_m - before.y_m) / h
            min_edge, max_speed = min(min_edge, edge), max(max_speed, speed)
            violation |= self._breaks_rule(speed, edge)
        self.t_s = round(self.t_s + cfg.sim.dt_s, 9)
        self._tick += 1
        events = self._update_bumpers(contact, bearing - self.pose.yaw_rad)
        dt = cfg.sim.dt_s
        dx, dy = self.pose.x_m - start.x_m, self.pose.y_m - start.y_m
        v_true = (dx * math.cos(start.yaw_rad) + dy * math.sin(start.yaw_rad)) / dt
        w_true = wrap_angle(self.pose.yaw_rad - start.yaw_rad) / dt
        return self._observe(
            events, self.pose, Twist(v_true, w_true), contact, min_edge, max_speed, violation, depth
        )

    # -- internals -----------------------------------------------------------------------
    def _breaks_rule(self, speed_mps: float, edge_m: float) -> bool:
        c = self.config.contest
        limit = c.near_speed_mps if edge_m < c.near_distance_m else c.max_speed_mps
        return speed_mps > limit + 1e-6

    def _move(self, pose: Pose2D, ds: float, dyaw: float) -> Pose2D:
        """Advance by arc (ds, dyaw); never deeper into an obstacle: slide, else stop."""
        r = self.config.robot.radius_m
        mid = pose.yaw_rad + 0.5 * dyaw
        dx, dy = ds * math.cos(mid), ds * math.sin(mid)
        yaw = wrap_angle(pose.yaw_rad + dyaw)
        d0 = self.geometry.distance(pose.x_m, pose.y_m)
        floor = min(r, d0)  # where we already are is allowed (numerically at the surface)
        if self.geometry.distance(pose.x_m + dx, pose.y_m + dy) >= floor:
            return Pose2D(pose.x_m + dx, pose.y_m + dy, yaw)
        # advance to the surface: the largest fraction of the move that stays outside
        lo, hi = 0.0, 1.0
        for _ in range(14):
            f = 0.5 * (lo + hi)
            if self.geometry.distance(pose.x_m + f * dx, pose.y_m + f * dy) >= floor:
                lo = f
            else:
                hi = f
        px, py = pose.x_m + lo * dx, pose.y_m + lo * dy
        # then slide: the rest of the move without its component towards the surface
        rx, ry = (1.0 - lo) * dx, (1.0 - lo) * dy
        _, b = self.geometry.nearest(px, py)
        ux, uy = math.cos(b), math.sin(b)
        into = rx * ux + ry * uy
        if into > 0:
            sx, sy = rx - into * ux, ry - into * uy
            if self.geometry.distance(px + sx, py + sy) >= floor:
                return Pose2D(px + sx, py + sy, yaw)
        return Pose2D(px, py, yaw)

    def _update_bumpers(self, contact: bool, angle_rad: float) -> tuple[BumperEvent, ...]:
        which = bumper_for_angle(angle_rad) if contact else None
        now = tuple(which == i for i in range(3))
        events = []
        for i in range(3):
            if now[i] != self.bumpers[i]:
                state = BumperEvent.PRESSED if now[i] else BumperEvent.RELEASED
                events.append(BumperEvent(self.t_s, i, state))
        self.bumpers = (bool(now[0]), bool(now[1]), bool(now[2]))
        return tuple(events)

    def _observe(
        self, events, pose, true_vel, contact, min_edge, max_speed, violation, depth
    ) -> SimStep:
        scan = None
        if self.t_s + 1e-9 >= self.next_scan_t_s:
            scan = self.laser.scan(pose, self.t_s, self.rng)
            self.next_scan_t_s += 1.0 / self.config.laser.rate_hz
        odom = Odometry(self.t_s, self.odometry.pose, Twist(self.v_mps, self.w_radps))
        return SimStep(
            t_s=self.t_s,
            odom=odom,
            scan=scan,
            bumper_events=events,
            bumpers=self.bumpers,
            true_pose=pose,
            true_velocity=true_vel,
            contact=contact,
            min_edge_m=float(min_edge),
            max_speed_mps=float(max_speed),
            violation=bool(violation),
            penetration_m=float(max(depth, 0.0)),
        )
