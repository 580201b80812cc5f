"""The governor's fault rules: stop, or slow, while the brain cannot trust what it knows.

`FaultGuard.step` runs after `Governor.step` on the same tick and can only make its output
stricter (a stop, a lower speed cap), never looser, so every guarantee of `mazebot.safety`
still holds. In priority order, below the time limit:

1. ``map_lost`` — the brain declared the map lost (`mazebot.mapping.trust`) and started a new
   one: stand still for ``recovery.map_lost_hold_s``.
2. ``odom_jump`` — odometry jumped or was reset (`mazebot.odometry_repair` re-anchored it):
   stand still for ``safety.odom_jump_hold_s``.
3. ``map_suspect`` — the scan contradicts the map at the estimated pose: stand still until it
   clears (or is declared lost).
4. ``pose_doubt`` — the first scan(s) contradicting the map (`mapping.trust`'s cheap *doubt*:
   a few returns on mapped free space or seen through mapped walls): the pose the map, the
   obstacle memory and the seen-free memory are all placed by may be wrong, so a wall beside
   the robot may be where nothing is remembered — hold |v| to the near speed (a creep, 0.09 m/s)
   while it lasts: the speed rule cannot be broken whatever the map says, and the robot keeps
   looking, so the doubt clears or grows into *suspect* on more scans.
5. ``late_ticks`` — a tick came more than ``recovery.lag_gap_factor`` ticks after the one before
   (a loaded laptop: the base runs the last command until its timeout): hold |v| to the near
   speed for ``recovery.lag_hold_s``, so travel between decisions can never break the rule.
6. ``bumper_stuck`` — a bumper pressed for ``recovery.bumper_stuck_s`` while the scan sees
   nothing within 0.3 m ahead, or still pressed after the odometry moved
   ``recovery.bumper_stuck_moved_m`` from where the press began (a real contact releases once
   the robot backs away from it): named as suspect; the bumper rule (no forward motion) stays.
   `strategy_bumpers` then hides it from the strategy until it releases, so a strategy does not
   keep backing away, and `stuck` tells the Brain not to lay its contact points (turning in
   place with it pressed laid a ring of phantom contacts round the robot).

No clock, no I/O.
"""

from __future__ import annotations

import math
from typing import Any

from mazebot.mapping.trust import TrustReport
from mazebot.msgs import Observation, Twist
from mazebot.recovery_config import RecoveryConfig
from mazebot.safety import GovernorOutput
from mazebot.safety_config import SafetyConfig
from mazebot.sections import ContestConfig, SimConfig

STUCK_CLEAR_AHEAD_M = 0.3


