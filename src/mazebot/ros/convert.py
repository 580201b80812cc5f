"""Conversions between ROS 1 messages and mazebot's messages (which mirror them field by field).

Pure functions over duck-typed ROS message objects; the classes to build are passed in, so this
module imports no ROS code and is testable with the real genpy classes or any stand-in.
Stamps become float seconds; planar poses take the yaw of the quaternion.
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Any

import numpy as np

from mazebot.mapping.grid import OccupancyGrid
from mazebot.msgs import BumperEvent, LaserScan, Odometry, Pose2D, Twist


def yaw_from_quaternion(q: Any) -> float:
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def set_yaw(q: Any, yaw_rad: float) -> None:
    q.x, q.y, q.z, q.w = 0.0, 0.0, math.sin(yaw_rad / 2), math.cos(yaw_rad / 2)


def stamp_s(header: Any) -> float:
    return float(header.stamp.secs) + 1e-9 * float(header.stamp.nsecs)


def laserscan_from_ros(msg: Any, t0_s: float = 0.0) -> LaserScan:
    ranges = np.asarray(msg.ranges, dtype=np.float64)
    valid = np.isfinite(ranges) & (ranges >= msg.range_min) & (ranges <= msg.range_max)
    ranges = np.where(valid, ranges, np.nan)  # ±inf, NaN, out of range (REP 117): no return
    ranges.setflags(write=False)
    return LaserScan(
        stamp_s=stamp_s(msg.header) - t0_s,
        angle_min=float(msg.angle_min),
        angle_max=float(msg.angle_max),
        angle_increment=float(msg.angle_increment),
        range_min=float(msg.range_min),
        range_max=float(msg.range_max),
        ranges=ranges,
        frame_id=msg.header.frame_id or "laser",
    )


def odometry_from_ros(msg: Any, t0_s: float = 0.0) -> Odometry:
    p = msg.pose.pose
    return Odometry(
        stamp_s(msg.header) - t0_s,
        Pose2D(float(p.position.x), float(p.position.y), yaw_from_quaternion(p.orientation)),
        Twist(float(msg.twist.twist.linear.x), float(msg.twist.twist.angular.z)),
    )


def bumper_from_ros(msg: Any, stamp: float) -> BumperEvent:
    return BumperEvent(stamp, int(msg.bumper), int(msg.state))


def twist_from_ros(msg: Any) -> Twist:
    return Twist(float(msg.linear.x), float(msg.angular.z))


def twist_to_ros(t: Twist, cls: type) -> Any:
    m = cls()
    m.linear.x, m.angular.z = float(t.linear_x), float(t.angular_z)
    return m


def laserscan_to_ros(
    scan: LaserScan, cls: type, stamp: Any, frame_id: str = "camera_depth_frame"
) -> Any:
    m = cls()
    m.header.stamp, m.header.frame_id = stamp, frame_id
    m.angle_min, m.angle_max = scan.angle_min, scan.angle_max
    m.angle_increment = scan.angle_increment
    m.range_min, m.range_max = scan.range_min, scan.range_max
    m.ranges = [float(r) for r in scan.ranges]
    return m


def odometry_to_ros(odom: Odometry, cls: type, stamp: Any) -> Any:
    m = cls()
    m.header.stamp, m.header.frame_id, m.child_frame_id = stamp, "odom", "base_footprint"
    m.pose.pose.position.x, m.pose.pose.position.y = odom.pose.x_m, odom.pose.y_m
    set_yaw(m.pose.pose.orientation, odom.pose.yaw_rad)
    m.twist.twist.linear.x, m.twist.twist.angular.z = odom.twist.linear_x, odom.twist.angular_z
    return m


def bumper_to_ros(ev: BumperEvent, cls: type) -> Any:
    return cls(bumper=ev.bumper, state=ev.state)


def grid_to_ros(grid: OccupancyGrid, cls: type, stamp: Any, frame_id: str = "map") -> Any:
    m = cls()
    m.header.stamp, m.header.frame_id = stamp, frame_id
    m.info.map_load_time = stamp
    m.info.resolution = grid.resolution_m
    m.info.width, m.info.height = grid.width, grid.height
    m.info.origin.position.x, m.info.origin.position.y = grid.origin_x_m, grid.origin_y_m
    m.info.origin.orientation.w = 1.0
    m.data = grid.data.ravel().astype(np.int8).tolist()  # row-major, row 0 = lowest y: as ROS
    return m


def grid_from_ros(msg: Any) -> OccupancyGrid:
    data = np.asarray(msg.data, dtype=np.int8).reshape(msg.info.height, msg.info.width)
    return OccupancyGrid(
        float(msg.info.resolution), float(msg.info.origin.position.x),
        float(msg.info.origin.position.y), data,
    )  # fmt: skip


# -- tf ----------------------------------------------------------------------------------------
def map_to_odom(pose_map: Pose2D, pose_odom: Pose2D) -> Pose2D:
    """The `map → odom` transform that places the base at `pose_map`: pose_map ⊕ pose_odom⁻¹."""
    return pose_map.compose(pose_odom.inverse())


def pose_from_transform(t: Any) -> Pose2D:
    """The planar part of a geometry_msgs/Transform (translation x, y and the yaw)."""
    return Pose2D(float(t.translation.x), float(t.translation.y), yaw_from_quaternion(t.rotation))


def transform_to_ros(
    cls: type, stamp: Any, parent: str, child: str, pose: Pose2D, z_m: float = 0.0
) -> Any:
    """A geometry_msgs/TransformStamped `parent → child` for a planar pose."""
    m = cls()
    m.header.stamp, m.header.frame_id, m.child_frame_id = stamp, parent, child
    m.transform.translation.x, m.transform.translation.y = pose.x_m, pose.y_m
    m.transform.translation.z = z_m
    set_yaw(m.transform.rotation, pose.yaw_rad)
    return m


def rotate_scan(scan: LaserScan, yaw_rad: float) -> LaserScan:
    """The scan seen from a frame turned by `yaw_rad` from the laser's (a yawed mount)."""
    if yaw_rad == 0.0:
        return scan
    return replace(scan, angle_min=scan.angle_min + yaw_rad, angle_max=scan.angle_max + yaw_rad)
