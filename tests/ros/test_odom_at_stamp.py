"""The odometry at a scan's stamp: interpolated between the messages around it (the yaw the
short way round), the nearest within the tolerance outside them, else wait or drop."""

from __future__ import annotations

import math

import pytest

from mazebot.msgs import Odometry, Pose2D, Twist
from mazebot.ros.odom_at_stamp import INTERPOLATED, NEAREST, TOO_OLD, WAIT, OdomHistory


def history(*msgs: tuple[float, float, float]) -> OdomHistory:
    h = OdomHistory(span_s=1.0, nearest_s=0.05)
    for t, x, yaw in msgs:
        h.add(Odometry(t, Pose2D(x, 2.0 * x, yaw), Twist(x, yaw)))
    return h


def test_a_stamp_between_two_messages_is_interpolated() -> None:
    h = history((10.0, 0.0, 0.0), (10.1, 0.1, 0.2), (10.2, 0.2, 0.4))
    p = h.at(10.125)
    assert p.how == INTERPOLATED and p.odom is not None and p.odom.stamp_s == 10.125
    assert p.odom.pose.x_m == pytest.approx(0.125) and p.odom.pose.y_m == pytest.approx(0.25)
    assert p.odom.pose.yaw_rad == pytest.approx(0.25)
    assert p.odom.twist.linear_x == pytest.approx(0.125)
    exact = h.at(10.1)
    assert exact.odom == Odometry(10.1, Pose2D(0.1, 0.2, 0.2), Twist(0.1, 0.2))


def test_the_yaw_is_interpolated_the_short_way_across_pi() -> None:
    h = history((0.0, 0.0, math.pi - 0.1), (0.1, 0.0, -math.pi + 0.1))
    p = h.at(0.075)
    assert p.odom is not None
    assert abs(p.odom.pose.yaw_rad) == pytest.approx(math.pi - 0.05)  # not through 0
    assert p.odom.pose.yaw_rad < 0.0


def test_outside_the_history_the_nearest_within_the_tolerance_else_wait_or_drop() -> None:
    h = history((5.0, 0.0, 0.0), (5.1, 0.1, 0.0), (5.2, 0.2, 0.0))
    late = h.at(5.24)  # a scan just after the newest odometry
    assert late.how == NEAREST and late.odom is not None and late.odom.stamp_s == 5.2
    ahead = h.at(5.3)  # its odometry has not arrived yet
    assert ahead.how == WAIT and ahead.odom is None
    h.add(Odometry(5.35, Pose2D(0.35, 0.7, 0.0)))  # its odometry arrives: now it is paired
    assert h.at(5.3).how == INTERPOLATED
    old = history((5.0, 0.0, 0.0), (5.1, 0.1, 0.0))
    near = old.at(4.96)
    assert near.how == NEAREST and near.odom is not None and near.odom.stamp_s == 5.0
    gone = old.at(4.9)
    assert gone.how == TOO_OLD and gone.odom is None
    assert OdomHistory().at(1.0).how == WAIT  # no odometry yet


def test_only_the_last_span_is_kept_and_a_clock_restart_starts_afresh() -> None:
    h = history(*((0.1 * k, 0.01 * k, 0.0) for k in range(30)))  # 0.0 … 2.9 s
    assert h.at(1.85).how == TOO_OLD and h.at(2.05).how == INTERPOLATED
    h.add(Odometry(2.5, Pose2D()))  # older than the newest: ignored, counted
    assert h.out_of_order == 1 and h.newest is not None and h.newest.stamp_s == pytest.approx(2.9)
    h.add(Odometry(0.2, Pose2D(9.0, 0.0, 0.0)))  # a bag played again: the clock went back
    assert h.newest is not None and h.newest.pose.x_m == 9.0 and h.at(2.0).how == WAIT
