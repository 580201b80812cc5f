"""A simulated run as a ROS 1 bag (`mazebot run --bag FILE`), written with the rosbags library.

`BagRecorder` is a telemetry sink: every frame becomes the messages a TurtleBot 2 running the
explorer would have put on its topics — `/odom` (nav_msgs/Odometry, `odom → base_footprint`),
`/tf` (`odom → base_footprint`), `/tf_static` (the laser's mount, `base_footprint →
camera_depth_frame`), `/scan` when a new scan arrived (its own stamp), `/cmd_vel_mux/input/teleop`
(the governor's command), `/mobile_base/events/bumper` on every press and release, and `/map`
once a second when it changed (and once at the end). `/tf` holds only what the robot's drivers
publish, not the mapper's `map → odom`, so the bag plays into a fresh explorer as a robot would
(`rosbag play --topics /scan /odom /tf /tf_static /mobile_base/events/bumper`).

Stamps are robot time plus `BAG_EPOCH_S` (ROS time 0 means "unset" to rospy, so a bag that starts
at 0 could not be played with `--clock`). The bag is written to a hidden temporary file beside the
target and renamed over it on `close`: a reader never sees half a bag.
"""

from __future__ import annotations

import contextlib
import math
import os
from pathlib import Path
from typing import Any

import numpy as np

from mazebot.errors import RunError
from mazebot.msgs import Pose2D
from mazebot.telemetry import Frame

BAG_EPOCH_S = 1_000_000_000.0  # 2001-09-09T01:46:40Z: bags of runs start here
BASE_FRAME, ODOM_FRAME, MAP_FRAME, LASER_FRAME = (
    "base_footprint",
    "odom",
    "map",
    "camera_depth_frame",
)
TOPICS = {
    "scan": ("/scan", "sensor_msgs/msg/LaserScan"),
    "odom": ("/odom", "nav_msgs/msg/Odometry"),
    "tf": ("/tf", "tf2_msgs/msg/TFMessage"),
    "tf_static": ("/tf_static", "tf2_msgs/msg/TFMessage"),
    "map": ("/map", "nav_msgs/msg/OccupancyGrid"),
    "cmd": ("/cmd_vel_mux/input/teleop", "geometry_msgs/msg/Twist"),
    "bumper": ("/mobile_base/events/bumper", "kobuki_msgs/msg/BumperEvent"),
}


def typestore() -> Any:
    """ROS 1 Noetic's message types plus tf2_msgs/TFMessage and kobuki_msgs/BumperEvent."""
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore

    from mazebot.msgs import BUMPER_EVENT_TEXT

    ts = get_typestore(Stores.ROS1_NOETIC)
    extra = {}
    if "tf2_msgs/msg/TFMessage" not in ts.types:
        extra.update(
            get_types_from_msg(
                "geometry_msgs/TransformStamped[] transforms", "tf2_msgs/msg/TFMessage"
            )
        )
    extra.update(get_types_from_msg(BUMPER_EVENT_TEXT, "kobuki_msgs/msg/BumperEvent"))
    ts.register(extra)
    return ts


class Builders:
    """rosbags message objects for mazebot's values (one typestore, stamps in seconds)."""

    def __init__(self, ts: Any) -> None:
        self.ts, self.T = ts, ts.types

    def stamp(self, t_s: float) -> Any:
        sec = int(math.floor(t_s))
        nsec = min(int(round((t_s - sec) * 1e9)), 999_999_999)
        return self.T["builtin_interfaces/msg/Time"](sec=sec, nanosec=nsec)

    def header(self, t_s: float, frame: str, seq: int = 0) -> Any:
        return self.T["std_msgs/msg/Header"](seq=seq, stamp=self.stamp(t_s), frame_id=frame)

    def quaternion(self, yaw_rad: float) -> Any:
        return self.T["geometry_msgs/msg/Quaternion"](
            x=0.0, y=0.0, z=math.sin(yaw_rad / 2), w=math.cos(yaw_rad / 2)
        )

    def vector(self, x: float = 0.0, y: float = 0.0, z: float = 0.0) -> Any:
        return self.T["geometry_msgs/msg/Vector3"](x=x, y=y, z=z)

    def transform(self, t_s: float, parent: str, child: str, p: Pose2D, z_m: float = 0.0) -> Any:
        tr = self.T["geometry_msgs/msg/Transform"](
            translation=self.vector(p.x_m, p.y_m, z_m), rotation=self.quaternion(p.yaw_rad)
        )
        return self.T["geometry_msgs/msg/TransformStamped"](
            header=self.header(t_s, parent), child_frame_id=child, transform=tr
        )

    def tf(self, transforms: list[Any]) -> Any:
        return self.T["tf2_msgs/msg/TFMessage"](transforms=transforms)

    def twist(self, v_mps: float, w_radps: float) -> Any:
        return self.T["geometry_msgs/msg/Twist"](
            linear=self.vector(v_mps), angular=self.vector(z=w_radps)
        )

    def odometry(self, t_s: float, pose: Pose2D, v_mps: float, w_radps: float) -> Any:
        T = self.T
        p = T["geometry_msgs/msg/Pose"](
            position=T["geometry_msgs/msg/Point"](x=pose.x_m, y=pose.y_m, z=0.0),
            orientation=self.quaternion(pose.yaw_rad),
        )
        return T["nav_msgs/msg/Odometry"](
            header=self.header(t_s, ODOM_FRAME), child_frame_id=BASE_FRAME,
            pose=T["geometry_msgs/msg/PoseWithCovariance"](pose=p, covariance=np.zeros(36)),
            twist=T["geometry_msgs/msg/TwistWithCovariance"](
                twist=self.twist(v_mps, w_radps), covariance=np.zeros(36)
            ),
        )  # fmt: skip

    def scan(self, t_s: float, scan: Any, frame: str = LASER_FRAME) -> Any:
        return self.T["sensor_msgs/msg/LaserScan"](
            header=self.header(t_s, frame), angle_min=scan.angle_min, angle_max=scan.angle_max,
            angle_increment=scan.angle_increment, time_increment=0.0, scan_time=0.0,
            range_min=scan.range_min, range_max=scan.range_max,
            ranges=np.asarray(scan.ranges, dtype=np.float32),
            intensities=np.zeros(0, dtype=np.float32),
        )  # fmt: skip

    def grid(self, t_s: float, grid: Any) -> Any:
        T = self.T
        origin = T["geometry_msgs/msg/Pose"](
            position=T["geometry_msgs/msg/Point"](x=grid.origin_x_m, y=grid.origin_y_m, z=0.0),
            orientation=self.quaternion(0.0),
        )
        info = T["nav_msgs/msg/MapMetaData"](
            map_load_time=self.stamp(t_s), resolution=float(grid.resolution_m),
            width=grid.width, height=grid.height, origin=origin,
        )  # fmt: skip
        data = np.ascontiguousarray(grid.data, dtype=np.int8).ravel()
        return T["nav_msgs/msg/OccupancyGrid"](
            header=self.header(t_s, MAP_FRAME), info=info, data=data
        )

    def bumper(self, bumper: int, state: int) -> Any:
        return self.T["kobuki_msgs/msg/BumperEvent"](bumper=bumper, state=state)


