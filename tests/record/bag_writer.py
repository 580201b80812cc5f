"""Write small ROS 1 bags for the reader tests (rosbags can write)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from rosbags.rosbag1 import Writer
from rosbags.typesys import Stores, get_types_from_msg, get_typestore


def typestore():
    ts = get_typestore(Stores.ROS1_NOETIC)
    if "tf2_msgs/msg/TFMessage" not in ts.types:
        ts.register(
            get_types_from_msg(
                "geometry_msgs/TransformStamped[] transforms", "tf2_msgs/msg/TFMessage"
            )
        )
    return ts


def _stamp(ts, t: float):
    Time = ts.types["builtin_interfaces/msg/Time"]
    sec = int(math.floor(t))
    return Time(sec=sec, nanosec=int(round((t - sec) * 1e9)))


def _header(ts, t: float, frame: str, seq: int = 0):
    return ts.types["std_msgs/msg/Header"](seq=seq, stamp=_stamp(ts, t), frame_id=frame)


def scan_msg(ts, t: float, ranges: np.ndarray, a0: float = -math.pi / 2, inc: float | None = None):
    inc = math.pi / (len(ranges) - 1) if inc is None else inc
    return ts.types["sensor_msgs/msg/LaserScan"](
        header=_header(ts, t, "laser"), angle_min=a0, angle_max=a0 + inc * (len(ranges) - 1),
        angle_increment=inc, time_increment=0.0, scan_time=0.0, range_min=0.1, range_max=30.0,
        ranges=np.asarray(ranges, dtype=np.float32), intensities=np.zeros(0, dtype=np.float32),
    )  # fmt: skip


def odom_msg(ts, t: float, x: float, y: float, yaw: float):
    T = ts.types
    q = T["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=math.sin(yaw / 2), w=math.cos(yaw / 2))
    pose = T["geometry_msgs/msg/Pose"](
        position=T["geometry_msgs/msg/Point"](x=x, y=y, z=0.0), orientation=q
    )
    v = T["geometry_msgs/msg/Vector3"](x=0.0, y=0.0, z=0.0)
    return T["nav_msgs/msg/Odometry"](
        header=_header(ts, t, "odom"), child_frame_id="base_link",
        pose=T["geometry_msgs/msg/PoseWithCovariance"](pose=pose, covariance=np.zeros(36)),
        twist=T["geometry_msgs/msg/TwistWithCovariance"](
            twist=T["geometry_msgs/msg/Twist"](linear=v, angular=v), covariance=np.zeros(36)
        ),
    )  # fmt: skip


def tf_msg(ts, t: float, parent: str, child: str, x: float, y: float, yaw: float):
    T = ts.types
    tr = T["geometry_msgs/msg/Transform"](
        translation=T["geometry_msgs/msg/Vector3"](x=x, y=y, z=0.0),
        rotation=T["geometry_msgs/msg/Quaternion"](
            x=0.0, y=0.0, z=math.sin(yaw / 2), w=math.cos(yaw / 2)
        ),
    )
    st = T["geometry_msgs/msg/TransformStamped"](
        header=_header(ts, t, parent), child_frame_id=child, transform=tr
    )
    return T["tf2_msgs/msg/TFMessage"](transforms=[st])


def write_bag(path: Path, messages: list[tuple[str, str, float, object]]) -> Path:
    """messages: (topic, msgtype, stamp_s, message)."""
    ts = typestore()
    with Writer(path) as w:
        conns = {}
        for topic, mtype, t, msg in messages:
            if topic not in conns:
                conns[topic] = w.add_connection(topic, mtype, typestore=ts)
            w.write(conns[topic], int(t * 1e9), ts.serialize_ros1(msg, mtype))
    return path


def simple_bag(path: Path, n: int = 10, beams: int = 181, mount: tuple[float, float, float] | None = (0.1, 0.0, 0.0),
               scan_topic: str = "/scan") -> Path:  # fmt: skip
    ts = typestore()
    msgs: list[tuple[str, str, float, object]] = []
    if mount is not None:
        msgs.append(
            (
                "/tf_static",
                "tf2_msgs/msg/TFMessage",
                0.0,
                tf_msg(ts, 0.0, "base_link", "laser", *mount),
            )
        )
    for i in range(2 * n + 2):
        t = 0.05 * i
        msgs.append(("/odom", "nav_msgs/msg/Odometry", t, odom_msg(ts, t, 0.1 * t, 0.0, 0.01 * t)))
    for i in range(n):
        t = 0.1 * i + 0.025
        msgs.append(
            (
                scan_topic,
                "sensor_msgs/msg/LaserScan",
                t,
                scan_msg(ts, t, np.full(beams, 2.0 + 0.01 * i)),
            )
        )
    msgs.sort(key=lambda m: m[2])
    return write_bag(path, msgs)
