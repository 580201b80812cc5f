"""The odometry at a scan's stamp, from a short history of odometry messages.

The ROS node gets scans and odometry on two topics, each delivered when the machine gets to
it: on a busy machine (a bag replayed beside a benchmark) the newest odometry at a tick may be
a tick ahead of the newest scan or behind it. Paired with the newest odometry, a scan taken
while turning is placed up to a tick's turn off, and the scan-to-scan check
(`mazebot.mapping.scan_jump`) reads that as the robot being moved (a new map at every turn).
`OdomHistory` keeps the last `span_s` of odometry and gives the pose at any stamp inside it:

- between two messages: x, y and the twist interpolated linearly, the yaw along the shorter
  way round (wrapped), stamped with the asked stamp;
- before the first or after the last kept message by at most `nearest_s`: that message as it is;
- after the last by more (its odometry has not arrived yet): *wait* — ask again later;
- before the first by more (older than anything kept): *dropped*, with the reason.

Messages arrive in stamp order; one older than the newest kept is ignored (counted), and one
more than `span_s` older than that (the clock was restarted, a bag played again) starts the
history afresh. Pure: no clock, no ROS.
"""

from __future__ import annotations

import bisect
from collections import deque
from dataclasses import dataclass

from mazebot.angles import wrap_angle
from mazebot.msgs import Odometry, Pose2D, Twist

SPAN_S = 1.0  # odometry kept, s of its stamps
NEAREST_S = 0.05  # a stamp this far outside the history takes the nearest message, s

INTERPOLATED, NEAREST, WAIT = "interpolated", "nearest", "wait"
TOO_OLD = "older than the odometry kept"


@dataclass(frozen=True, slots=True)
class Paired:
    odom: Odometry | None  # the odometry at the stamp; None when waiting or dropped
    how: str  # INTERPOLATED, NEAREST, WAIT or why it was dropped (TOO_OLD)


def interpolate(a: Odometry, b: Odometry, stamp_s: float) -> Odometry:
    """The odometry at `stamp_s` between `a` and `b` (a.stamp_s ≤ stamp_s ≤ b.stamp_s)."""
    span = b.stamp_s - a.stamp_s
    f = 0.0 if span <= 0.0 else (stamp_s - a.stamp_s) / span
    pa, pb = a.pose, b.pose
    pose = Pose2D(
        pa.x_m + f * (pb.x_m - pa.x_m),
        pa.y_m + f * (pb.y_m - pa.y_m),
        wrap_angle(pa.yaw_rad + f * wrap_angle(pb.yaw_rad - pa.yaw_rad)),
    )
    ta, tb = a.twist, b.twist
    twist = Twist(
        ta.linear_x + f * (tb.linear_x - ta.linear_x),
        ta.angular_z + f * (tb.angular_z - ta.angular_z),
    )
    return Odometry(stamp_s, pose, twist)


class OdomHistory:
    def __init__(self, span_s: float = SPAN_S, nearest_s: float = NEAREST_S) -> None:
        self.span_s, self.nearest_s = span_s, nearest_s
        self._msgs: deque[Odometry] = deque()
        self._stamps: deque[float] = deque()
        self.out_of_order = 0  # messages ignored: older than the newest kept

    def add(self, odom: Odometry) -> None:
        if self._stamps and odom.stamp_s <= self._stamps[-1]:
            if odom.stamp_s >= self._stamps[-1] - self.span_s:
                self.out_of_order += 1
                return
            self._msgs.clear(), self._stamps.clear()  # the clock went back: start again
        self._msgs.append(odom)
        self._stamps.append(odom.stamp_s)
        while self._stamps[0] < odom.stamp_s - self.span_s:
            self._msgs.popleft(), self._stamps.popleft()

    @property
    def newest(self) -> Odometry | None:
        return self._msgs[-1] if self._msgs else None

    def at(self, stamp_s: float) -> Paired:
        """The odometry at `stamp_s` (see the module's rules)."""
        if not self._msgs:
            return Paired(None, WAIT)
        first, last = self._stamps[0], self._stamps[-1]
        if stamp_s > last:
            near = stamp_s - last <= self.nearest_s
            return Paired(self._msgs[-1], NEAREST) if near else Paired(None, WAIT)
        if stamp_s < first:
            near = first - stamp_s <= self.nearest_s
            return Paired(self._msgs[0], NEAREST) if near else Paired(None, TOO_OLD)
        i = bisect.bisect_left(self._stamps, stamp_s)
        if self._stamps[i] == stamp_s:
            return Paired(self._msgs[i], INTERPOLATED)
        return Paired(interpolate(self._msgs[i - 1], self._msgs[i], stamp_s), INTERPOLATED)