class FaultGuard:
    def __init__(
        self, recovery: RecoveryConfig, safety: SafetyConfig, contest: ContestConfig, sim: SimConfig
    ) -> None:
        self.recovery, self.safety, self.contest, self.sim = recovery, safety, contest, sim
        self._hold_until_s = -math.inf
        self._hold: tuple[str, str] = ("", "")
        self._last_t_s: float | None = None
        self._late_until_s = -math.inf
        self._late_reason = ""
        self._pressed_since: float | None = None
        self._pressed_at: tuple[float, float] | None = None
        self._stuck = (False, False, False)  # judged stuck, hidden from the strategy

    @property
    def stuck(self) -> tuple[bool, bool, bool]:
        """The bumpers judged stuck (until each releases)."""
        return self._stuck

    def strategy_bumpers(self, bumpers: tuple[bool, bool, bool]) -> tuple[bool, bool, bool]:
        """The bumpers as the strategy should see them: those judged stuck read released."""
        self._stuck = (
            self._stuck[0] and bumpers[0], self._stuck[1] and bumpers[1],
            self._stuck[2] and bumpers[2],
        )  # fmt: skip
        return (
            bumpers[0] and not self._stuck[0], bumpers[1] and not self._stuck[1],
            bumpers[2] and not self._stuck[2],
        )  # fmt: skip

    def step(
        self,
        gov: GovernorOutput,
        obs: Observation,
        t_s: float,
        odom_fault: str | None = None,
        trust: TrustReport | None = None,
        map_lost: str | None = None,
    ) -> GovernorOutput:
        rc, dt = self.recovery, self.sim.dt_s
        gap = None if self._last_t_s is None else t_s - self._last_t_s
        self._last_t_s = t_s
        if gap is not None and gap > rc.lag_gap_factor * dt + 1e-9:
            self._late_until_s = t_s + rc.lag_hold_s
            self._late_reason = f"ticks arriving late ({gap:.2f} s apart): held to the near speed"
        self._pressed_since = (
            (self._pressed_since if self._pressed_since is not None else t_s)
            if any(obs.bumpers)
            else None
        )
        op = obs.odom.pose
        if self._pressed_since is None:
            self._pressed_at = None
        elif self._pressed_at is None:
            self._pressed_at = (op.x_m, op.y_m)
        moved = (
            0.0 if self._pressed_at is None
            else math.hypot(op.x_m - self._pressed_at[0], op.y_m - self._pressed_at[1])
        )  # fmt: skip
        tele = dict(gov.telemetry)
        if trust is not None and trust.contradicting_frac is not None:
            tele["map_contradiction"] = round(trust.contradicting_frac, 3)
        if gov.state == "time_limit":
            return gov
        if map_lost is not None:
            self._hold_until_s = t_s + rc.map_lost_hold_s
            self._hold = ("map_lost", f"{map_lost}; started a new map")
        elif odom_fault is not None:
            self._hold_until_s = t_s + self.safety.odom_jump_hold_s
            self._hold = ("odom_jump", odom_fault)
        if t_s < self._hold_until_s - 1e-9 or map_lost is not None or odom_fault is not None:
            return _stop(*self._hold, tele)
        if trust is not None and trust.state == "suspect":
            return _stop("map_suspect", trust.reason, tele)
        if trust is not None and trust.doubt_frac is not None:
            tele["map_doubt"] = round(trust.doubt_frac, 3)
        if trust is not None and trust.state == "doubt":
            why = f"pose trust low: {trust.reason}: held to the near speed"
            if (out := self._creep(gov, tele, "pose_doubt", why)) is not None:
                return out
        late = t_s < self._late_until_s
        if late and (out := self._creep(gov, tele, "late_ticks", self._late_reason)) is not None:
            return out
        if (
            gov.state == "bumper"
            and self._pressed_since is not None
            and (
                (
                    t_s - self._pressed_since >= rc.bumper_stuck_s
                    and _or_inf(tele.get("clearance_scan_m")) > STUCK_CLEAR_AHEAD_M
                )
                or moved >= rc.bumper_stuck_moved_m
            )
        ):
            held = t_s - self._pressed_since
            why = (
                f"still pressed after moving {moved:.2f} m"
                if moved >= rc.bumper_stuck_moved_m
                else f"pressed {held:.1f} s with nothing seen ahead"
            )
            reason = f"bumper {why}: a stuck bumper? no forward motion"
            tele.update(state="bumper_stuck", reason=reason)
            b = obs.bumpers
            self._stuck = (bool(b[0]), bool(b[1]), bool(b[2]))
            return GovernorOutput(gov.twist, "bumper_stuck", reason, tele)
        if tele != gov.telemetry:
            return GovernorOutput(gov.twist, gov.state, gov.reason, tele)
        return gov

    def _creep(
        self, gov: GovernorOutput, tele: dict[str, Any], state: str, reason: str
    ) -> GovernorOutput | None:
        """|v| held to the near speed (less the margin), or None when it is already under."""
        cap = self.contest.near_speed_mps * (1.0 - self.safety.speed_margin_frac)
        v = gov.twist.linear_x
        if abs(v) <= cap:
            return None
        tele.update(cap_mps=cap, state=state, reason=reason)
        twist = Twist(max(-cap, min(cap, v)), gov.twist.angular_z)
        return GovernorOutput(twist, state, reason, tele)


def _stop(state: str, reason: str, tele: dict[str, Any]) -> GovernorOutput:
    tele.update(cap_mps=0.0, state=state, reason=reason)
    return GovernorOutput(Twist(), state, reason, tele)


def _or_inf(x: float | None) -> float:
    return math.inf if x is None else float(x)