class BagRecorder:
    """A FrameSink that writes the run as a ROS 1 bag (see the module docstring)."""

    def __init__(self, path: str | Path, laser_mount_x_m: float, map_period_s: float = 1.0):
        from rosbags.rosbag1 import Writer

        self.path = Path(path)
        if not self.path.parent.is_dir():
            raise RunError(
                f"{self.path}: --bag: the folder does not exist; create it or pick another"
            )
        self.tmp = self.path.parent / f".{self.path.name}.{os.getpid()}.tmp"
        with contextlib.suppress(FileNotFoundError):
            self.tmp.unlink()
        self.ts = typestore()
        self.b = Builders(self.ts)
        self.writer = Writer(self.tmp)
        self.writer.set_compression(
            Writer.CompressionFormat.BZ2
        )  # maps are mostly unknown; ROS reads rosbags' lz4 badly
        self.writer.open()
        self.conns = {
            k: self.writer.add_connection(topic, kind, typestore=self.ts)
            for k, (topic, kind) in TOPICS.items()
        }
        self.mount = Pose2D(laser_mount_x_m, 0.0, 0.0)
        self.map_period_s = map_period_s
        self.last_map_s, self.last_map_version = -math.inf, -1
        self.bumpers = (False, False, False)
        self.last: Frame | None = None
        self.closed = False
        self.counts = dict.fromkeys(TOPICS, 0)

    def _write(self, key: str, t_s: float, msg: Any) -> None:
        kind = TOPICS[key][1]
        self.writer.write(self.conns[key], int(round(t_s * 1e9)), self.ts.serialize_ros1(msg, kind))
        self.counts[key] += 1

    def on_frame(self, frame: Frame) -> None:
        b, t = self.b, BAG_EPOCH_S + frame.t_s
        if self.last is None:
            static = b.tf([b.transform(t, BASE_FRAME, LASER_FRAME, self.mount, 0.3)])
            self._write("tf_static", t, static)
        v = frame.velocity
        self._write("odom", t, b.odometry(t, frame.odom_pose, v.linear_x, v.angular_z))
        self._write("tf", t, b.tf([b.transform(t, ODOM_FRAME, BASE_FRAME, frame.odom_pose)]))
        if frame.scan_is_new and frame.scan is not None:
            ts = BAG_EPOCH_S + frame.scan.stamp_s
            self._write("scan", ts, b.scan(ts, frame.scan))
        for i, (was, now) in enumerate(zip(self.bumpers, frame.bumpers, strict=True)):
            if was != now:
                self._write("bumper", t, b.bumper(i, int(now)))
        self.bumpers = frame.bumpers
        self._write("cmd", t, b.twist(frame.cmd.linear_x, frame.cmd.angular_z))
        if (
            frame.map_version != self.last_map_version
            and frame.t_s - self.last_map_s >= self.map_period_s
        ):
            self._write_map(frame)
        self.last = frame

    def _write_map(self, frame: Frame) -> None:
        self.last_map_s, self.last_map_version = frame.t_s, frame.map_version
        t = BAG_EPOCH_S + frame.t_s
        self._write("map", t, self.b.grid(t, frame.grid))

    def close(self) -> None:
        if self.closed:
            return
        self.closed = True
        try:
            if self.last is not None and self.last.map_version != self.last_map_version:
                self._write_map(self.last)
            self.writer.close()
            os.replace(self.tmp, self.path)
        except BaseException:
            with contextlib.suppress(OSError):
                self.tmp.unlink()
            raise
