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
