"""Getting out when pinned: the heading that leads away from everything near the robot.

A robot wedged between remembered geometry (a drifted map cell in front, a wall's flank
behind) can have every forward and backward motion refused by the governor's `blocked` rule
while turning on the spot stays allowed. Backing off after the stand-in bump then goes nowhere,
the route points back into the wedge, and the run stands still to the time limit (random
maze 32: 120 s of alternating "bumper" and "exploring" at one pose). `escape_heading` gives the
direction to face before driving out (`surroundings` gathers what is near: map cells,
contacts, remembered returns, in one frame): the sum of unit vectors pointing away from every point
nearer than `reach_m`, weighted by the inverse square of the edge gap, so the nearest contact
dominates and a wedge's two sides cancel to its open mouth. `escape_turn` turns to face it
so that a contact on a side bumper slides back along the body, never across the front: turning
the short way would sweep the front bumpers over it, one press each (random maze 2, seed 2:
three presses of one contact). `plan_escape` puts these together into an `Escape`, and
`escape_move` says, tick by tick, whether to turn, drive out or stop. Pure: points in, an angle
out.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np

from mazebot.mapping.grid import OCCUPIED, OccupancyGrid
from mazebot.msgs import Pose2D, wrap_angle


def escape_turn(err_rad: float, bumpers: tuple[bool, bool, bool]) -> float:
    """The signed rotation (rad) that turns the robot by `err_rad` (wrapped) to face the escape
    heading, the way that moves a pressed side bumper's contact back along the body: a contact
    on the right turns it left (counter-clockwise), one on the left turns it right, and with
    none or both pressed (a contact ahead) the shorter way. The long way round is
    `err_rad` ∓ 2π."""
    left, _, right = bumpers
    if right and not left and err_rad < 0.0:
        return err_rad + 2.0 * math.pi
    if left and not right and err_rad > 0.0:
        return err_rad - 2.0 * math.pi
    return err_rad


def occupied_near(grid: OccupancyGrid, pose: Pose2D, reach_m: float) -> np.ndarray:
    """Centres of the occupied map cells within `reach_m` of the pose (map frame), shape (n, 2)."""
    res = grid.resolution_m
    r0, c0 = (int(v) for v in grid.world_to_cell(np.array(pose.x_m), np.array(pose.y_m)))
    k = int(math.ceil(reach_m / res)) + 1
    ra, rb = max(0, r0 - k), min(grid.height, r0 + k + 1)
    ca, cb = max(0, c0 - k), min(grid.width, c0 + k + 1)
    rr, cc = np.nonzero(grid.data[ra:rb, ca:cb] == OCCUPIED)
    xs = grid.origin_x_m + (cc + ca + 0.5) * res
    ys = grid.origin_y_m + (rr + ra + 0.5) * res
    return np.column_stack([xs, ys])


def escape_heading(
    rel_pts: np.ndarray, radius_m: float, reach_m: float, fallback_rad: float
) -> float:
    """The heading (rad, the frame of `rel_pts`) pointing away from the points (robot-centred
    offsets, shape (n, 2)) within `reach_m`; `fallback_rad` when none are near or they cancel."""
    if len(rel_pts) == 0:
        return fallback_rad
    d = np.hypot(rel_pts[:, 0], rel_pts[:, 1])
    near = (d < reach_m) & (d > 1e-6)
    if not near.any():
        return fallback_rad
    p, dn = rel_pts[near], d[near]
    gap = np.maximum(dn - radius_m, 0.01)
    wgt = 1.0 / (gap * gap * dn)
    vx, vy = -float(np.sum(p[:, 0] * wgt)), -float(np.sum(p[:, 1] * wgt))
    if math.hypot(vx, vy) < 1e-3 * float(np.sum(wgt * dn)):
        return fallback_rad
    return math.atan2(vy, vx)


def surroundings(
    grid: OccupancyGrid,
    pose: Pose2D,
    odom_pose: Pose2D,
    contacts_xy: np.ndarray,
    returns_rel: np.ndarray,
    reach_m: float,
) -> np.ndarray:
    """Everything near the robot as offsets from it in the map frame, shape (n, 2): the occupied
    map cells within `reach_m`, the contacts (map frame, shape (k, 2)) and the remembered
    returns (`returns_rel`: offsets in the odometry frame at `odom_pose`, rotated here into the
    map frame at `pose`)."""
    pts = [occupied_near(grid, pose, reach_m) - (pose.x_m, pose.y_m)]
    if len(contacts_xy):
        pts.append(contacts_xy - (pose.x_m, pose.y_m))
    if len(returns_rel):
        a = pose.yaw_rad - odom_pose.yaw_rad
        ca, sa = math.cos(a), math.sin(a)
        rx, ry = returns_rel[:, 0], returns_rel[:, 1]
        pts.append(np.column_stack([ca * rx - sa * ry, sa * rx + ca * ry]))
    return np.concatenate(pts)


@dataclass(frozen=True, slots=True)
class Escape:
    """Face `yaw_rad` (turning the way `sign`, 0: the shorter way), then drive out from
    (`x_m`, `y_m`); over at `until_s`."""

    yaw_rad: float
    x_m: float
    y_m: float
    until_s: float
    sign: float


def plan_escape(
    rel_pts: np.ndarray,
    pose: Pose2D,
    bumpers: tuple[bool, bool, bool],
    radius_m: float,
    reach_m: float,
    turn_radps: float,
    until_s: float,
) -> Escape:
    """The escape from `pose` away from `rel_pts` (`surroundings`), over at `until_s` plus the
    time the long way round adds at `turn_radps`."""
    yaw = escape_heading(rel_pts, radius_m, reach_m, wrap_angle(pose.yaw_rad + math.pi))
    err = wrap_angle(yaw - pose.yaw_rad)
    turn = escape_turn(err, bumpers)  # a side contact slides back, not across the front
    extra_s = (abs(turn) - abs(err)) / turn_radps
    sign = 0.0 if turn == err else math.copysign(1.0, turn)
    return Escape(yaw, pose.x_m, pose.y_m, until_s + extra_s, sign)


@dataclass(frozen=True, slots=True)
class EscapeStep:
    """One tick of an escape: `move` "over", "turn" (on the spot, the way `way`: ±1) or
    "drive" (out, steering by `err_rad`, the heading error); `err_rad` is always the heading
    error to the escape's yaw (0 when over)."""

    move: Literal["over", "turn", "drive"]
    way: float
    err_rad: float


def escape_move(esc: Escape, pose: Pose2D, t_s: float, out_m: float) -> EscapeStep:
    """The step: "over" once the time is up or the robot is `out_m` from the start; "turn"
    while it still faces more than 0.2 rad off (the planned way, else the shorter); else
    "drive"."""
    if t_s >= esc.until_s or math.hypot(pose.x_m - esc.x_m, pose.y_m - esc.y_m) >= out_m:
        return EscapeStep("over", 0.0, 0.0)
    err = wrap_angle(esc.yaw_rad - pose.yaw_rad)
    way = esc.sign if esc.sign != 0.0 else math.copysign(1.0, err)
    left = (way * err) % (2.0 * math.pi)  # still to turn that way, [0, 2π)
    if 0.2 < left < 2.0 * math.pi - 0.2:
        return EscapeStep("turn", way, err)
    return EscapeStep("drive", way, err)
