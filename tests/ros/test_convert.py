"""ROS message conversion against the real genpy message classes (Debian's ROS 1)."""

from __future__ import annotations

import io
import math

import numpy as np
import pytest

from mazebot.mapping.grid import OccupancyGrid
from mazebot.msgs import BumperEvent, LaserScan, Odometry, Pose2D, Twist
from mazebot.ros import convert
from mazebot.ros.env import import_ros
from mazebot.ros.kobuki import BUMPER_EVENT_MD5, bumper_event_class

rospy = import_ros()
from geometry_msgs.msg import Twist as RosTwist  # noqa: E402
from nav_msgs.msg import OccupancyGrid as RosGrid  # noqa: E402
from nav_msgs.msg import Odometry as RosOdometry  # noqa: E402
from sensor_msgs.msg import LaserScan as RosScan  # noqa: E402


def roundtrip(msg):  # serialise and parse back, as the wire does
    buf = io.BytesIO()
    msg.serialize(buf)
    return type(msg)().deserialize(buf.getvalue())


def test_bumper_event_matches_kobuki_msgs() -> None:
    cls = bumper_event_class()
    assert cls._md5sum == BUMPER_EVENT_MD5 == "ffe360cd50f14f9251d9844083e72ac5"
    m = roundtrip(
        convert.bumper_to_ros(BumperEvent(1.0, BumperEvent.RIGHT, BumperEvent.PRESSED), cls)
    )
    assert (m.bumper, m.state) == (2, 1)
    assert convert.bumper_from_ros(m, 1.0) == BumperEvent(1.0, 2, 1)


def test_scan_roundtrip_keeps_nan_and_turns_inf_into_nan() -> None:
    ranges = np.array([1.0, np.nan, 2.5, np.inf])
    scan = LaserScan(3.25, -0.5, 0.4, 0.3, 0.45, 10.0, ranges)
    m = roundtrip(convert.laserscan_to_ros(scan, RosScan, rospy.Time(3, 250_000_000)))
    back = convert.laserscan_from_ros(m, t0_s=1.0)
    assert back.stamp_s == pytest.approx(2.25)
    assert back.ranges[0] == pytest.approx(1.0) and back.ranges[2] == pytest.approx(2.5)
    assert np.isnan(back.ranges[1]) and np.isnan(back.ranges[3])
    assert back.angle_increment == pytest.approx(0.3)


def test_odometry_roundtrip_carries_yaw_and_twist() -> None:
    odom = Odometry(5.0, Pose2D(1.5, -2.0, 2.5), Twist(0.2, -0.4))
    m = roundtrip(convert.odometry_to_ros(odom, RosOdometry, rospy.Time(5)))
    back = convert.odometry_from_ros(m)
    assert back.pose.x_m == pytest.approx(1.5) and back.pose.y_m == pytest.approx(-2.0)
    assert back.pose.yaw_rad == pytest.approx(2.5)
    assert back.twist == Twist(pytest.approx(0.2), pytest.approx(-0.4))


def test_grid_roundtrip_is_row_major_from_the_lowest_row() -> None:
    data = np.full((3, 4), -1, np.int8)
    data[0, 1], data[2, 3] = 100, 0
    g = OccupancyGrid(0.05, -1.0, -2.0, data)
    m = roundtrip(convert.grid_to_ros(g, RosGrid, rospy.Time(1)))
    assert (m.info.width, m.info.height) == (4, 3)
    assert m.data[1] == 100 and m.data[11] == 0
    back = convert.grid_from_ros(m)
    assert np.array_equal(back.data, data) and back.origin_y_m == pytest.approx(-2.0)


def test_twist_roundtrip() -> None:
    m = roundtrip(convert.twist_to_ros(Twist(0.1, math.pi / 6), RosTwist))
    assert convert.twist_from_ros(m) == Twist(pytest.approx(0.1), pytest.approx(math.pi / 6))


def test_map_to_odom_places_the_base_at_the_estimate() -> None:
    est, odom = Pose2D(1.0, 2.0, 0.5), Pose2D(-0.3, 0.4, -1.2)
    m2o = convert.map_to_odom(est, odom)
    got = m2o.compose(odom)
    assert (got.x_m, got.y_m, got.yaw_rad) == pytest.approx((1.0, 2.0, 0.5))


def test_transform_round_trip_through_the_wire() -> None:
    from geometry_msgs.msg import TransformStamped

    t = convert.transform_to_ros(
        TransformStamped, rospy.Time(5, 0), "base_link", "laser", Pose2D(0.1, -0.02, 0.3), 0.2
    )
    back = roundtrip(t)
    assert (back.header.frame_id, back.child_frame_id) == ("base_link", "laser")
    assert back.transform.translation.z == pytest.approx(0.2)
    p = convert.pose_from_transform(back.transform)
    assert (p.x_m, p.y_m, p.yaw_rad) == pytest.approx((0.1, -0.02, 0.3))


def test_a_yawed_mount_turns_the_beams() -> None:
    scan = LaserScan(0.0, -1.0, 1.0, 0.5, 0.1, 10.0, np.ones(5))
    turned = convert.rotate_scan(scan, 0.25)
    assert turned.angles_rad == pytest.approx(scan.angles_rad + 0.25)
    assert convert.rotate_scan(scan, 0.0) is scan


def test_hokuyo_scans_with_inf_and_nan_become_no_returns() -> None:
    m = RosScan()
    m.header.frame_id = "laser"
    m.angle_min, m.angle_max, m.angle_increment = -math.pi / 2, math.pi / 2, math.pi / 179
    m.range_min, m.range_max = 0.1, 30.0
    m.ranges = [2.0] * 168 + [0.0, 31.0] + [math.inf] * 5 + [math.nan, -math.inf] * 2 + [1.0]
    s = convert.laserscan_from_ros(roundtrip(m))
    assert len(s.ranges) == 180 and np.isnan(s.ranges[168:179]).all()  # REP 117
    assert s.ranges[0] == 2.0 and s.ranges[179] == 1.0
    assert s.angles_rad[-1] == pytest.approx(math.pi / 2)
