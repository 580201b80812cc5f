"""Odometry repair: jumps and resets are re-anchored, ordinary motion passes untouched."""

from __future__ import annotations

import math

import pytest

from mazebot.msgs import Odometry, Pose2D, Twist
from mazebot.odometry_repair import OdometryRepair


def drive(rep: OdometryRepair, poses: list[Pose2D], v: float = 0.2) -> list:
    return [rep.update(Odometry(0.1 * i, p, Twist(v, 0.0))) for i, p in enumerate(poses)]


def test_ordinary_motion_is_passed_through_unchanged() -> None:
    rep = OdometryRepair(0.7, 3.14)
    poses = [Pose2D(0.02 * i, 0.0, 0.05 * i) for i in range(50)]
    out = drive(rep, poses)
    assert all(o.fault is None and o.odom.pose == p for o, p in zip(out, poses, strict=True))


@pytest.mark.parametrize(
    "jumped", [Pose2D(0.0, 0.0, 0.0), Pose2D(1.5, -0.8, 0.0), Pose2D(0.42, 0.0, 0.5)]
)
def test_a_jump_or_reset_is_re_anchored_at_the_previous_pose_plus_the_twist(jumped) -> None:
    rep = OdometryRepair(0.7, 3.14)
    before = [Pose2D(1.0 + 0.02 * i, 1.0, 0.0) for i in range(5)]
    out = drive(rep, before)
    # the base moved 0.02 m more, but odometry now reads `jumped` (and moves on from there)
    j = rep.update(Odometry(0.5, jumped, Twist(0.2, 0.0)))
    assert j.fault is not None and ("reset" in j.fault) == (jumped.x_m == 0.0)
    assert j.odom.pose.x_m == pytest.approx(before[-1].x_m + 0.02)
    assert j.odom.pose.y_m == pytest.approx(1.0)
    later = rep.update(Odometry(0.6, jumped.compose(Pose2D(0.02, 0.0, 0.0)), Twist(0.2, 0.0)))
    assert later.fault is None
    assert later.odom.pose.x_m == pytest.approx(before[-1].x_m + 0.04)
    assert out[-1].fault is None and rep.repairs == 1


def test_non_finite_odometry_is_replaced_by_the_last_good_pose() -> None:
    rep = OdometryRepair(0.7, 3.14)
    rep.update(Odometry(0.0, Pose2D(0.3, 0.4, 0.1)))
    bad = rep.update(Odometry(0.1, Pose2D(math.nan, 0.0, 0.0)))
    assert bad.fault == "odometry is not finite"
    assert bad.odom.pose == Pose2D(0.3, 0.4, 0.1)


def test_a_long_gap_between_messages_allows_a_longer_step() -> None:
    rep = OdometryRepair(0.7, 3.14)
    rep.update(Odometry(0.0, Pose2D()))
    assert rep.update(Odometry(1.0, Pose2D(0.6, 0.0, 0.0))).fault is None  # 0.6 m in 1 s


def test_a_message_older_than_the_last_is_judged_over_the_time_between_them() -> None:
    # the ROS node: the newest odometry (t 1.0), then the odometry at a late scan's stamp (0.8)
    rep = OdometryRepair(0.7, 3.14)
    rep.update(Odometry(0.0, Pose2D()))
    rep.update(Odometry(1.0, Pose2D(0.3, 0.0, 1.2)))
    back = rep.update(Odometry(0.8, Pose2D(0.24, 0.0, 0.96)))  # 0.2 s back at 0.3 m/s, 1.2 rad/s
    assert back.fault is None and back.odom.pose == Pose2D(0.24, 0.0, 0.96)
    assert rep.update(Odometry(0.7, Pose2D(0.9, 0.0, 0.9))).fault is not None  # 0.66 m in 0.1 s
