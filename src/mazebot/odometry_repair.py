"""Odometry kept continuous across jumps and resets (a Kobuki reboot restarts it at zero).

`OdometryRepair.update(odom)` returns the odometry the rest of the brain uses — the mapper, the
strategy and the governor's scan memory — and, on the message where it happened, why it had
to repair it. A step that the base cannot have made since the previous message (more than
`max_linear_mps` · Δt + `slack_m`, or a turn beyond `max_angular_radps` · Δt + `slack_rad`) is
a jump: the repaired odometry then continues from its previous pose by the motion the base's
own twist reports for Δt, and keeps the new offset for every later message. A message older
than the previous one (the ROS node senses each scan with the odometry at its stamp,
`mazebot.ros.odom_at_stamp`, then the newest) is judged by the same bound over |Δt|. A message that is
not finite is replaced by the previous repaired pose. Pure; time arrives with the messages.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from mazebot.msgs import Odometry, Pose2D, wrap_angle


@dataclass(frozen=True, slots=True)
class Repaired:
    odom: Odometry
    fault: str | None  # why this message was repaired, None when it was not


class OdometryRepair:
    def __init__(
        self,
        max_linear_mps: float,
        max_angular_radps: float,
        slack_m: float = 0.05,
        slack_rad: float = 0.15,
    ) -> None:
        self.max_linear_mps = max_linear_mps
        self.max_angular_radps = max_angular_radps
        self.slack_m = slack_m
        self.slack_rad = slack_rad
        self._fix = Pose2D()
        self._raw: Odometry | None = None
        self._out: Pose2D | None = None
        self.repairs = 0

    def update(self, odom: Odometry) -> Repaired:
        p = odom.pose
        if not all(math.isfinite(v) for v in (p.x_m, p.y_m, p.yaw_rad)):
            last = self._out or Pose2D()
            return Repaired(Odometry(odom.stamp_s, last, odom.twist), "odometry is not finite")
        fault = None
        prev = self._raw
        if prev is not None and self._out is not None:
            dt = abs(odom.stamp_s - prev.stamp_s)  # older than the last (a scan's, ROS): back
            step_m = math.hypot(p.x_m - prev.pose.x_m, p.y_m - prev.pose.y_m)
            turn = abs(wrap_angle(p.yaw_rad - prev.pose.yaw_rad))
            if (
                step_m > self.max_linear_mps * dt + self.slack_m
                or turn > self.max_angular_radps * dt + self.slack_rad
            ):
                tw, back = odom.twist, odom.stamp_s - prev.stamp_s
                moved = self._out.compose(Pose2D(tw.linear_x * back, 0.0, tw.angular_z * back))
                self._fix = moved.compose(p.inverse())
                self.repairs += 1
                kind = "reset to zero" if math.hypot(p.x_m, p.y_m) < 1e-3 else "jumped"
                fault = (
                    f"odometry {kind} ({step_m:.2f} m, {math.degrees(turn):.0f}° in "
                    f"{dt:.2f} s): re-anchored to the previous pose"
                )
        out = p if self._fix == Pose2D() else self._fix.compose(p)
        self._raw, self._out = odom, out
        if fault is None and self._fix == Pose2D():
            return Repaired(odom, None)
        return Repaired(Odometry(odom.stamp_s, out, odom.twist), fault)
