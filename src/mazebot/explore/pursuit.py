"""Pure pursuit along a planned path: the twist that steers a robot at `pose` along `path`.

Shared by the strategies that follow paths (`frontier`) and by the return home. It aims at the
first path point at least `lookahead_m` beyond the point nearest the robot, turns in place when
that point lies more than 0.7 rad off the heading, and slows down within 0.4 m of the goal.
"""

from __future__ import annotations

import math

import numpy as np

from mazebot.msgs import Pose2D, Twist, wrap_angle


def pursue(
    path: list[tuple[float, float]],
    pose: Pose2D,
    d_goal_m: float,
    *,
    lookahead_m: float,
    speed_mps: float,
    turn_radps: float,
) -> Twist:
    pts = np.asarray(path)
    d = np.hypot(pts[:, 0] - pose.x_m, pts[:, 1] - pose.y_m)
    k = int(np.argmin(d))
    ahead = np.flatnonzero(d[k:] >= lookahead_m)
    tx, ty = pts[k + ahead[0]] if len(ahead) else pts[-1]
    err = wrap_angle(math.atan2(ty - pose.y_m, tx - pose.x_m) - pose.yaw_rad)
    if abs(err) > 0.7:
        return Twist(0.0, math.copysign(turn_radps, err))
    v = speed_mps * max(0.0, math.cos(err)) * min(1.0, d_goal_m / 0.4 + 0.3)
    return Twist(v, float(np.clip(2.0 * err, -turn_radps, turn_radps)))
