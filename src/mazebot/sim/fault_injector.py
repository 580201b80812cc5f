"""Applies a `FaultSchedule` to a simulated run: what the brain senses, and a few true effects.

The simulator stays ideal apart from three small hooks (`right_wheel_scale`, `lift_to`,
`nudge_yaw`): the veer and the contact slip, and a kidnap, change the true motion. Every other
fault changes only what the brain receives (`sense`): a dropped scan, NaN/inf beams, a phantom
disc in the beams, odometry jumped or reset (reported = fix ⊕ true odometry), a bumper held
pressed (with its PRESSED/RELEASED events), and under `lag` the brain's input held back and
delivered in bunches every k-th tick (the runner skips the brain on the ticks in between, so
the base keeps its last command until its timeout). The true fields of a `SimStep` (pose,
contacts, violations) are never altered: the measures see the real robot.

Each start and end of a fault is logged (`notes`, `log`) for telemetry and run.json.
Deterministic given the generator.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np

from mazebot.msgs import BumperEvent, LaserScan, Odometry, Pose2D
from mazebot.sim.faults import FaultEvent, FaultSchedule
from mazebot.sim.simulator import SimStep, Simulator

KIDNAP_CLEARANCE_M = 0.30  # the edge clear of every surface where a kidnapped robot lands:
# outside the 0.25 m speed-rule band, since no brain can know a wall beside it that it never saw


class FaultInjector:
    def __init__(self, schedule: FaultSchedule, sim: Simulator, rng: np.random.Generator) -> None:
        self.schedule = schedule
        self.sim = sim
        self.rng = rng
        self._pending = [e for e in schedule.events if e.kind != "veer"]
        self._active: list[FaultEvent] = []
        self._ghosts: dict[int, tuple[float, float, float]] = {}  # id(event) -> x, y, r
        self._fix = Pose2D()
        self._queue: list[SimStep] = []
        self._lag: tuple[FaultEvent, int] | None = None  # the spell and its first tick
        self._tick = 0
        self._sensed_bumpers = (False, False, False)
        self.log: list[dict[str, Any]] = []
        self.notes: list[dict[str, Any]] = []  # this tick's starts and ends
        veer = schedule.veer
        if veer is not None:
            sim.right_wheel_scale = veer.right_wheel_scale
        self._slip_rad = 0.0 if veer is None else veer.slip_yaw_rad

    # -- the tick ---------------------------------------------------------------------------
    def sense(self, raw: SimStep) -> list[SimStep]:
        """What the brain receives after this step, oldest first ([] while lag holds it)."""
        self._tick += 1
        self.notes = []
        t = raw.t_s
        for e in [e for e in self._active if e.end_s <= t + 1e-9]:
            self._active.remove(e)
            self._note(t, e, "end")
        while self._pending and self._pending[0].start_s <= t + 1e-9:
            self._start(self._pending.pop(0), raw)
        if self._slip_rad > 0 and raw.contact:
            self.sim.nudge_yaw(float(self.rng.normal(0.0, self._slip_rad)))
        seen = self._sensed(raw)
        lag = next((e for e in self._active if e.kind == "lag"), None)
        if lag is None:
            self._lag = None
            out, self._queue = [*self._queue, seen], []
            return out
        if self._lag is None or self._lag[0] is not lag:
            self._lag = (lag, self._tick)
        self._queue.append(seen)
        if (self._tick - self._lag[1]) % lag.bunch_ticks == 0:
            out, self._queue = self._queue, []
            return out
        return []

    @property
    def active(self) -> list[str]:
        """One line per fault active now (the veer included)."""
        veer = self.schedule.veer
        return ([veer.describe()] if veer else []) + [e.describe() for e in self._active]

    def telemetry(self) -> dict[str, Any]:
        """This tick's starts and ends (`events`) and the last few (`recent`: a dashboard that
        skips frames still shows them)."""
        return {
            "preset": self.schedule.name,
            "active": self.active,
            "events": self.notes,
            "recent": self.log[-6:],
        }

    # -- starting a fault -------------------------------------------------------------------
    def _start(self, e: FaultEvent, raw: SimStep) -> None:
        detail = ""
        if e.kind == "odom_jump":
            self._fix = Pose2D(e.dx_m, e.dy_m, e.dyaw_rad).compose(self._fix)
        elif e.kind == "odom_reset":
            self._fix = raw.odom.pose.inverse()
        elif e.kind == "kidnap":
            detail = self._kidnap(e, raw.true_pose)
        elif e.kind == "ghost":
            self._ghosts[id(e)] = self._place_ghost(e, raw.true_pose)
        self._note(raw.t_s, e, "start", detail)
        if e.duration_s > 0:
            self._active.append(e)

    def _note(self, t_s: float, e: FaultEvent, phase: str, detail: str = "") -> None:
        what = e.describe() + (f" ({detail})" if detail else "")
        note = {"t_s": round(t_s, 3), "kind": e.kind, "phase": phase, "what": what}
        self.notes.append(note)
        self.log.append(note)

    def _kidnap(self, e: FaultEvent, pose: Pose2D) -> str:
        """Lift the robot to a free place near the drawn one; '' or why it was not moved."""
        geo, r = self.sim.geometry, self.sim.config.robot.radius_m + KIDNAP_CLEARANCE_M
        for k in range(12):  # the drawn direction first, then around it
            a = e.direction_rad + (k + 1) // 2 * (1 if k % 2 else -1) * math.pi / 6
            for d in np.linspace(e.distance_m, 0.3 * e.distance_m, 5):
                x, y = pose.x_m + d * math.cos(a), pose.y_m + d * math.sin(a)
                if geo.distance(x, y) >= r:
                    self.sim.lift_to(Pose2D(x, y, pose.yaw_rad + e.turn_rad))
                    return f"put down {d:.2f} m away"
        return "no free place: not moved"

    def _place_ghost(self, e: FaultEvent, pose: Pose2D) -> tuple[float, float, float]:
        ox, oy = self.sim.laser.origin(pose)
        a = pose.yaw_rad + e.bearing_rad
        free = float(self.sim.geometry.cast(ox, oy, np.array([a]), e.range_m + 1.0)[0])
        d = min(e.range_m, free - e.radius_m - 0.05)
        return ox + d * math.cos(a), oy + d * math.sin(a), e.radius_m

    # -- the sensed step --------------------------------------------------------------------
    def _sensed(self, raw: SimStep) -> SimStep:
        odom = raw.odom
        if self._fix != Pose2D():
            odom = Odometry(odom.stamp_s, self._fix.compose(odom.pose), odom.twist)
        scan = raw.scan
        if scan is not None:
            scan = self._scan(scan, raw.true_pose)
        bumpers = raw.bumpers
        stuck = {e.bumper for e in self._active if e.kind == "stuck_bumper"}
        if stuck:
            bumpers = tuple(b or i in stuck for i, b in enumerate(bumpers))  # type: ignore[assignment]
        events = tuple(
            BumperEvent(raw.t_s, i, BumperEvent.PRESSED if now else BumperEvent.RELEASED)
            for i, (now, before) in enumerate(zip(bumpers, self._sensed_bumpers, strict=True))
            if now != before
        )
        self._sensed_bumpers = bumpers
        if odom is raw.odom and scan is raw.scan and not stuck and events == raw.bumper_events:
            return raw
        return dataclasses.replace(raw, odom=odom, scan=scan, bumpers=bumpers, bumper_events=events)

    def _scan(self, scan: LaserScan, pose: Pose2D) -> LaserScan | None:
        kinds = {e.kind for e in self._active}
        if "dropout" in kinds:
            return None
        if not kinds & {"nan_burst", "ghost"}:
            return scan
        r = np.array(scan.ranges, dtype=np.float64)
        n = len(r)
        for e in self._active:
            if e.kind == "nan_burst":
                r[int(e.from_frac * n) : max(int(e.to_frac * n), int(e.from_frac * n) + 1)] = (
                    e.value
                )
            elif e.kind == "ghost":
                self._ghost_beams(r, scan, pose, self._ghosts[id(e)])
        r.setflags(write=False)
        return dataclasses.replace(scan, ranges=r)

    def _ghost_beams(
        self, r: np.ndarray, scan: LaserScan, pose: Pose2D, ghost: tuple[float, float, float]
    ) -> None:
        """Beams that meet the phantom disc before anything else read it (in place)."""
        ox, oy = self.sim.laser.origin(pose)
        gx, gy, gr = ghost
        a = pose.yaw_rad + scan.angles_rad
        ux, uy = np.cos(a), np.sin(a)
        cx, cy = gx - ox, gy - oy
        b = ux * cx + uy * cy
        disc = b * b - (cx * cx + cy * cy - gr * gr)
        hit = disc >= 0
        t = np.where(hit, b - np.sqrt(np.maximum(disc, 0.0)), np.inf)
        hit &= (t > 0) & ((t < r) | np.isnan(r))
        r[hit & (t >= scan.range_min)] = t[hit & (t >= scan.range_min)]
        r[hit & (t < scan.range_min)] = np.nan
