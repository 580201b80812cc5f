"""What the explorer node tells the ROS graph, as gmapping and explore_lite do together.

- `/tf`: `map → odom`, future-dated by the transform tolerance (gmapping's convention, so a
  listener can look up the latest pose without waiting for the next transform);
- `map` and `map_metadata` (latched) and the `dynamic_map` service (nav_msgs/GetMap);
- `~status` (std_msgs/String, latched): the strategy's status, or paused/done/time/shutdown;
- `~path` (nav_msgs/Path) and `~frontiers` (visualization_msgs/MarkerArray) for RViz, from the
  strategy's telemetry (strategies without a path or frontiers publish empty ones).

Thin: message building from mazebot values; the classes are imported lazily with rospy.
"""

from __future__ import annotations

import threading
from typing import Any

from mazebot.mapping.grid import OccupancyGrid
from mazebot.msgs import Pose2D
from mazebot.ros import convert


class Outputs:
    def __init__(self, rospy: Any, map_frame: str) -> None:
        from geometry_msgs.msg import PoseStamped, TransformStamped
        from geometry_msgs.msg import Twist as RosTwist
        from nav_msgs.msg import MapMetaData, Path
        from nav_msgs.msg import OccupancyGrid as RosGrid
        from nav_msgs.srv import GetMap, GetMapResponse
        from std_msgs.msg import String
        from tf2_msgs.msg import TFMessage
        from visualization_msgs.msg import Marker, MarkerArray

        self.rospy, self.map_frame = rospy, map_frame
        self.cls = {
            "twist": RosTwist, "grid": RosGrid, "path": Path, "pose": PoseStamped,
            "tf": TFMessage, "transform": TransformStamped, "string": String,
            "marker": Marker, "markers": MarkerArray, "getmap": GetMapResponse,
        }  # fmt: skip
        self.lock = threading.Lock()
        self.last_map: Any = None
        self.last_status = ""
        pub = rospy.Publisher
        self.cmd = pub("cmd_vel_mux/input/teleop", RosTwist, queue_size=1)
        self.map = pub("map", RosGrid, queue_size=1, latch=True)
        self.meta = pub("map_metadata", MapMetaData, queue_size=1, latch=True)
        self.tf = pub("/tf", TFMessage, queue_size=20)
        self.status = pub("~status", String, queue_size=5, latch=True)
        self.path = pub("~path", Path, queue_size=2)
        self.frontiers = pub("~frontiers", MarkerArray, queue_size=2)
        self.service = rospy.Service("dynamic_map", GetMap, self._get_map)

    def twist(self, linear_x: float = 0.0, angular_z: float = 0.0) -> None:
        m = self.cls["twist"]()
        m.linear.x, m.angular.z = float(linear_x), float(angular_z)
        self.cmd.publish(m)

    def map_odom(self, pose: Pose2D, odom_frame: str, stamp: Any) -> None:
        t = convert.transform_to_ros(self.cls["transform"], stamp, self.map_frame, odom_frame, pose)
        self.tf.publish(self.cls["tf"](transforms=[t]))

    def grid(self, grid: OccupancyGrid, stamp: Any) -> None:
        m = convert.grid_to_ros(grid, self.cls["grid"], stamp, self.map_frame)
        with self.lock:
            self.last_map = m
        self.map.publish(m)
        self.meta.publish(m.info)

    def _get_map(self, _req: Any) -> Any:
        with self.lock:
            m = self.last_map
        if m is None:
            m = self.cls["grid"]()
            m.header.frame_id = self.map_frame
        return self.cls["getmap"](map=m)

    def set_status(self, status: str) -> None:
        if status != self.last_status:
            self.last_status = status
            self.status.publish(self.cls["string"](data=status))

    def plan(self, telemetry: dict[str, Any], stamp: Any) -> None:
        """The strategy's planned path and frontiers, when its telemetry has them."""
        path = self.cls["path"]()
        path.header.stamp, path.header.frame_id = stamp, self.map_frame
        for x, y in telemetry.get("path") or []:
            p = self.cls["pose"]()
            p.header = path.header
            p.pose.position.x, p.pose.position.y = float(x), float(y)
            p.pose.orientation.w = 1.0
            path.poses.append(p)
        self.path.publish(path)
        marker_cls = self.cls["marker"]
        clear = marker_cls(action=marker_cls.DELETEALL)
        markers = [clear]
        for i, f in enumerate(telemetry.get("frontiers") or []):
            x, y, size_m = (float(v) for v in f[:3])
            m = marker_cls(type=marker_cls.SPHERE, action=marker_cls.ADD, id=i, ns="frontiers")
            m.header.stamp, m.header.frame_id = stamp, self.map_frame
            m.pose.position.x, m.pose.position.y = x, y
            m.pose.orientation.w = 1.0
            d = min(0.6, max(0.1, 0.1 * size_m))
            m.scale.x = m.scale.y = m.scale.z = d
            m.color.r, m.color.g, m.color.b, m.color.a = 0.1, 0.6, 1.0, 0.8
            markers.append(m)
        self.frontiers.publish(self.cls["markers"](markers=markers))
